// facet/bsdf/conversions.h — the conversions between the Disney parameters and the physical
// quantities other formats use, both directions, in one place (every loader, the model, the plots
// and the table generator use these; none retypes them).
//
//   alpha_from_roughness(r), roughness_from_alpha(α)     α = r² (brdf.h), clamped to kAlphaMin
//   alpha_g_remap(r)                                    the 2012 notes' G remap αg = (0.5 + r/2)² (seed eq. 7)
//   clearcoat_alpha(gloss), clearcoat_gloss_from_alpha(α) α = mix(0.1, 0.001, gloss) (GTR1, not squared)
//   clearcoat_gloss_from_roughness(r)                   glTF's coat roughness r → the gloss whose
//                                                       GTR1 α equals r² (clamped to the range)
//   f0_from_specular(s), specular_from_f0(F0)           F0 = 0.08·specular (Burley 2012 §5.5)
//   f0_from_ior(η) (fresnel.h), ior_from_f0(F0)         F0 = ((η − 1)/(η + 1))², η = (1 + √F0)/(1 − √F0)
//   specular_from_ior(η), ior_from_specular(s)          the two composed: ior 1.5 ↔ specular 0.5
//   roughness_from_phong(Ns)                            Blinn–Phong exponent → roughness, α² = 2/(Ns + 2)
//   absorption_from_attenuation(c, d)                   KHR_materials_volume's attenuation colour
//                                                       and distance → Beer–Lambert σ = −ln(c)/d
// Out-of-range inputs are clamped to the parameter's range: the callers validate first.
#pragma once

#include <algorithm>
#include <cmath>

#include "facet/bsdf/brdf.h"
#include "facet/bsdf/fresnel.h"
#include "facet/math/color.h"

namespace facet {

inline float roughness_from_alpha(float alpha) { return std::sqrt(std::clamp(alpha, 0.0f, 1.0f)); }
inline float alpha_g_remap(float roughness) { return sqr(0.5f + 0.5f * roughness); }

inline constexpr float kClearcoatAlphaRough = 0.1f, kClearcoatAlphaGlossy = 0.001f;
inline float clearcoat_alpha(float gloss) { return mix(kClearcoatAlphaRough, kClearcoatAlphaGlossy, gloss); }
inline float clearcoat_gloss_from_alpha(float alpha) {
  return std::clamp((kClearcoatAlphaRough - alpha) / (kClearcoatAlphaRough - kClearcoatAlphaGlossy), 0.0f, 1.0f);
}
inline float clearcoat_gloss_from_roughness(float roughness) { return clearcoat_gloss_from_alpha(roughness * roughness); }

inline constexpr float kSpecularF0Scale = 0.08f;
inline float f0_from_specular(float specular) { return kSpecularF0Scale * specular; }
inline float specular_from_f0(float f0) { return std::clamp(f0 / kSpecularF0Scale, 0.0f, 1.0f); }

inline float ior_from_f0(float f0) {
  const float s = std::sqrt(std::clamp(f0, 0.0f, 0.999999f));
  return (1.0f + s) / (1.0f - s);
}
inline float specular_from_ior(float eta) { return specular_from_f0(f0_from_ior(std::max(1.0f, eta))); }
inline float ior_from_specular(float specular) { return ior_from_f0(f0_from_specular(specular)); }

inline float roughness_from_phong(float ns) {
  return std::clamp(std::pow(2.0f / (std::max(0.0f, ns) + 2.0f), 0.25f), 0.0f, 1.0f);
}

// The transmittance after distance d is c: exp(−σ d) = c, per channel (c clamped to [10⁻⁶, 1]).
inline Rgb absorption_from_attenuation(Rgb c, float d) {
  const auto s = [d](float v) { return -std::log(std::clamp(v, 1e-6f, 1.0f)) / d; };
  return {s(c.r), s(c.g), s(c.b)};
}

}  // namespace facet
