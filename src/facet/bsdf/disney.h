// facet/bsdf/disney.h — the Disney principled BRDF (Burley 2012) as two models.
//
//   Model::disney2012   exactly the 2012 notes and the BRDF Explorer shader: anisotropic GGX with
//                       separable Smith G, GTR1 clearcoat with G at α = 0.25, Burley diffuse,
//                       Hanrahan–Krueger subsurface approximation, sheen.
//   Model::principled   the same parameters and look with what is known to be better:
//                       height-correlated Smith G2, Kulla–Conty multiple-scattering compensation
//                       of the specular lobe, an energy-preserving Oren–Nayar diffuse, and
//                       reciprocal albedo-scaled layering clearcoat → specular → sheen → diffuse,
//                       so that albedo ≤ 1 for every material and = 1 for white ones
//                       (docs/brdf.md lists each difference and its reason).
//
//   f = ((1/π)·mix(Fd, ss, subsurface)·C + sheen)·(1 − metallic)      DiffuseLobe
//     + D·F·G / (4 cosθi cosθo)                                       SpecularLobe (seed eq. 2)
//     + 0.25·clearcoat·Dr·Fr·Gr / (4 cosθi cosθo)                      ClearcoatLobe
//
// Each lobe is a small value type with one signature: eval(wo, wi, hv), sample(wo, u) → the
// direction or nullopt (a failed sample is explicit), pdf(wo, wi, h), in the local frame (brdf.h). DisneyBrdf sums them, picks one per sample with probabilities from
// cheap estimates of their weights (lobe_probabilities), and returns the exact density of the
// whole mixture, so that a renderer's MIS is correct.
//
// `principled` evaluates through EnergyTerms (eval_principled); its compensation terms are
// cosine-distributed and sampled by the diffuse lobe's cosine sampling.
#pragma once

#include <optional>
#include <string_view>

#include "facet/bsdf/brdf.h"
#include "facet/bsdf/energy.h"
#include "facet/bsdf/sheen.h"
#include "facet/bsdf/material.h"
#include "facet/math/frame.h"

namespace facet {

enum class Model { disney2012, principled };

std::string_view model_name(Model m);
std::optional<Model> parse_model(std::string_view name);

enum class Shadowing { separable, height_correlated };

struct BrdfOptions {
  Model model = Model::principled;
  bool g_remap = false;  // seed eq. (7): specular G uses αg = (0.5 + roughness/2)², isotropic
};

// Burley diffuse with retro-reflection (seed eqs. 8–9), blended towards the subsurface
// approximation, plus sheen; all scaled by (1 − metallic). Sampled cosine-weighted.
struct DiffuseLobe {
  Rgb base_color;
  float roughness = 0.5f;
  float subsurface = 0.0f;
  float sheen = 0.0f;
  Rgb c_sheen{1.0f};
  float weight = 1.0f;  // 1 − metallic

  Rgb eval(Vec3 wo, Vec3 wi, const HalfVector& hv) const;
  std::optional<Vec3> sample(Vec3 wo, Vec2 u) const;
  float pdf(Vec3 wo, Vec3 wi, Vec3 h) const;
};

// Anisotropic GGX with Schlick Fresnel towards white; sampled by visible normals (Heitz 2018).
struct SpecularLobe {
  AlphaXY alpha{0.25f, 0.25f};    // of the distribution D
  AlphaXY alpha_g{0.25f, 0.25f};  // of the masking term G (differs only with the G remap)
  Rgb f0{0.04f};                  // Cspec0
  Shadowing shadowing = Shadowing::separable;

