// facet/bsdf/bsdf.cpp — see bsdf.h.
#include "facet/bsdf/bsdf.h"

#include "facet/sampling/warp.h"

namespace facet {

Rgb LambertBrdf::eval(Vec3 wo, Vec3 wi) const { return wo.z > 0 && wi.z > 0 ? albedo * kInvPi : Rgb(); }

float LambertBrdf::pdf(Vec3 wo, Vec3 wi) const { return wo.z > 0 && wi.z > 0 ? wi.z * kInvPi : 0.0f; }

BrdfSample LambertBrdf::sample(Vec3 wo, Vec2 u, float) const {
  BrdfSample s;
  if (!(wo.z > 0)) return s;
  s.wi = square_to_cosine_hemisphere(u);
  if (!(s.wi.z > 0)) return {};
  s.pdf = s.wi.z * kInvPi;
  s.f = albedo * kInvPi;
  s.weight = albedo;
  s.lobe = Lobe::diffuse;
  return s;
}

bool AnyBrdf::energy_conserving() const {
  if (const DisneyBrdf* d = disney()) return d->energy_conserving();
  return true;  // Lambert with albedo ≤ 1, and measured data, cannot reflect more than arrives
}

const DisneyBrdf* AnyBrdf::disney() const {
  if (const auto* p = std::get_if<const DisneyBrdf*>(&kind_)) return *p;
  if (const auto* d = std::get_if<DisneyBrdf>(&kind_)) return d;
  return nullptr;
}

}  // namespace facet
