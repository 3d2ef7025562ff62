// facet/bsdf/energy_tables.h — precomputed directional albedos for the energy-conserving
// `principled` model (docs/brdf.md, "Energy"). The numbers are generated at build time by
// tools/gen_energy_tables.cpp (quadrature, with its error stated in the generated file) and
// checked against Monte Carlo estimates in tests/bsdf/energy_test.cpp.
//
// Every table is sampled at kEnergyMu values of x = √μ (μ = cos θ, denser towards grazing) and,
// where it has one, kEnergyRows values of its parameter: clearcoat gloss uniformly in [0, 1],
// roughness at r(p) = p (p + b)/(1 + b), p = row/(kEnergyRows − 1), b = kRowBend: three times
// denser near r = 0, where α = r² and the grazing albedo change fastest (roughness_row). Between nodes the
// tables are linear in x and in the parameter; the averages E_avg = 2∫E(μ) μ dμ stored beside
// them are exact for that interpolant, which is what makes the compensation terms integrate to
// exactly the energy they restore.
//
//   spec   GGX single scattering, height-correlated G, α = alpha_from_roughness(r):
//          [0] E(μ) with F = 1, [1] E_S(μ) with F = (1 − cosθd)⁵ (Schlick's weight)
//   diff   the normalised Fujii–Oren–Nayar lobe (diffuse.h, fon_factor) with σ = r
//   diffw  the same lobe's albedo weighted by functions of μi that make up the specular layer's
//          transmission: [0] ∫E_S(μi) f cos, [1] ∫(E − E_S)(μi) f cos, [2] ∫(1 − E(μi)) f cos
//   ss     the same for Disney's subsurface shape (diffuse.h, hk_subsurface_factor), normalised
//   ssw    as diffw, for the subsurface shape
//   coat   GTR1 clearcoat, α = mix(0.1, 0.001, gloss), G at α = 0.25, F = Schlick(0.04)
//   sheen  ∫ (1 − cosθd)⁵ cosθi dωi, the Disney sheen term's albedo per unit weight
//   sheenw the sheen term weighted by the specular layer above it: [0] ∫E(μi) sh cos, [1] ∫E_S(μi) sh cos
//   diffsh, sssh  the diffuse shapes weighted by the sheen albedo E_sh(μi) above them, times
//          [0] 1, [1] E_S(μi), [2] (E − E_S)(μi)
//   coatmax  max_μ of each coat row
//   specaniso  anisotropic GGX single scattering (αx, αy = anisotropic_alphas(r, anisotropic)):
//          [anisotropic][r][x = √μ][q][E, E_S], kAnisoRows × kEnergyRows × kEnergyMu × kAnisoT,
//          linear in each coordinate between nodes. q = ln(α(φ)/αy)/ln(αx/αy) is where the
//          projected roughness α(φ) = √(αx² cos²φ + αy² sin²φ) lies between αy and αx on a log
//          scale: the albedo is smooth in q even at a 10:1 aspect, where it changes within a few
//          degrees of φ = 90°.
//          kSpecAnisoColumnAvg holds each column's average over μ (exact_average); with the
//          column weights w_j = (2/π)∫hat_j(q(φ)) dφ of kAnisoColumnWeight (per anisotropic row,
//          as they depend on the aspect only) they give the hemispherical average.
//   charlie  KHR_materials_sheen's fibre lobe (sheen.h) at sheen roughness r (α = charlie_alpha(r)):
//          kCharlieArea the projected area P(μ) = μ(1 + Λ(μ)), exact by a 1D integral; kCharlieE the
//          lobe's albedo E(μ), integrated with P read from kCharlieArea as the library reads it
//   dielectric  the rough dielectric's single-scattering flux albedo (dielectric.h,
//          dielectric_albedo_sample): [r][ior][side][x = √μ], side 0 seen from the index-1 side
//          (relative index η = ior), side 1 from inside (1/ior); ior rows uniform in ln(ior − 1)
//          over [kDielIorMin, kDielIorMax]. kDielectricAvg holds their averages.
#pragma once

#include <cmath>

