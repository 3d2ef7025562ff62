// facet/bsdf/dielectric.h — rough dielectric interfaces: GGX reflection and refraction (Walter et
// al. 2007, "Microfacet Models for Refraction through Rough Surfaces"), and thin-walled sheets
// (Burley 2015, "Extending the Disney BRDF to a BSDF with Integrated Subsurface Scattering", §3).
//
// Frame: the local shading frame of brdf.h, with one difference — directions may lie on either
// side. The +z side has index 1, the −z side index η (relative: only the ratio matters); an
// object's renderer turns η into 1/η when the viewer is inside (DielectricBsdf::flipped).
//
//   refract(wo, m, η, &wt)          Snell's law about m (wo·m > 0, η = n_far / n_near); false
//                                   under total internal reflection
//   G2_transmission(Λo, Λi)         Heitz 2014 eq. 100: height-correlated masking-shadowing for
//                                   a pair on opposite sides, B(1 + Λo, 1 + Λi)
//   dielectric_albedo_sample(...)   the flux weight of one visible-normal sample (reflection
//                                   with probability F, refraction otherwise): the integrand of
//                                   the single-scattering albedo E(μ, α, η) the energy tables hold
//   DielectricBsdf                  the rough dielectric (solid) or thin sheet, with multiple
//                                   scattering restored by energy compensation (dielectric.cpp)
//
// Radiance and reciprocity. eval returns the radiance BSDF: for refraction f = η_o² S(wo, wi)
// with S symmetric (Walter eq. 21), so f(wo, wi)/η_o² = f(wi, wo)/η_i², η_o, η_i the indices on
// the sides of wo and wi. The flux a direction pair carries is f·(η_i/η_o)²: the albedo that
// energy conservation bounds is ∫ f |cos θi| (η_i/η_o)² dωi (flux_scale), 1 for clear glass.
#pragma once

#include <cmath>

#include "facet/bsdf/brdf.h"
#include "facet/bsdf/energy.h"
#include "facet/bsdf/fresnel.h"
#include "facet/bsdf/smith.h"
#include "facet/bsdf/vndf.h"
#include "facet/math/color.h"

namespace facet {

// The index range of transmissive materials: an ior below 1.01 is taken as 1.01 (at 1 the rough
// refraction is a delta the microfacet form cannot represent), above 3 as 3.
inline constexpr float kMinIor = float(energy::kDielIorMin), kMaxIor = float(energy::kDielIorMax);

inline bool refract(Vec3 wo, Vec3 m, float eta, Vec3* wt) {
  const float c = dot(wo, m);
  const float s2t = (1.0f - c * c) / (eta * eta);
  if (s2t >= 1.0f) return false;
  const float ct = std::sqrt(1.0f - s2t);
  *wt = normalize(-wo / eta + (c / eta - ct) * m);
  return true;
}

// ln Γ(x) for x ≥ 1: shifted by four, then Stirling's series to z⁻⁵ (error below 10⁻⁸ at z = 5).
inline double log_gamma_ge1(double x) {
  const double z = x + 4.0;
  const double iz = 1.0 / z, iz2 = iz * iz;
  const double stirling = (z - 0.5) * std::log(z) - z + 0.91893853320467274 +
                          iz * (1.0 / 12 - iz2 * (1.0 / 360 - iz2 * (1.0 / 1260)));
  return stirling - std::log(x * (x + 1) * (x + 2) * (x + 3));
}

// B(1 + Λo, 1 + Λi) = Γ(1 + Λo) Γ(1 + Λi) / Γ(2 + Λo + Λi): the probability that a point seen
// from above along wo is also seen from below along wi, heights correlated (Heitz 2014, §6).
inline float G2_transmission(float lambda_o, float lambda_i) {
  if (!(lambda_o < 1e7f) || !(lambda_i < 1e7f)) return 0.0f;
  const double a = 1.0 + lambda_o, b = 1.0 + lambda_i;
  return float(std::exp(log_gamma_ge1(a) + log_gamma_ge1(b) - log_gamma_ge1(a + b)));
}

// Flux weight of the visible normal m sampled for wo (wo.z > 0, index 1 above, η below):
// reflection with probability F contributes G2/G1(wo), refraction with 1 − F the same with the
// transmission G2; a direction that lands on the wrong side contributes nothing.
inline double dielectric_albedo_sample(Vec3 wo, Vec3 m, float alpha, float eta, bool thin) {
  const float lo = lambda_ggx(wo, alpha, alpha);
  const float F = F_dielectric(dot(wo, m), eta);
  double sum = 0;
  const Vec3 wr = reflect(wo, m);
  const float g_r = wr.z > 0 ? (1.0f + lo) / (1.0f + lo + lambda_ggx(wr, alpha, alpha)) : 0.0f;
  if (thin) return g_r;  // a sheet transmits the mirror image of its reflection: F + (1 − F)
  sum += F * g_r;
  Vec3 wt;
  if (F < 1 && refract(wo, m, eta, &wt) && wt.z < 0) sum += (1.0 - F) * (1.0 + lo) * G2_transmission(lo, lambda_ggx(wt, alpha, alpha));
  return sum;
}

// The rough dielectric of a transmissive material, for one roughness and ior. Solid: GGX
// reflection and refraction with exact Fresnel; thin: reflection with F, and its mirror image
// through the sheet with 1 − F (no refraction offset: leaves, paper). Transmission is tinted by
// `tint` (baseColor) at every crossing; reflection is not. The energy a single scattering event
// loses, 1 − E(μ), comes back as a reciprocal diffuse-like lobe on each side (docs/brdf.md,
// "Transmission"), so that every white interface reflects and transmits exactly what it receives.
class DielectricBsdf {
 public:
  DielectricBsdf() = default;
  DielectricBsdf(float roughness, float ior, bool thin, Rgb tint);