  Rgb eval(Vec3 wo, Vec3 wi, const HalfVector& hv) const;
  std::optional<Vec3> sample(Vec3 wo, Vec2 u) const;
  float pdf(Vec3 wo, Vec3 wi, Vec3 h) const;
};

// GTR1 (γ = 1) with F0 = 0.04 and a fixed G alpha of 0.25, weight 0.25·clearcoat (Burley 2012,
// §5.6). Sampled proportionally to D·cosθh.
struct ClearcoatLobe {
  float alpha = 0.001f;  // mix(0.1, 0.001, clearcoatGloss), not squared
  float weight = 0.0f;   // 0.25·clearcoat
  Shadowing shadowing = Shadowing::separable;
  static constexpr float kAlphaG = 0.25f;

  float eval(Vec3 wo, Vec3 wi, const HalfVector& hv) const;
  std::optional<Vec3> sample(Vec3 wo, Vec2 u) const;
  float pdf(Vec3 wo, Vec3 wi, Vec3 h) const;
};

struct LobeProbabilities {
  float diffuse = 0, specular = 1, clearcoat = 0;
};

class DisneyBrdf {
 public:
  explicit DisneyBrdf(const DisneyMaterial& material, BrdfOptions options = {});

  Rgb eval(Vec3 wo, Vec3 wi) const;
  // u picks the direction within a lobe, u_lobe picks the lobe.
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  // Both at once, sharing the half vector: bit-identical to eval and pdf.
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const;

  LobeProbabilities lobe_probabilities(Vec3 wo) const;
  // Whether the model promises albedo ≤ 1 (checked by `facet verify`): `principled` does;
  // `disney2012` does not (its diffuse gains energy at grazing angles).
  bool energy_conserving() const { return options_.model == Model::principled; }

  const DisneyMaterial& material() const { return material_; }
  const BrdfOptions& options() const { return options_; }
  const DiffuseLobe& diffuse() const { return diffuse_; }
  const SpecularLobe& specular() const { return specular_; }
  const ClearcoatLobe& clearcoat() const { return clearcoat_; }
  // KHR_materials_sheen's fibre layer over the rest (inactive unless khr_sheen_color > 0).
  const CharlieSheen& khr_sheen() const { return khr_sheen_; }

