// facet/bsdf/openpbr.h — OpenPBR Surface (Academy Software Foundation, specification 1.1), the
// third analytic model beside disney2012 and principled: its parameters with their names,
// defaults and ranges, and its reflection as the specification's "reduction to a mixture of
// lobes" (section "Reduction to a mixture of lobes"), every microfacet lobe energy-compensated.
//
//   f = F·f_fuzz + lerp(1, 1 − E_fuzz(μo), F) · f_coated-base                     fuzz over
//   f_coated-base = C·f_coat + lerp(1, T_coat(1 − E_coat(ωo)), C) · lerp(1, Δ, C·δ) · f_base
//   f_base = lerp(f_dielectric-base, f_conductor, M)
//   f_dielectric-base = s_color·f_spec + (1 − E_spec(ωo)) · lerp(f_diffuse, f_sss, S)
//
// F = fuzz_weight, C = coat_weight, δ = coat_darkening, M = base_metalness, S = subsurface_weight.
// The lobes (docs/openpbr.md has every formula with its section of the specification):
//   f_conductor   GGX, height-correlated Smith, F82-tint Fresnel × specular_weight
//   f_spec        GGX with the exact dielectric Fresnel at the modulated IOR ratio η′s (the coat's
//                 IOR and the total-internal-reflection fix folded into ηs), tinted by specular_color
//   f_coat        GGX with the exact dielectric Fresnel at coat_ior; the base below it roughened
//                 (r′ = lerp(r, min(1, r⁴ + 2 r_c⁴)^¼, C)) and tinted by the coat's absorption
//                 T_coat = coat_color^((1/μti + 1/μto)/2) along the refracted paths
//   f_diffuse     EON: Fujii's Oren–Nayar with its analytic, reciprocal energy compensation
//                 (Portsmouth, Kutz & Hill 2025)
//   f_sss         what a BRDF can do for subsurface_weight: the dense-medium limit, an EON lobe of
//                 subsurface_color (no light bleeding; docs/openpbr.md)
//   f_fuzz        Zeltner, Burley & Chiang 2022: an LTC lobe and its albedo, as fitted in the talk
// Each GGX lobe carries its Kulla–Conty multiple-scattering lobe, so that a white metal, a white
// dielectric over a white diffuse base, a white coat over either and a white fuzz over all of
// them reflect exactly what they receive (the specification's white-furnace list).
//
// The albedos E the layering needs (E_spec, E_coat and the metal's for its compensation) depend
// on the material's own Fresnel curves, which have more parameters than a build-time table can
// hold (F82 tint, modulated IOR, coat IOR): they are integrated once per material at
// construction (LobeAlbedo), on 32 nodes in √μ (× 9 in φ when anisotropic), and the compensation
// lobes integrate to exactly the interpolant's energy (exact_average).
//
// Reciprocity: the specification's albedo-scaled layering f_top + (1 − E_top(ωo)) f_below is not
// reciprocal, nor is the view-dependent darkening Δ; every single lobe is. openpbr therefore
// claims energy conservation and positivity, not reciprocity (`facet verify` reports it).
//
// Thin film: its reflectance (thin_film_reflectance, per channel, tabulated per material on 256
// nodes uniform in the cosine inside the film) replaces the dielectric's and the metal's Fresnel factors by the fraction
// thin_film_weight, under the coat, whose index is then the medium above the film.
//
// Not expressed by this BRDF yet (refused by validate_openpbr with a one-line error rather than
// rendered wrongly): transmission_weight > 0, geometry_opacity < 1, thin-walled subsurface.
// Emission is parsed; the renderer's emitters are its lights.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "facet/bsdf/brdf.h"
#include "facet/math/color.h"
#include "facet/math/vec.h"

