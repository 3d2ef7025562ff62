// facet/bsdf/disney.cpp — see disney.h. Formulas: Burley 2012 and the BRDF Explorer's
// disney.brdf, as summarised in REFERENCES.md.
#include "facet/bsdf/disney.h"

#include <algorithm>

#include "facet/bsdf/diffuse.h"
#include "facet/bsdf/fresnel.h"
#include "facet/bsdf/gtr.h"
#include "facet/bsdf/smith.h"
#include "facet/bsdf/vndf.h"
#include "facet/sampling/warp.h"

namespace facet {

std::string_view model_name(Model m) {
  return m == Model::disney2012 ? "disney2012" : "principled";
}

std::optional<Model> parse_model(std::string_view name) {
  if (name == "disney2012") return Model::disney2012;
  if (name == "principled") return Model::principled;
  return std::nullopt;
}

namespace {

float visibility(Shadowing s, Vec3 wo, Vec3 wi, AlphaXY a) {
  return s == Shadowing::separable ? V_separable(wo, wi, a.x, a.y) : V_correlated(wo, wi, a.x, a.y);
}

}  // namespace

// ---- DiffuseLobe -------------------------------------------------------------------------------

Rgb DiffuseLobe::eval(Vec3 wo, Vec3 wi, const HalfVector& hv) const {
  if (weight == 0) return {};
  const float cos_d = hv.cos_d;
  const float fd = burley_retro_factor(wi.z, wo.z, cos_d, roughness);
  const float ss = subsurface > 0 ? hk_subsurface_factor(wi.z, wo.z, cos_d, roughness) : 0.0f;
  const Rgb lambert = base_color * (kInvPi * mix(fd, ss, subsurface));
  return (lambert + sheen_term(cos_d, sheen, c_sheen)) * weight;
}

Vec3 DiffuseLobe::sample(Vec3, Vec2 u) const { return square_to_cosine_hemisphere(u); }

float DiffuseLobe::pdf(Vec3, Vec3 wi) const { return pdf_cosine_hemisphere(wi); }

// ---- SpecularLobe ------------------------------------------------------------------------------

Rgb SpecularLobe::eval(Vec3 wo, Vec3 wi, const HalfVector& hv) const {
  const float d = D_gtr2_aniso(hv.h, alpha.x, alpha.y);
  const Rgb f = F_schlick(f0, hv.cos_d);
  return f * (d * visibility(shadowing, wo, wi, alpha_g));
}

Vec3 SpecularLobe::sample(Vec3 wo, Vec2 u) const {
  const Vec3 m = sample_vndf_ggx(wo, alpha.x, alpha.y, u);
  return reflect(wo, m);
}

// pdf(wi) = D_wo(h) / (4 wo·h) = G1(wo) D(h) / (4 cosθo) (vndf.h).
float SpecularLobe::pdf(Vec3 wo, Vec3, Vec3 h) const {
  return G1_ggx(wo, alpha.x, alpha.y) * D_gtr2_aniso(h, alpha.x, alpha.y) / (4.0f * wo.z);
}

// ---- ClearcoatLobe -----------------------------------------------------------------------------

float ClearcoatLobe::eval(Vec3 wo, Vec3 wi, const HalfVector& hv) const {
  if (weight == 0) return 0.0f;
  const float d = D_gtr1(hv.h, alpha);
  const float f = F_schlick(0.04f, hv.cos_d);
  return weight * d * f * visibility(shadowing, wo, wi, {kAlphaG, kAlphaG});
}

Vec3 ClearcoatLobe::sample(Vec3 wo, Vec2 u) const {
  const Vec3 m = sample_gtr1_h(alpha, u);
  if (dot(wo, m) <= 0) return {0, 0, -1};  // a back-facing microfacet reflects nothing
  return reflect(wo, m);
}

// pdf(wi) = D(h) cosθh / (4 wo·h): the density of h times the Jacobian of reflection.
float ClearcoatLobe::pdf(Vec3 wo, Vec3, Vec3 h) const {
  return pdf_gtr1_h(h, alpha) / (4.0f * dot(wo, h));
}

// ---- DisneyBrdf --------------------------------------------------------------------------------

DisneyBrdf::DisneyBrdf(const DisneyMaterial& m, BrdfOptions options)
    : material_(m), options_(options) {
  const Rgb c = m.base_color;
  const float lum = disney_luminance(c);
  const Rgb c_tint = lum > 0 ? c / lum : Rgb(1.0f);  // hue and saturation only
  const Shadowing shadowing =
      options.model == Model::disney2012 ? Shadowing::separable : Shadowing::height_correlated;

  diffuse_.base_color = c;
  diffuse_.roughness = m.roughness;
  diffuse_.subsurface = m.subsurface;
  diffuse_.sheen = m.sheen;
  diffuse_.c_sheen = mix(Rgb(1.0f), c_tint, m.sheen_tint);
  diffuse_.weight = 1.0f - m.metallic;

  specular_.alpha = anisotropic_alphas(m.roughness, m.anisotropic);
  if (options.g_remap) {
    const float ag = sqr(0.5f + 0.5f * m.roughness);  // seed eq. (7)
    specular_.alpha_g = {ag, ag};
  } else {
    specular_.alpha_g = specular_.alpha;
  }
  specular_.f0 = mix(m.specular * 0.08f * mix(Rgb(1.0f), c_tint, m.specular_tint), c, m.metallic);
  specular_.shadowing = shadowing;

  clearcoat_.alpha = mix(0.1f, 0.001f, m.clearcoat_gloss);
  clearcoat_.weight = 0.25f * m.clearcoat;
  clearcoat_.shadowing = shadowing;

  // Diffuse albedo ≈ lum(C); sheen adds about sheen·lum(Csheen)/10 (the cosine-weighted mean of
  // (1 − cosθd)⁵ is of that order). Only the ratio of the estimates matters.
  diffuse_estimate_ =
      diffuse_.weight * (disney_luminance(c) + 0.1f * m.sheen * disney_luminance(diffuse_.c_sheen));

  if (options.model == Model::principled) init_energy();
}

namespace {

Rgb inverse(Rgb v) { return {1.0f / v.r, 1.0f / v.g, 1.0f / v.b}; }
Rgb sqrt_rgb(Rgb v) { return {std::sqrt(v.r), std::sqrt(v.g), std::sqrt(v.b)}; }

// Kulla & Conty 2017: the multiple-scattering lobe's colour for Fresnel F0, with Schlick's
// hemispherical mean F_avg = F0 + (1 − F0)/21 at each of the bounces after the first.
Rgb kulla_conty_colour(Rgb f0, float e_avg) {
  const Rgb f_avg = f0 + (1.0f - f0) * (1.0f / 21.0f);
  Rgb out;
  for (int ch = 0; ch < 3; ++ch) {
    const float fa = f_avg[ch];
    out[ch] = fa * fa * e_avg / (1.0f - fa * (1.0f - e_avg));
  }
  return out;
}

float row_lerp(const float* rows, float param) {
  const float x = std::clamp(param, 0.0f, 1.0f) * float(energy::kEnergyRows - 1);
  const int r0 = std::min(static_cast<int>(x), energy::kEnergyRows - 2);
  return mix(rows[r0], rows[r0 + 1], x - float(r0));
}

}  // namespace

// The energy-conserving layering of `principled`, per material. With T(μ) = 1 − E_s(μ), what the
// dielectric specular layer (single + multiple scattering) transmits at μ, the diffuse below it is
//   f_d = C [ T(μo) T(μi)/T̄ · f_ON + D(μo) D(μi)/(π D̄) ],   D(μ) = T(μ) (1 − W(μ)/T̄),
// where W(μ) = ∫ T(μi) f_ON cos θi dωi comes from the tables (T is linear in F0 and in the
// Kulla–Conty colour). The first term alone would be exact for a Lambertian f_ON; D restores
// exactly what it misses for Oren–Nayar, so a white dielectric reflects 1 at every angle.
void DisneyBrdf::init_energy() {
  using namespace energy;
  const DisneyMaterial& m = material_;
  EnergyTerms& e = energy_;
  // The tables are isotropic. An anisotropic lobe seen from azimuth φ masks like an isotropic one
  // of roughness between r_y and r_x (αx, αy = r²/aspect, r²·aspect); its albedo is bounded by
  // the upper envelope of the isotropic albedos over that range, which the compensation then
  // uses: it can only undershoot, so anisotropic materials stay at or below 1.
  const float r = m.roughness;
  e.spec_e = AlbedoCurve::from_table(kSpec, kSpecAvg, r, 0);
  AlbedoCurve spec_es = AlbedoCurve::from_table(kSpec, kSpecAvg, r, 1);
  if (m.anisotropic > 0) {
    const float r_x = std::sqrt(specular_.alpha.x), r_y = std::sqrt(specular_.alpha.y);
    for (int j = 0; j <= 8; ++j) {
      const float rj = mix(r_y, std::min(1.0f, r_x), float(j) / 8.0f);
      const AlbedoCurve a = AlbedoCurve::from_table(kSpec, kSpecAvg, rj, 0), b = AlbedoCurve::from_table(kSpec, kSpecAvg, rj, 1);
      for (int k = 0; k < kEnergyMu; ++k) {
        e.spec_e.node[k] = std::max(e.spec_e.node[k], a.node[k]);
        spec_es.node[k] = std::max(spec_es.node[k], b.node[k]);
      }
    }
    e.spec_e.average = static_cast<float>(exact_average(e.spec_e.node));
    spec_es.average = static_cast<float>(exact_average(spec_es.node));
  }
  const float e_avg = e.spec_e.average, es_avg = spec_es.average;
  e.ms_scale = kInvPi / std::max(1e-6f, 1.0f - e_avg);
  const Rgb c = m.base_color;
  const float lum = disney_luminance(c);
  const Rgb c_tint = lum > 0 ? c / lum : Rgb(1.0f);
  e.f0_dielectric = m.specular * 0.08f * mix(Rgb(1.0f), c_tint, m.specular_tint);
  e.ms_dielectric = kulla_conty_colour(e.f0_dielectric, e_avg);
  e.ms_metal = kulla_conty_colour(c, e_avg);

  // T(μ) = 1 − [F0 (E − E_S) + E_S + F_ms (1 − E)], and its average.
  const Rgb f0 = e.f0_dielectric, fms = e.ms_dielectric;
  const Rgb t_avg = 1.0f - (f0 * (e_avg - es_avg) + Rgb(es_avg) + fms * (1.0f - e_avg));
  const Rgb t_avg_inv = inverse(Rgb(std::max(1e-6f, t_avg.r), std::max(1e-6f, t_avg.g), std::max(1e-6f, t_avg.b)));
  // The diffuse shape: Oren–Nayar blended towards Disney's subsurface flattening by `subsurface`
  // (each normalised); its albedo and weighted albedos blend the same way, linearly.
  const float ss = m.subsurface;
  auto blend = [&](const auto& on_table, const auto& ss_table, const auto& on_avg, const auto& ss_avg, int ch) {
    AlbedoCurve a = AlbedoCurve::from_table(on_table, on_avg, r, ch), b = AlbedoCurve::from_table(ss_table, ss_avg, r, ch);
    for (int k = 0; k < kEnergyMu; ++k) a.node[k] = mix(a.node[k], b.node[k], ss);
    a.average = mix(a.average, b.average, ss);
    return a;
  };
  const AlbedoCurve w_es = blend(kDiffW, kSSW, kDiffAvg, kSSAvg, 0);
  const AlbedoCurve w_ed = blend(kDiffW, kSSW, kDiffAvg, kSSAvg, 1);
  const AlbedoCurve w_1e = blend(kDiffW, kSSW, kDiffAvg, kSSAvg, 2);
  const AlbedoCurve e_on = blend(kDiff, kSS, kDiffAvg, kSSAvg, -1);
  Rgb t_node[kEnergyMu], d_node[kEnergyMu];
  for (int k = 0; k < kEnergyMu; ++k) {
    const float ee = e.spec_e.node[k], es = spec_es.node[k];
    t_node[k] = 1.0f - (f0 * (ee - es) + Rgb(es) + fms * (1.0f - ee));
    // W = ∫ T(μi) f_ON cos = E_ON − ∫E_S f − F0 ∫(E − E_S) f − F_ms ∫(1 − E) f
    const Rgb w = Rgb(e_on.node[k] - w_es.node[k]) - f0 * w_ed.node[k] - fms * w_1e.node[k];
    const Rgb d = t_node[k] * (1.0f - w * t_avg_inv);
    d_node[k] = {std::max(0.0f, d.r), std::max(0.0f, d.g), std::max(0.0f, d.b)};
  }
  Rgb d_avg;
  for (int ch = 0; ch < 3; ++ch) {
    float nodes[kEnergyMu];
    for (int k = 0; k < kEnergyMu; ++k) nodes[k] = d_node[k][ch];
    d_avg[ch] = static_cast<float>(exact_average(nodes));
  }
  const Rgb t_scale = sqrt_rgb(t_avg_inv);
  Rgb d_scale;
  for (int ch = 0; ch < 3; ++ch)
    d_scale[ch] = d_avg[ch] > 1e-9f ? 1.0f / std::sqrt(kPi * d_avg[ch]) : 0.0f;
  for (int k = 0; k < kEnergyMu; ++k) {
    e.diff_t.node[k] = t_node[k] * t_scale;
    e.diff_d.node[k] = d_node[k] * d_scale;
  }
  e.diff_norm = row_lerp(kDiffNorm, r) * (1.0f - ss);
  e.ss_norm = row_lerp(kSSNorm, r) * ss;
  e.sigma = r;

  e.sheen_e = AlbedoCurve::from_nodes(kSheen, kSheenAvg);
  e.sheen_w = diffuse_.c_sheen * m.sheen;
  const float sheen_min = *std::min_element(kSheen, kSheen + kEnergyMu);
  e.sheen_t_max_inv = inverse(1.0f - e.sheen_w * sheen_min);

  e.coat_e = AlbedoCurve::from_table(kCoat, kCoatAvg, m.clearcoat_gloss);
  e.coat_t_max_inv = 1.0f / (1.0f - clearcoat_.weight * row_lerp(kCoatMin, m.clearcoat_gloss));
}

// f = f_cc + T_cc(μo) T_cc(μi)/max T_cc · [ (1 − metallic) f_dielectric + metallic f_metal ]
// f_dielectric = f_sheen + T_sh(μo) T_sh(μi)/max T_sh · (f_spec(F0) + f_ms(F0) + f_d)
// f_metal      = f_spec(C) + f_ms(C)
// Layers over directional stacks divide by the maximum transmission, which bounds the albedo by 1
// whatever lies below; the diffuse layer is exact (init_energy). Every factor is symmetric in
// (wo, wi).
Rgb DisneyBrdf::eval_principled(Vec3 wo, Vec3 wi, const HalfVector& hv) const {
  const EnergyTerms& e = energy_;
  const float dv = D_gtr2_aniso(hv.h, specular_.alpha.x, specular_.alpha.y) *
                   V_correlated(wo, wi, specular_.alpha_g.x, specular_.alpha_g.y);
  const float s = schlick_weight(hv.cos_d);
  const CurvePosition po(wo.z), pi(wi.z);
  const float ms = (1.0f - e.spec_e.at(po)) * (1.0f - e.spec_e.at(pi)) * e.ms_scale;
  const float metallic = material_.metallic;
  Rgb f;
  if (metallic > 0) {
    const Rgb c = material_.base_color;
    f = (c + (1.0f - c) * s) * (dv * metallic) + e.ms_metal * (ms * metallic);
  }
  if (metallic < 1) {
    const Rgb f0 = e.f0_dielectric;
    Rgb diel = (f0 + (1.0f - f0) * s) * dv + e.ms_dielectric * ms;
    float on = e.diff_norm * fon_factor(wo, wi, e.sigma);
    if (e.ss_norm > 0) on += e.ss_norm * hk_subsurface_factor(wi.z, wo.z, hv.cos_d, e.sigma);
    on *= kInvPi;
    diel += diffuse_.base_color * (e.diff_t.at(po) * e.diff_t.at(pi) * on + e.diff_d.at(po) * e.diff_d.at(pi));
    if (material_.sheen > 0) {
      const Rgb to = 1.0f - e.sheen_w * e.sheen_e.at(po), ti = 1.0f - e.sheen_w * e.sheen_e.at(pi);
      diel = sheen_term(hv.cos_d, material_.sheen, diffuse_.c_sheen) + diel * (to * ti * e.sheen_t_max_inv);
    }
    f += diel * (1.0f - metallic);
  }
  if (clearcoat_.weight > 0) {
    const float to = 1.0f - clearcoat_.weight * e.coat_e.at(po), ti = 1.0f - clearcoat_.weight * e.coat_e.at(pi);
    f = f * (to * ti * e.coat_t_max_inv) + Rgb(clearcoat_.eval(wo, wi, hv));
  }
  return f;
}

Rgb DisneyBrdf::eval(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0 || wi.z <= 0) return {};  // a BRDF: both directions above the surface
  const HalfVector hv = half_vector(wo, wi);
  if (options_.model == Model::principled) return eval_principled(wo, wi, hv);
  Rgb f = diffuse_.eval(wo, wi, hv) + specular_.eval(wo, wi, hv);
  if (clearcoat_.weight > 0) f += Rgb(clearcoat_.eval(wo, wi, hv));
  return f;
}