 private:
  // Precomputed per material for `principled` (docs/brdf.md, "Energy"). Names follow the layers:
  // the substrate (sheen over the diffuse shape), the dielectric specular layer over it, the metal,
  // and the clearcoat over both.
  struct EnergyTerms {
    // The specular lobe's albedos: isotropic curves, or the anisotropic table's slices.
    AlbedoCurve spec_e, spec_es;  // E(μ), E_S(μ) at anisotropic 0 (the curves T0 is built from)
    AnisoAlbedo aniso;            // E(wo), E_S(wo) when anisotropic > 0
    bool anisotropic = false;
    SpecAlbedo avg;               // hemispherical averages of E and E_S
    float ms_scale = 0;           // 1 / (π (1 − E_avg))
    Rgb ms_dielectric, ms_metal;  // Kulla–Conty colours F_avg² E_avg / (1 − F_avg (1 − E_avg))
    Rgb f0_dielectric;            // 0.08·specular·mix(1, Ctint, specularTint)
    // The substrate: sheen over the normalised Oren–Nayar / subsurface shape.
    float diff_norm = 1;          // Oren–Nayar normalisation (max albedo 1) × (1 − subsurface)
    float ss_norm = 0;            // the subsurface shape's normalisation × subsurface
    float sigma = 0;              // Oren–Nayar σ (the roughness)
    Rgb sheen_w;                  // sheen · Csheen
    Rgb sub_max;                  // s: the substrate's largest albedo (1 when white)
    // The dielectric specular layer over the substrate, its couplings multiplied into the
    // substrate's curves node by node, and every curve eval reads packed into one node
    // (LayerNodes: one lerp of 16 floats per direction):
    //   spec_e    E(μ) (isotropic)
    //   coat_g    1 − w_cc E_cc(μ) − coat_c: the clearcoat's separable term, before clamping
    //   couple_on diel_t · T_sh(μ)/√N_sh: what reaches the Oren–Nayar shape
    //   couple_g  diel_t · g_sh(μ)/√(π ḡ_sh): the substrate's separable term
    //   diel_t    κ T0(μ) / √N_τ: the coupling of the substrate (read for sheen)
    //   diel_x    anisotropic: diel_p = κ² T0(μ) W_sub(μ) / N_τ, the product term's albedo;
    //             isotropic: diel_g = max(0, s T0(μ) − diel_p(μ)), the separable term
    LayerNodes nodes;
    Rgb diel_g_scale;             // 1 / (π ḡ_d) of the separable term s T(wo) − diel_p(μo)
    float on_a = 0, on_b = 0;     // Oren–Nayar A, B times diff_norm / π
    float ss_scale = 0;           // ss_norm / π
    // The clearcoat over both: base scaled by coat_c, plus a separable term.
    float coat_c = 1;             // min_μ T_cc(μ) (a lower bound): the base's scale
    Rgb coat_g_scale;             // ρ̄ / (π (T̄_cc − coat_c))
    float coat_g_estimate = 0;    // that term's albedo, roughly (for lobe_probabilities)
    float coat_d_scale = 0;       // w_cc (α² − 1) / (π ln α²): GTR1's constant, times the weight
    float coat_d_a2 = 0;          // α²
    float coat_spread = 0;        // T̄_cc − c
    // A tilted coat (coat normal map): π (T̄_cc − c) / ∫ g_cc(n_c·wi) cosθi dωi over the base's
    // hemisphere, so that the separable term's albedo is exactly g_cc(n_c·wo) there too.
    float coat_tilt_scale = 1;
    // D_gtr2_aniso and the Smith root in multiplications: 1/αx², 1/αy², 1/(π αx αy); αgx², αgy².
    float d_inv_ax2 = 1, d_inv_ay2 = 1, d_norm = 0, g_ax2 = 0, g_ay2 = 0;
    // The colours eval_principled reads, as Float4: the metal's C and 1 − C, the dielectric's
    // F0, 1 − F0 and F_ms, T's coefficients 1 − F_ms and F0 − F_ms, ... (C is the diffuse colour too)
    Float4 c4, one_minus_c4, ms_metal4, f04, one_minus_f04, fms4, a14, ae4, sheen_w4, sub_max4, diel_g_scale4, coat_g_scale4;
  };

  SpecAlbedo spec_albedo(Vec3 w) const;
  // kCoat: clearcoat > 0; kTiltedCoat: the coat has its own normal (one instantiation each).
  template <bool kCoat, bool kTiltedCoat>
  Rgb eval_principled(Vec3 wo, Vec3 wi, const HalfVector& hv) const;
  float coat_g(Vec3 w) const;
  float tilted_coat(Vec3 wo, Vec3 wi, const HalfVector& hv) const;
  void init_energy();
  float pdf_mixture(Vec3 wo, Vec3 wi, Vec3 h, const LobeProbabilities& p) const;
  Rgb eval_half(Vec3 wo, Vec3 wi, const HalfVector& hv) const;
  // f of the layers below, with the KHR sheen layer over them when it is active.
  Rgb with_khr_sheen(Rgb below, Vec3 wo, Vec3 wi) const {
    return khr_sheen_.active() ? below * khr_sheen_.base_scale(wo, wi) + khr_sheen_.eval(wo, wi) : below;
  }

  DisneyMaterial material_;
  BrdfOptions options_;
  DiffuseLobe diffuse_;
  SpecularLobe specular_;
  ClearcoatLobe clearcoat_;
  float diffuse_estimate_ = 0;  // wo-independent part of the diffuse lobe's weight estimate
  EnergyTerms energy_;
  // A coat normal map's coat normal (DisneyMaterial::coat_normal) when it is not +z: the coat lobe
  // is then evaluated, sampled and its density taken in this frame (tilted_coat).
  bool coat_tilted_ = false;
  Frame coat_frame_;
  CharlieSheen khr_sheen_;
};

}  // namespace facet