namespace facet {

struct OpenPbrMaterial {
  // Base
  float base_weight = 1.0f;
  Rgb base_color{0.8f};
  float base_metalness = 0.0f;
  float base_diffuse_roughness = 0.0f;
  // Specular
  float specular_weight = 1.0f;
  Rgb specular_color{1.0f};
  float specular_roughness = 0.3f;
  float specular_roughness_anisotropy = 0.0f;
  float specular_ior = 1.5f;
  // Transmission
  float transmission_weight = 0.0f;
  Rgb transmission_color{1.0f};
  float transmission_depth = 0.0f;
  Rgb transmission_scatter{0.0f};
  float transmission_scatter_anisotropy = 0.0f;
  float transmission_dispersion_scale = 0.0f;
  float transmission_dispersion_abbe_number = 20.0f;
  // Subsurface
  float subsurface_weight = 0.0f;
  Rgb subsurface_color{0.8f};
  float subsurface_radius = 1.0f;
  Rgb subsurface_radius_scale{1.0f, 0.5f, 0.25f};
  float subsurface_scatter_anisotropy = 0.0f;
  // Coat
  float coat_weight = 0.0f;
  Rgb coat_color{1.0f};
  float coat_roughness = 0.0f;
  float coat_roughness_anisotropy = 0.0f;
  float coat_ior = 1.6f;
  float coat_darkening = 1.0f;
  // Fuzz
  float fuzz_weight = 0.0f;
  Rgb fuzz_color{1.0f};
  float fuzz_roughness = 0.5f;
  // Thin film
  float thin_film_weight = 0.0f;
  float thin_film_thickness = 0.5f;  // µm
  float thin_film_ior = 1.5f;
  // Emission
  float emission_luminance = 0.0f;  // cd/m²
  Rgb emission_color{1.0f};
  // Geometry
  float geometry_opacity = 1.0f;
  bool geometry_thin_walled = false;
};

// The parameter table: every name of the specification with its kind, default and range (the
// hard range; a soft "norm" range is documentation only). Colours are one entry each; the CSV
// and structured-array doors name their channels NAME_r, NAME_g, NAME_b.
enum class OpenPbrKind { scalar, color, flag };
struct OpenPbrParam {
  std::string_view name;
  OpenPbrKind kind;
  float lo, hi;  // hi may be +∞; lo_open: the range excludes lo (the IORs' (0, ∞))
  bool lo_open;
  float soft_lo, soft_hi;  // the specification's "Norm" range (a slider's), else the range
  bool read;               // whether OpenPbrBrdf reads it (a panel shows those)
  // The member it names: one of the three, by its kind.
  float OpenPbrMaterial::*scalar = nullptr;
  Rgb OpenPbrMaterial::*colour = nullptr;
  bool OpenPbrMaterial::*flag = nullptr;
};
std::span<const OpenPbrParam> openpbr_params();
const OpenPbrParam* find_openpbr_param(std::string_view name);
// Sets a scalar (or one channel, c ∈ {0, 1, 2}, of a colour; a flag from 0 or 1) after checking
// the value against its range. Returns "" or a one-line message naming the parameter.
std::string set_openpbr_param(OpenPbrMaterial& m, std::string_view name, float value, int channel = 0);
float get_openpbr_param(const OpenPbrMaterial& m, std::string_view name, int channel = 0);
// "" when every parameter is finite and in range and the BRDF expresses it; else one line.
std::string validate_openpbr(const OpenPbrMaterial& m);

// ---- the formulas, each a function of its own (tests/bsdf/openpbr_test.cpp checks each) -------

// Specification "Microfacet model": αt = r²·√(2/(1 + (1 − a)²)), αb = (1 − a)·αt (clamped to
// kAlphaMin), so that αt² + αb² = 2 r⁴.
AlphaXY openpbr_alphas(float roughness, float anisotropy);
// "Dielectric base": the IOR ratio whose normal-incidence reflectance is ξ·F_s(η), ξ clamped to
// [0, 1/F_s]: η′ = (1 + ε)/(1 − ε), ε = sgn(η − 1)·√(ξ F_s).
float openpbr_modulated_eta(float eta, float specular_weight);
// "Metal": F82-tint, F_Schlick(μ) − b μ (1 − μ)⁶ with b fixing F(1/7) = tint·F_Schlick(1/7).
Rgb openpbr_f82(Rgb f0, Rgb tint, float mu);
// EON (Fujii Oren–Nayar): A, B; the single-scattering shape A + B·s/t (without ρ/π); its
// directional albedo Ê(μ) and hemispherical average ⟨Ê⟩ in closed form.
struct EonCoefficients {
  float a, b;
};
EonCoefficients eon_coefficients(float sigma);
float eon_fon_shape(Vec3 wo, Vec3 wi, float sigma);
float eon_albedo(float mu, float sigma);
float eon_average_albedo(float sigma);
// f_diffuse/w_d of the specification's equation [EON_brdf] for albedo parameter ρ.
Rgb eon_brdf(Vec3 wo, Vec3 wi, Rgb rho, float sigma);
// Zeltner et al. 2022: the LTC fibre lobe D(ωi | μo, α) (a density over ωi, integrating to 1 over
// the upper hemisphere) and its directional albedo E_fuzz(μo, α); α clamped to [0.01, 1] as in
// the fit's range. The lobe is in the frame whose x axis is ωo's tangential direction.
float fuzz_albedo(float mu, float roughness);
float fuzz_lobe(Vec3 wo, Vec3 wi, float roughness);
std::optional<Vec3> sample_fuzz_lobe(Vec3 wo, float roughness, Vec2 u);
// "Coat / Darkening": K_r's hemispherical Fresnel mean E_F(η) = 2∫F(μ, η) μ dμ, by quadrature.
float fresnel_average(float eta);

// "Thin-film iridescence": Belcour & Barla 2017. The reflectance of a film of index n2 and
// thickness `thickness_nm` between a medium of index n1 (above) and a base of complex index
// n3 + i k3 (below), at cos θ1 in the medium above, for natural light (the mean of s and p): the
// Airy series' constant term plus its first three harmonics, each integrated against the CIE
// 1931 observer in closed form (the paper's Gaussian fits of the colour-matching functions in the
// Fourier domain, for an equal-energy illuminant), in linear Rec. 709 scaled so that a spectrally
// flat reflectance is grey. Total internal reflection into the film reflects everything.
Rgb thin_film_reflectance(float cos1, float n1, float n2, float thickness_nm, float n3, float k3);
// Gulbrandsen 2014: the complex index n + i k whose Fresnel reflectance is r at normal incidence,
// with edge tint g (the metal's map onto a film's base; the specification's suggestion).
void gulbrandsen_index(float r, float g, float* n, float* k);

// The directional albedo of one GGX lobe (height-correlated Smith) under several Fresnel
// weightings, integrated at construction on nodes in √μ (and φ ∈ [0, π/2] when anisotropic),
// linear between nodes; average(c) is (1/π)∫E cos dω of that interpolant, exactly.
class LobeAlbedo {
 public:
  static constexpr int kMu = 32, kPhiAniso = 9, kGrid = 16, kPhiQuad = 24;
  LobeAlbedo() = default;
  // fresnel(cos θd, out) writes `channels` weightings; channel 0 is always F = 1.
  LobeAlbedo(AlphaXY alpha, int channels, const std::function<void(float, float*)>& fresnel);
  float at(Vec3 wo, int channel) const;
  float average(int channel) const { return avg_[size_t(channel)]; }