  // The same interface seen from the other side: η ↔ 1/η (a sheet is the same from both).
  DielectricBsdf flipped() const;

  Rgb eval(Vec3 wo, Vec3 wi) const { return eval_pdf(wo, wi).f; }
  float pdf(Vec3 wo, Vec3 wi) const { return eval_pdf(wo, wi).pdf; }
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const;
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const;

  // (η_i/η_o)²: the factor that turns f into the flux a pair carries (1 on the same side).
  float flux_scale(Vec3 wo, Vec3 wi) const;
  float eta() const { return eta_; }
  float alpha() const { return alpha_; }
  bool thin() const { return thin_; }
  // The single-scattering albedo seen from the side of wo (flux; the energy tables).
  float single_albedo(Vec3 wo) const;

  // Reference mode: sample() follows the microfacet random walk instead (random_walk.h; every
  // order of scattering simulated, weight 1/flux_scale, tint on a crossing). Sample-only — eval
  // and pdf keep the compensated model — so only a BRDF-sampling estimator may use it
  // (RenderSettings::glass_walk). Solid interfaces only.
  void set_walk_reference(bool on) { walk_ = on && !thin_; }
  bool walk_reference() const { return walk_; }

 private:
  struct Side {
    AlbedoCurve e;      // single-scattering flux albedo E(μ) seen from this side
    float k_reflect = 0;  // share of the missing energy 1 − E returned on this side
    // Directions distributed as the energy a single scattering event loses, the compensation
    // lobes' exact shape: density (1 − E(μ)) μ / (π loss), loss = 2∫(1 − E) μ dμ, for E linear
    // in x = √μ between nodes; cdf[k] is the mass below node k (build_cdf).
    float cdf[energy::kEnergyMu] = {};
    float loss = 0;
  };
  static void build_cdf(Side& s);
  static Vec3 sample_loss(const Side& s, Vec2 u);
  static float pdf_loss(const Side& s, float mu);
  // Canonical form: wo.z > 0 (the side `top`), the other side `bottom`, η = n_bottom/n_top.
  // c: the transmission kernel's constant in that orientation (f_ms = c (1 − E_o)(1 − E_i)/π);
  // flipped: the canonical frame is this interface's turned over (wo was on its −z side).
  EvalPdf eval_canonical(Vec3 wo, Vec3 wi, float eta, const Side& top, const Side& bottom, float c, bool flipped) const;
  BrdfSample sample_canonical(Vec3 wo, Vec2 u, float u_lobe, float eta, const Side& top, const Side& bottom, float c,
                              bool flipped) const;
  BrdfSample sample_walk(Vec3 wo, Vec2 u, float u_lobe) const;

  float alpha_ = kAlphaMin, eta_ = 1.5f;
  bool thin_ = false, walk_ = false;
  Rgb tint_{1.0f};
  Side top_, bottom_;  // seen from +z (index 1) and from −z (index η)
  float c_transmit_ = 0;  // the symmetric transmission kernel's constant c (S_ms = c (1 − E_o)(1 − E_i)/π)
};

}  // namespace facet