// Each estimate is the lobe's reflectance seen from wo: Schlick at θo stands in for the Fresnel
// average (floored at 1/21, Schlick's hemispherical mean, so that a lobe whose F0 is 0 is still
// sampled where its Fresnel term rises at grazing angles).
LobeProbabilities DisneyBrdf::lobe_probabilities(Vec3 wo) const {
  const float s = std::max(schlick_weight(wo.z), 1.0f / 21.0f);
  const float spec = disney_luminance(mix(specular_.f0, Rgb(1.0f), s));
  const float cc = clearcoat_.weight * mix(0.04f, 1.0f, s);
  float cosine = diffuse_estimate_;
  float spec_p = spec;
  if (options_.model == Model::principled) {
    // The multiple-scattering terms are cosine-distributed: they are sampled with the diffuse lobe.
    const float e_ss = energy_.spec_e.at(wo.z);
    const Rgb ms = mix(energy_.ms_dielectric, energy_.ms_metal, material_.metallic);
    cosine += disney_luminance(ms) * (1.0f - e_ss);
    // The single-scattering lobe reflects E(μo) of what reaches it; the diffuse layer sits under
    // the dielectric coat and receives what that coat transmits.
    spec_p = spec * e_ss;
    cosine -= diffuse_estimate_ * std::min(1.0f, disney_luminance(mix(energy_.f0_dielectric, Rgb(1.0f), s)) * e_ss);
  }
  const float total = cosine + spec_p + cc;
  return {cosine / total, spec_p / total, cc / total};
}

