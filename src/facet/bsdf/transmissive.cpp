// facet/bsdf/transmissive.cpp — see transmissive.h.
#include "facet/bsdf/transmissive.h"

#include <algorithm>

#include "facet/sampling/warp.h"

namespace facet {

TransmissiveBsdf::TransmissiveBsdf(const DisneyMaterial& m, const BrdfOptions& o)
    : opaque_(m, o), out_(m.roughness, m.ior, m.thin, m.base_color), in_(out_.flipped()), tint_(m.base_color) {
  const float dielectric = 1 - clamp01(m.metallic);
  w_glass_ = clamp01(m.spec_trans) * dielectric;
  w_diff_ = m.thin ? clamp01(m.diff_trans) * (1 - clamp01(m.spec_trans)) * dielectric : 0.0f;
}

float TransmissiveBsdf::flux_scale(Vec3 wo, Vec3 wi, bool inside) const {
  return (inside ? in_ : out_).flux_scale(wo, wi);
}

EvalPdf TransmissiveBsdf::eval_pdf(Vec3 wo, Vec3 wi, bool inside) const {
  const float w_opaque = 1 - w_glass_ - w_diff_;
  EvalPdf r;
  if (w_glass_ > 0) {
    const EvalPdf g = (inside ? in_ : out_).eval_pdf(wo, wi);
    r.f += w_glass_ * g.f, r.pdf += w_glass_ * g.pdf;
  }
  if (wo.z > 0 && wi.z > 0) {
    if (w_opaque > 0) {
      const EvalPdf e = opaque_.eval_pdf(wo, wi);
      r.f += w_opaque * e.f, r.pdf += w_opaque * e.pdf;
    }
  } else if (w_diff_ > 0 && wo.z * wi.z < 0) {  // a thin sheet's diffuse transmission, Lambertian
    r.f += tint_ * (w_diff_ * kInvPi);
    r.pdf += w_diff_ * std::abs(wi.z) * kInvPi;
  }
  return r;
}

bool TransmissiveBsdf::set_walk_reference() {
  if (out_.thin() || w_glass_ < 1) return false;
  out_.set_walk_reference(true);
  in_.set_walk_reference(true);
  return true;
}

BrdfSample TransmissiveBsdf::sample(Vec3 wo, Vec2 u, float u_lobe, bool inside) const {
  if (out_.walk_reference()) return (inside ? in_ : out_).sample(wo, u, u_lobe);
  Vec3 wi;
  Lobe lobe;
  if (u_lobe < w_glass_) {
    const BrdfSample s = (inside ? in_ : out_).sample(wo, u, u_lobe / w_glass_);
    if (!s.valid()) return {};
    wi = s.wi, lobe = s.lobe;
  } else if (u_lobe < w_glass_ + w_diff_) {
    wi = square_to_cosine_hemisphere(u);
    if (wo.z > 0) wi.z = -wi.z;
    lobe = Lobe::transmission;
  } else {
    const float w_opaque = 1 - w_glass_ - w_diff_;
    const BrdfSample s = opaque_.sample(wo, u, std::min((u_lobe - w_glass_ - w_diff_) / w_opaque, 0x1.fffffep-1f));
    if (!s.valid()) return {};
    wi = s.wi, lobe = s.lobe;
  }
  const EvalPdf e = eval_pdf(wo, wi, inside);
  if (!(e.pdf > 0) || wi.z == 0) return {};
  BrdfSample s;
  s.wi = wi, s.f = e.f, s.pdf = e.pdf, s.lobe = lobe;
  s.weight = e.f * (std::abs(wi.z) / e.pdf);
  return s;
}

}  // namespace facet
