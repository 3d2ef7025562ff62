// facet/bsdf/diffuse.h — the diffuse-side terms of the Disney BRDF (Burley 2012, §5.3), each a
// pure function of the three cosines. "cos_d" is cos θd = wi·h = wo·h.
//
//   burley_retro_factor(cosθi, cosθo, cosθd, r)  (1 + (FD90 − 1)(1 − cosθi)⁵)(1 + (FD90 − 1)(1 − cosθo)⁵),
//                                                FD90 = 0.5 + 2 r cos²θd   (seed eqs. 8–9)
//   Fd_burley(...)                               seed eq. (8) without the base colour: factor/π
//   hk_subsurface_factor(cosθi, cosθo, cosθd, r) Disney's Hanrahan–Krueger-inspired flattening:
//                                                1.25 (Fss (1/(cosθi + cosθo) − 0.5) + 0.5),
//                                                Fss = the same product with FSS90 = r cos²θd
//   sheen_term(cosθd, sheen, Csheen)             (1 − cosθd)⁵ · sheen · Csheen  (no 1/π)
#pragma once

#include <algorithm>

#include "facet/bsdf/fresnel.h"
#include "facet/math/vec.h"

namespace facet {

inline float burley_retro_factor(float cos_i, float cos_o, float cos_d, float roughness) {
  const float fd90 = 0.5f + 2.0f * roughness * cos_d * cos_d;
  return mix(1.0f, fd90, schlick_weight(cos_i)) * mix(1.0f, fd90, schlick_weight(cos_o));
}

inline float Fd_burley(float cos_i, float cos_o, float cos_d, float roughness) {
  return burley_retro_factor(cos_i, cos_o, cos_d, roughness) * kInvPi;
}

// The 1.25 and the −0.5 (Disney BRDF Explorer shader) make the term 1 at normal incidence for a
// rough surface and let it rise towards grazing, as the Hanrahan–Krueger single-scattering model
// of a semi-infinite slab does. It is symmetric in (θi, θo), hence reciprocal.
// The same from its parts: the Schlick weights of θi and θo and 1/(cosθi + cosθo), for callers
// that have them (eval_principled computes them with others at once).
inline float hk_subsurface_from(float weight_i, float weight_o, float inv_cos_sum, float cos_d, float roughness) {
  const float fss90 = roughness * cos_d * cos_d;
  const float fss = mix(1.0f, fss90, weight_i) * mix(1.0f, fss90, weight_o);
  return 1.25f * (fss * (inv_cos_sum - 0.5f) + 0.5f);
}
inline float hk_subsurface_factor(float cos_i, float cos_o, float cos_d, float roughness) {
  return hk_subsurface_from(schlick_weight(cos_i), schlick_weight(cos_o), 1.0f / (cos_i + cos_o), cos_d, roughness);
}

inline Rgb sheen_term(float cos_d, float sheen, Rgb c_sheen) {
  return c_sheen * (schlick_weight(cos_d) * sheen);
}

}  // namespace facet

namespace facet {

// Fujii's "tiny improvement" of the qualitative Oren–Nayar model (Fujii 2013): the shape
// A + B·s/t with s = wi·wo − cosθi cosθo, t = max(cosθi, cosθo) where s > 0 (else 1),
// A = 1/(1 + (π/2 − 2/3)σ), B = σ·A. Unlike Burley's factor it has no Fresnel-like darkening
// of its own: in `principled` that comes from the specular layer above it. Its retro-reflection
// (s > 0 when wi and wo are on the same side) grows with σ. Returned without ρ/π.
inline float fon_factor(Vec3 wo, Vec3 wi, float sigma) {
  const float s = dot(wi, wo) - wi.z * wo.z;
  const float t = s > 0 ? std::max(wi.z, wo.z) : 1.0f;
  const float a = 1.0f / (1.0f + (kPiOver2 - 2.0f / 3.0f) * sigma);
  return a + sigma * a * s / t;
}

}  // namespace facet