float DisneyBrdf::pdf_mixture(Vec3 wo, Vec3 wi, const LobeProbabilities& p) const {
  const Vec3 h = half_vector(wo, wi).h;
  float pdf = p.specular * specular_.pdf(wo, wi, h);
  if (p.diffuse > 0) pdf += p.diffuse * diffuse_.pdf(wo, wi);
  if (p.clearcoat > 0) pdf += p.clearcoat * clearcoat_.pdf(wo, wi, h);
  return pdf;
}

float DisneyBrdf::pdf(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0 || wi.z <= 0) return 0.0f;
  return pdf_mixture(wo, wi, lobe_probabilities(wo));
}

BrdfSample DisneyBrdf::sample(Vec3 wo, Vec2 u, float u_lobe) const {
  if (!(wo.z > 0)) return {};
  const LobeProbabilities p = lobe_probabilities(wo);
  Vec3 wi;
  Lobe lobe;
  if (u_lobe < p.diffuse) {
    wi = diffuse_.sample(wo, u), lobe = Lobe::diffuse;
  } else if (u_lobe < p.diffuse + p.specular || p.clearcoat == 0) {
    wi = specular_.sample(wo, u), lobe = Lobe::specular;
  } else {
    wi = clearcoat_.sample(wo, u), lobe = Lobe::clearcoat;
  }
  if (!(wi.z > 0)) return {};  // reflected below the horizon: no contribution

  BrdfSample s;
  s.wi = wi;
  s.pdf = pdf_mixture(wo, wi, p);
  if (!(s.pdf > 0) || !std::isfinite(s.pdf)) return {};
  s.f = eval(wo, wi);
  s.weight = s.f * (wi.z / s.pdf);
  s.lobe = lobe;
  return s;
}

}  // namespace facet
