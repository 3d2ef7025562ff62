// facet/bsdf/bsdf.cpp — see bsdf.h.
#include "facet/bsdf/bsdf.h"

#include <algorithm>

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
  if (const TransmissiveBsdf* t = transmissive()) return t->opaque().energy_conserving();
  if (file()) return false;  // a user's function makes no claim: verify reports a gain, does not fail it
  return true;  // Lambert with albedo ≤ 1, and measured data, cannot reflect more than arrives
}

const TransmissiveBsdf* AnyBrdf::transmissive() const {
  if (const auto* v = std::get_if<TransmissiveView>(&kind_)) return v->bsdf;
  if (const auto* o = std::get_if<OwnedTransmissive>(&kind_)) return o->bsdf.get();
  return nullptr;
}

float AnyBrdf::flux_scale(Vec3 wo, Vec3 wi) const {
  if (const auto* v = std::get_if<TransmissiveView>(&kind_)) return v->bsdf->flux_scale(wo, wi, v->inside);
  if (const auto* o = std::get_if<OwnedTransmissive>(&kind_)) return o->bsdf->flux_scale(wo, wi, o->inside);
  return 1.0f;
}

const OpenPbrBrdf* AnyBrdf::openpbr() const {
  if (const auto* p = std::get_if<const OpenPbrBrdf*>(&kind_)) return *p;
  if (const auto* o = std::get_if<OwnedOpenPbr>(&kind_)) return o->brdf.get();
  return nullptr;
}

const DisneyBrdf* AnyBrdf::disney() const {
  if (const auto* p = std::get_if<const DisneyBrdf*>(&kind_)) return *p;
  if (const auto* d = std::get_if<DisneyBrdf>(&kind_)) return d;
  return nullptr;
}

void AnyBrdf::eval_exact(std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) const {
  if (const FileBrdf* file = this->file()) {
    file->eval_exact(wo, wi, f);
    return;
  }
  const size_t n = std::min({wo.size(), wi.size(), f.size()});
  visit([&](const auto& b) {
    for (size_t i = 0; i < n; ++i) f[i] = b.eval(wo[i], wi[i]);
  });
}

const RglBrdf* AnyBrdf::rgl() const {
  if (const auto* p = std::get_if<const RglBrdf*>(&kind_)) return *p;
  return nullptr;
}

const FileBrdf* AnyBrdf::file() const {
  if (const auto* p = std::get_if<const FileBrdf*>(&kind_)) return *p;
  return nullptr;
}

}  // namespace facet