 private:
  int channels_ = 1, n_phi_ = 1;
  std::vector<float> v_;  // [phi][mu][channel]
  std::vector<float> avg_;
};

// The specification's white-furnace list ("White furnace testing"): white metal, white diffuse
// under the dielectric, white subsurface, a mix of them, all of it under a white coat and under
// white fuzz, at several roughnesses, anisotropies and IORs. Each must reflect what it receives.
struct OpenPbrNamed {
  std::string name;
  OpenPbrMaterial material;
};
std::vector<OpenPbrNamed> openpbr_furnace_list();
// "White" for the energy check of any material: every colour 1, base_weight and specular_weight
// 1 (the specification's furnace list holds only for those; weights below 1 absorb by design).
OpenPbrMaterial openpbr_white(OpenPbrMaterial m);

struct OpenPbrOptions {
  // The coat's darkening Δ uses the specification's suggested scheme; off, the coat layer is the
  // plain albedo scaling (a diagnostic for tests).
  bool coat_darkening = true;
};

class OpenPbrBrdf {
 public:
  explicit OpenPbrBrdf(const OpenPbrMaterial& material, OpenPbrOptions options = {});

  Rgb eval(Vec3 wo, Vec3 wi) const;
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const { return {eval(wo, wi), pdf(wo, wi)}; }
  bool energy_conserving() const { return true; }

  const OpenPbrMaterial& material() const { return m_; }

