// facet/bsdf/brdf.h — the conventions every lobe in facet/bsdf follows, and the sample record.
//
// Conventions (stated once, here; DESIGN.md "Conventions"):
//   * All BRDF math is in the local shading frame: normal = +z, tangent = +x, bitangent = +y.
//     Only the shading-frame wrapper converts between world and local space, never a lobe.
//   * wo points towards the viewer (V in the Disney notes), wi towards the light (L). Both are
//     unit vectors pointing away from the surface.
//   * eval(wo, wi) returns f, without the cosine. A function that includes the cosine says so.
//   * sample(wo, u) returns a BrdfSample; pdf(wo, wi) is the solid-angle density of exactly that
//     sampling routine with respect to wi. A failed sample is explicit (pdf 0), never a NaN.
//   * perceptual roughness (the Disney slider) and alpha are distinct: alpha_from_roughness().
//   * Colours are linear RGB.
//
//   cos_theta, abs_cos_theta, sin2_theta, tan2_theta    angles of a local direction
//   same_hemisphere(a, b)                               a.z and b.z have the same sign
//   reflect(wo, h)                                      mirror wo about h: 2(wo·h)h − wo
//   HalfVector, half_vector(wo, wi)                     h = normalize(wo + wi) and cos θd
//   Lobe, BrdfSample, EvalPdf                           the sample record; f and pdf at once
//   kAlphaMin, alpha_from_roughness, anisotropic_alphas
#pragma once

#include <algorithm>

#include "facet/math/color.h"
#include "facet/math/numeric.h"
#include "facet/math/vec.h"

namespace facet {

inline float cos_theta(Vec3 w) { return w.z; }
inline float abs_cos_theta(Vec3 w) { return std::abs(w.z); }
inline float sin2_theta(Vec3 w) { return w.x * w.x + w.y * w.y; }  // exact even near the pole
inline float tan2_theta(Vec3 w) { return sin2_theta(w) / (w.z * w.z); }
inline bool same_hemisphere(Vec3 a, Vec3 b) { return a.z * b.z > 0; }
inline Vec3 reflect(Vec3 wo, Vec3 h) { return 2.0f * dot(wo, h) * h - wo; }

// The half vector h = (wo + wi)/|wo + wi| and cos θd = wi·h = wo·h. cos θd is computed as
// |wo + wi|/2 (the half-angle identity), which is symmetric in wo and wi to the last bit, so
// every term built from it is exactly reciprocal in floating point.
struct HalfVector {
  Vec3 h;
  float cos_d;
};

inline HalfVector half_vector(Vec3 wo, Vec3 wi) {
  const Vec3 sum = wo + wi;
  const float len = length(sum);
  return {sum / len, 0.5f * len};
}

// Which part of the BRDF produced a sample. `none` marks a failed sample.
enum class Lobe { none, diffuse, specular, clearcoat, transmission, fuzz };

struct BrdfSample {
  Vec3 wi{0, 0, 1};
  Rgb f{};          // the whole BRDF at (wo, wi), not only the sampled lobe
  float pdf = 0;    // density of wi under the whole sampling routine (all lobes), solid angle
  Rgb weight{};     // f·|cos θi| / pdf: the Monte Carlo weight of the sample
  Lobe lobe = Lobe::none;

  bool valid() const { return pdf > 0; }
};

// f and the sampling density at one direction pair, computed together (eval_pdf).
struct EvalPdf {
  Rgb f;
  float pdf = 0;
};

// The smallest alpha facet uses. The Disney shader clamps αx, αy to 0.001: below that the GGX
// peak D = 1/(π α²) exceeds 3·10⁵ and, in float, the half vector near the peak is no longer
// resolved. roughness 0 therefore means "as smooth as float resolves", not a perfect mirror.
inline constexpr float kAlphaMin = 0.001f;

// alpha = roughness² (Burley 2012, §5.4: "perceptually more linear"), clamped to kAlphaMin.
inline float alpha_from_roughness(float roughness) {
  return std::max(kAlphaMin, roughness * roughness);
}

struct AlphaXY {
  float x, y;
};

// Burley 2012 anisotropy: aspect = √(1 − 0.9·anisotropic), αx = r²/aspect, αy = r²·aspect,
// each clamped to kAlphaMin. The 0.9 limits the aspect ratio to 10:1.
inline AlphaXY anisotropic_alphas(float roughness, float anisotropic) {
  const float aspect = std::sqrt(1.0f - 0.9f * anisotropic);
  const float a = roughness * roughness;
  return {std::max(kAlphaMin, a / aspect), std::max(kAlphaMin, a * aspect)};
}

}  // namespace facet