namespace facet::energy {

inline constexpr int kEnergyMu = 32;
inline constexpr int kEnergyRows = 48;
inline constexpr double kRowBend = 0.1;
inline constexpr int kAnisoRows = 16;  // uniform in ln(αy/αx) (anisotropic_of_row)
inline constexpr int kAnisoT = 13;     // q = 0, 1/12, …, 1
inline constexpr int kDielEta = 48;    // ior rows
inline constexpr double kDielIorMin = 1.01, kDielIorMax = 3.0;
// ior rows are uniform in ln(ior − 1): the albedo at grazing angles changes fastest as ior → 1
// (0.21 at 1.01, 0.42 at 1.04, 0.60 at 1.1 for μ = 0.05, r = 0.5), slowly above 2.
inline double ior_of_row(int row) {
  return 1 + (kDielIorMin - 1) * std::pow((kDielIorMax - 1) / (kDielIorMin - 1), double(row) / (kDielEta - 1));
}
inline float ior_row(float ior) {
  const double x = (double(ior) - 1) / (kDielIorMin - 1);
  const double r = x > 0 ? std::log(x) / std::log((kDielIorMax - 1) / (kDielIorMin - 1)) * (kDielEta - 1) : 0.0;
  return float(r < 0 ? 0 : r > kDielEta - 1 ? kDielEta - 1 : r);
}

// The roughness of a row, and the (continuous) row of a roughness.
inline double roughness_of_row(int row) {
  const double p = double(row) / (kEnergyRows - 1);
  return p * (p + kRowBend) / (1 + kRowBend);
}
float roughness_row(float roughness);  // in [0, kEnergyRows − 1]
// Anisotropic rows are uniform in the log of the aspect ratio ρ = αy/αx = 1 − 0.9 anisotropic,
// from 1 to 0.1: αx = r²/√ρ grows steeply as anisotropic → 1, and the albedo with it.
inline double anisotropic_of_row(int row) {
  const double s = double(row) / (kAnisoRows - 1);
  return (1 - std::pow(0.1, s)) / 0.9;
}
float anisotropic_row(float anisotropic);  // in [0, kAnisoRows − 1]
inline float gloss_row(float gloss) { return (gloss < 0 ? 0 : gloss > 1 ? 1 : gloss) * float(kEnergyRows - 1); }

extern const float kSpec[kEnergyRows][kEnergyMu][2];
extern const float kSpecAvg[kEnergyRows][2];
extern const float kDiff[kEnergyRows][kEnergyMu];
extern const float kDiffAvg[kEnergyRows];
extern const float kDiffNorm[kEnergyRows];  // the FON normalisation that puts max_μ E at 1
extern const float kDiffW[kEnergyRows][kEnergyMu][3];
extern const float kSS[kEnergyRows][kEnergyMu];
extern const float kSSAvg[kEnergyRows];
extern const float kSSNorm[kEnergyRows];
extern const float kSSW[kEnergyRows][kEnergyMu][3];
extern const float kCoat[kEnergyRows][kEnergyMu];
extern const float kCoatAvg[kEnergyRows];
extern const float kSheen[kEnergyMu];
extern const float kSheenAvg;
extern const float kCoatMax[kEnergyRows];
extern const float kSheenW[kEnergyRows][kEnergyMu][2];
extern const float kDiffWSh[kEnergyRows][kEnergyMu][3];
extern const float kSSWSh[kEnergyRows][kEnergyMu][3];
extern const float kCharlieArea[kEnergyRows][kEnergyMu];
extern const float kCharlieAreaAvg[kEnergyRows];
extern const float kCharlieE[kEnergyRows][kEnergyMu];
extern const float kCharlieEAvg[kEnergyRows];
extern const float kAnisoColumnWeight[kAnisoRows][kAnisoT];  // the φ-average: Σ_j w_j E_j
extern const float kSpecAniso[kAnisoRows][kEnergyRows][kEnergyMu][kAnisoT][2];
extern const float kSpecAnisoColumnAvg[kAnisoRows][kEnergyRows][kAnisoT][2];
extern const float kDielectric[kEnergyRows][kDielEta][2][kEnergyMu];
extern const float kDielectricAvg[kEnergyRows][kDielEta][2];
extern const double kDielectricQuadratureError;  // Gauss–Legendre 64² vs 128², sampled entries
extern const double kQuadratureError;  // largest change between two quadrature resolutions
extern const double kAnisoQuadratureError;  // the same for kSpecAniso (Gauss–Legendre 64² vs 128², sampled entries)

}  // namespace facet::energy