  // Parts, for tests and docs: each layer's weight as the reduction defines it, at ωo.
  struct Layers {
    float fuzz_albedo = 0;   // E_fuzz(μo) (white)
    Rgb coat_transmit{1.0f}; // lerp(1, T_coat(1 − E_coat), C)·lerp(1, Δ, Cδ) with ωi = ωo
    float coat_albedo = 0;   // E_coat(ωo) with its compensation
    Rgb spec_albedo;         // E_spec(ωo) with its compensation (untinted; coloured by a film)
    Rgb metal_albedo;        // E_conductor(ωo) with its compensation
    Rgb darkening{1.0f};     // Δ
  };
  Layers layers(Vec3 wo) const;
  // The base's and the coat's α after roughening, and the base dielectric's η′ (tests).
  AlphaXY base_alpha() const { return base_alpha_; }
  AlphaXY coat_alpha() const { return coat_alpha_; }
  float base_eta() const { return eta_base_; }

 private:
  struct Probabilities {
    float fuzz = 0, coat = 0, spec = 0, diffuse = 0;
  };
  Probabilities probabilities(Vec3 wo) const;
  Rgb base_eval(Vec3 wo, Vec3 wi, const HalfVector& hv) const;
  Rgb coat_tint(Vec3 wo, Vec3 wi) const;
  Rgb darkening(Vec3 wo) const;
  // The lobes' albedos at w with their compensation: what the layer below receives (1 − E).
  Rgb spec_albedo(Vec3 w) const;   // the dielectric's, untinted
  Rgb metal_albedo(Vec3 w) const;
  float coat_albedo(Vec3 w) const;
  // What of the base reaches ωo through the coat: lerp(1, T_coat(1 − E_coat(ωo)), C)·lerp(1, Δ, Cδ).
  Rgb coat_scale(Vec3 wo, Vec3 wi) const;
  float pdf_with(Vec3 wo, Vec3 wi, const Probabilities& p) const;

  OpenPbrMaterial m_;
  OpenPbrOptions options_;
  AlphaXY base_alpha_{0.09f, 0.09f}, coat_alpha_{kAlphaMin, kAlphaMin};
  float eta_base_ = 1.5f, eta_coat_ = 1.6f;
  float sigma_ = 0;
  float fuzz_rough_ = 0.5f;
  Rgb metal_f0_, metal_tint_;
  // The base lobe: channels 0 F = 1, 1–3 the dielectric's F(η′) (untinted; per channel for the
  // film's colours), 4–6 the metal's F.
  LobeAlbedo base_e_;
  // The dielectric's and the metal's Fresnel factors as functions of cos θd, with the film mixed
  // in: tabulated on kFresnelNodes nodes when thin_film_weight > 0 (else computed directly).
  static constexpr int kFresnelNodes = 256;
  std::vector<Rgb> film_diel_, film_metal_;  // the film alone, on nodes uniform in cos θ2 (film_at)
  float film_n1_ = 1, film_n2_ = 1.5f, film_t0_ = 0, film_weight_ = 0;
  // A film table at cos θd; `total` past the film's critical angle (it reflects everything, times
  // what the table's values are scaled by).
  Rgb film_at(const std::vector<Rgb>& table, float cos_d, Rgb total) const;
  Rgb fresnel_dielectric(float cos_d) const;
  Rgb fresnel_metal(float cos_d) const;
  // The coat lobe: channels 0 F = 1, 1 F(η_c).
  LobeAlbedo coat_e_;
  Rgb ms_metal_;       // Kulla–Conty colour of the metal: F_avg² E_avg / (1 − F_avg (1 − E_avg))
  Rgb ms_spec_;        // and of the dielectric
  float ms_coat_ = 0;
  float ms_base_scale_ = 0, ms_coat_scale_ = 0;  // 1 / (π (1 − E_avg)) of each lobe at F = 1
  Rgb diffuse_rho_, sss_rho_;
  float k_r_ = 0;   // the coat's internal diffuse reflection for a rough base
  float r_b_ = 0;   // the base's roughness estimate for K
  Rgb base_e0_;     // the base's albedo at normal incidence (for Δ)
  Rgb coat_t_log_;  // ln(coat_color)/2: T_coat = exp(coat_t_log_·(1/μti + 1/μto))
};

}  // namespace facet
