// facet/bsdf/disney.cpp — see disney.h. Formulas: Burley 2012 and the BRDF Explorer's
// disney.brdf, as summarised in REFERENCES.md.
#include "facet/bsdf/disney.h"

#include <algorithm>
#include <limits>

#include "facet/bsdf/conversions.h"
#include "facet/bsdf/diffuse.h"
#include "facet/bsdf/fresnel.h"
#include "facet/math/quadrature.h"
#include "facet/bsdf/gtr.h"
#include "facet/bsdf/smith.h"
#include "facet/bsdf/vndf.h"
#include "facet/sampling/warp.h"

namespace facet {

float energy::roughness_row(float roughness) {
  const double r = std::clamp(double(roughness), 0.0, 1.0), b = kRowBend;
  const double p = 0.5 * (-b + std::sqrt(b * b + 4 * (1 + b) * r));
  return std::clamp(float(p * (kEnergyRows - 1)), 0.0f, float(kEnergyRows - 1));
}

float energy::anisotropic_row(float anisotropic) {
  const double rho = 1 - 0.9 * std::clamp(double(anisotropic), 0.0, 1.0);
  return std::clamp(float(std::log(rho) / std::log(0.1) * (kAnisoRows - 1)), 0.0f, float(kAnisoRows - 1));
}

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

std::optional<Vec3> DiffuseLobe::sample(Vec3, Vec2 u) const { return square_to_cosine_hemisphere(u); }

float DiffuseLobe::pdf(Vec3, Vec3 wi, Vec3) const { return pdf_cosine_hemisphere(wi); }

// ---- SpecularLobe ------------------------------------------------------------------------------

Rgb SpecularLobe::eval(Vec3 wo, Vec3 wi, const HalfVector& hv) const {
  const float d = D_gtr2_aniso(hv.h, alpha.x, alpha.y);
  const Rgb f = F_schlick(f0, hv.cos_d);
  return f * (d * visibility(shadowing, wo, wi, alpha_g));
}

std::optional<Vec3> SpecularLobe::sample(Vec3 wo, Vec2 u) const {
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

std::optional<Vec3> ClearcoatLobe::sample(Vec3 wo, Vec2 u) const {
  const Vec3 m = sample_gtr1_h(alpha, u);
  if (dot(wo, m) <= 0) return std::nullopt;  // a back-facing microfacet reflects nothing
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
    const float ag = alpha_g_remap(m.roughness);  // seed eq. (7)
    specular_.alpha_g = {ag, ag};
  } else {
    specular_.alpha_g = specular_.alpha;
  }
  specular_.f0 = mix(f0_from_specular(m.specular) * mix(Rgb(1.0f), c_tint, m.specular_tint), c, m.metallic);
  specular_.shadowing = shadowing;

  clearcoat_.alpha = clearcoat_alpha(m.clearcoat_gloss);
  clearcoat_.weight = 0.25f * m.clearcoat;
  clearcoat_.shadowing = shadowing;
  if (const Vec3 nc = m.coat_normal; nc.z < 1.0f - 1e-6f) {
    coat_tilted_ = true;
    coat_frame_ = Frame::from_normal(normalize(nc));
  }

  // Diffuse albedo ≈ lum(C); sheen adds about sheen·lum(Csheen)/10 (the cosine-weighted mean of
  // (1 − cosθd)⁵ is of that order). Only the ratio of the estimates matters.
  diffuse_estimate_ =
      diffuse_.weight * (disney_luminance(c) + 0.1f * m.sheen * disney_luminance(diffuse_.c_sheen));
  if (std::max({m.khr_sheen_color.r, m.khr_sheen_color.g, m.khr_sheen_color.b}) > 0)
    khr_sheen_ = CharlieSheen(m.khr_sheen_color, m.khr_sheen_roughness);

  if (options.model != Model::principled) {
    // disney2012 samples its specular lobe by what it reflects, F·E_ss(μo) (lobe_probabilities).
    energy_.spec_e = AlbedoCurve::from_table(energy::kSpec, energy::kSpecAvg, energy::roughness_row(m.roughness), 0);
  } else {
    init_energy();
    if (coat_tilted_ && clearcoat_.weight > 0 && energy_.coat_spread > 1e-7f) {
      // ∫ g_cc(n_c·wi) cosθi dωi: Gauss–Legendre in cosθi, the midpoint rule in φ (periodic).
      static const GaussLegendre q(8);
      constexpr int kPhi = 32;
      double k = 0;
      for (size_t i = 0; i < q.x.size(); ++i) {
        const float mu = float(q.x[i]), st = std::sqrt(1.0f - mu * mu);
        for (int j = 0; j < kPhi; ++j) {
          const float phi = kTwoPi * (float(j) + 0.5f) / kPhi;
          const Vec3 wi{st * std::cos(phi), st * std::sin(phi), mu};
          k += q.w[i] * mu * coat_g(wi);
        }
      }
      k *= double(kTwoPi) / kPhi;
      if (k > 1e-9) energy_.coat_tilt_scale = float(double(kPi) * energy_.coat_spread / k);
    }
  }
}

// The coat lobe in the frame of its own normal. The rendering integral weighs it by the base's
// cosine, not the coat's: k = min(1, cosθi'/cosθi)·min(1, cosθo'/cosθo) (primes: to the coat
// normal) keeps it symmetric and its albedo at most the coat's own E_cc(cosθo'), so a tilted coat
// never adds energy (docs/brdf.md).
float DisneyBrdf::tilted_coat(Vec3 wo, Vec3 wi, const HalfVector& hv) const {
  const Vec3 lo = coat_frame_.to_local(wo), li = coat_frame_.to_local(wi);
  if (!(lo.z > 0) || !(li.z > 0)) return 0.0f;  // below the coat's horizon: the coat reflects nothing
  const float k = std::min(1.0f, lo.z / wo.z) * std::min(1.0f, li.z / wi.z);
  return k * clearcoat_.eval(lo, li, HalfVector{coat_frame_.to_local(hv.h), hv.cos_d});
}

// What a tilted coat passes, past c, at the cosine of w to its own normal (the kCoatG curve).
float DisneyBrdf::coat_g(Vec3 w) const {
  using N = LayerNodes;
  const CurvePosition p(std::clamp(dot(w, coat_frame_.n), 1e-4f, 1.0f));
  const float* a = energy_.nodes.v[p.i];
  const float* b = energy_.nodes.v[p.i + 1];
  return std::max(0.0f, a[N::kCoatG] + (b[N::kCoatG] - a[N::kCoatG]) * p.t);
}

namespace {

float row_lerp(const float* rows, float row) {
  const float x = std::clamp(row, 0.0f, float(energy::kEnergyRows - 1));
  const int r0 = std::min(static_cast<int>(x), energy::kEnergyRows - 2);
  return mix(rows[r0], rows[r0 + 1], x - float(r0));
}

}  // namespace

// The energy-conserving layering of `principled`, per material (docs/brdf.md, "Energy"). Every
// layer follows one rule: what a layer does not reflect reaches the layer below, and what the
// coupling of the two misses comes back as a separable term g(wo) g(wi)/(π ḡ), whose albedo is
// exactly g(wo). From the bottom:
//   substrate  f_sub = sheen + C [T_sh(μo) T_sh(μi)/N_sh f_ON + g_sh g_sh/(π ḡ_sh)],
//              T_sh = 1 − sheen_w E_sh, W_sh = ∫T_sh f_ON cos, g_sh = T_sh (1 − W_sh/N_sh):
//              albedo sheen_w E_sh + C T_sh, which is 1 for a white material.
//   dielectric f_d = f_spec(F0) + F_ms f_ms + κ² T0(μo) T0(μi)/N_τ f_sub + g_d g_d/(π ḡ_d),
//              T(wo) = 1 − [F0 (E − E_S) + E_S + F_ms (1 − E)] what the specular layer transmits
//              (anisotropic: a function of θo and φo), T0 the same at anisotropic 0, κ the largest
//              factor with κ T0(μo) ≤ T(wo), W_sub = ∫T0 f_sub cos from the tables, and
//              g_d(wo) = s T(wo) − κ² T0(μo) W_sub(μo)/N_τ: albedo 1 − (1 − s) T(wo).
//   metal      f_m = f_spec(C) + F_ms(C) f_ms, Kulla–Conty with the anisotropic E(wo).
//   clearcoat  f = f_cc + c [(1 − m) f_d + m f_m] + ρ̄ (T_cc(μo) − c)(T_cc(μi) − c)/(π (T̄_cc − c)),
//              c = min T_cc: albedo E_cc + c E_base + ρ̄ (T_cc − c), 1 for a white material.
// The normalisations N are chosen so that every g ≥ 0; all terms are symmetric in (wo, wi).
void DisneyBrdf::init_energy() {
  using namespace energy;
  const DisneyMaterial& m = material_;
  EnergyTerms& e = energy_;
  const float r = m.roughness, row = roughness_row(r), gloss = gloss_row(m.clearcoat_gloss);
  e.spec_e = AlbedoCurve::from_table(kSpec, kSpecAvg, row, 0);
  e.spec_es = AlbedoCurve::from_table(kSpec, kSpecAvg, row, 1);
  e.anisotropic = m.anisotropic > 0 && !options_.g_remap;
  if (e.anisotropic) {
    e.aniso = AnisoAlbedo(r, m.anisotropic);
    e.avg = e.aniso.average();
  } else {
    e.avg = {e.spec_e.average, e.spec_es.average};
  }
  const float e_avg = e.avg.e, es_avg = e.avg.es;
  e.ms_scale = kInvPi / std::max(1e-6f, 1.0f - e_avg);
  const Rgb c = m.base_color;
  const float lum = disney_luminance(c);
  const Rgb c_tint = lum > 0 ? c / lum : Rgb(1.0f);
  e.f0_dielectric = f0_from_specular(m.specular) * mix(Rgb(1.0f), c_tint, m.specular_tint);
  e.ms_dielectric = kulla_conty_colour(e.f0_dielectric, e_avg);
  e.ms_metal = kulla_conty_colour(c, e_avg);
  const Rgb f0 = e.f0_dielectric, fms = e.ms_dielectric;

  // ---- the substrate ----
  const float ss = m.subsurface;
  // Only the tables a material's lobes need are read: no subsurface, no sheen, no coat, no work.
  auto blend = [&](const auto& on_table, const auto& ss_table, const auto& on_avg, const auto& ss_avg, int ch) {
    AlbedoCurve a = AlbedoCurve::from_table(on_table, on_avg, row, ch);
    if (ss > 0) {
      const AlbedoCurve b = AlbedoCurve::from_table(ss_table, ss_avg, row, ch);
      for (int k = 0; k < kEnergyMu; ++k) a.node[k] = mix(a.node[k], b.node[k], ss);
      a.average = mix(a.average, b.average, ss);
    }
    return a;
  };
  const AlbedoCurve e_on = blend(kDiff, kSS, kDiffAvg, kSSAvg, -1);
  AlbedoCurve w_on[3], w_sh[3];  // ∫ {E_S, E − E_S, 1 − E} f cos, and ∫ E_sh {1, E_S, E − E_S} f cos
  for (int i = 0; i < 3; ++i) w_on[i] = blend(kDiffW, kSSW, kDiffAvg, kSSAvg, i);
  AlbedoCurve sheen_w0, sheen_w1;
  if (m.sheen > 0) {
    for (int i = 0; i < 3; ++i) w_sh[i] = blend(kDiffWSh, kSSWSh, kDiffAvg, kSSAvg, i);
    sheen_w0 = AlbedoCurve::from_table(kSheenW, kDiffAvg, row, 0), sheen_w1 = AlbedoCurve::from_table(kSheenW, kDiffAvg, row, 1);
  }
  e.diff_norm = row_lerp(kDiffNorm, row) * (1.0f - ss);
  e.ss_norm = row_lerp(kSSNorm, row) * ss;
  e.sigma = r;
  e.sheen_w = m.sheen > 0 ? diffuse_.c_sheen * m.sheen : Rgb(0.0f);
  const Rgb sw = e.sheen_w;

  Rgb t_sh[kEnergyMu], w_shn[kEnergyMu], g_sh[kEnergyMu];
  Rgb n_sh = 1.0f - sw * kSheenAvg;  // N_sh ≥ T̄_sh and ≥ every W_sh
  for (int k = 0; k < kEnergyMu; ++k) {
    t_sh[k] = 1.0f - sw * kSheen[k];
    w_shn[k] = Rgb(e_on.node[k]) - sw * w_sh[0].node[k];
    for (int ch = 0; ch < 3; ++ch) n_sh[ch] = std::max(n_sh[ch], w_shn[k][ch]);
  }
  Rgb sub_max(0.0f), inv_n_sh;
  for (int ch = 0; ch < 3; ++ch) inv_n_sh[ch] = 1.0f / n_sh[ch];
  for (int k = 0; k < kEnergyMu; ++k) {
    for (int ch = 0; ch < 3; ++ch) g_sh[k][ch] = std::max(0.0f, t_sh[k][ch] * (1.0f - w_shn[k][ch] * inv_n_sh[ch]));
    const Rgb albedo = sw * kSheen[k] + c * t_sh[k];
    for (int ch = 0; ch < 3; ++ch) sub_max[ch] = std::max(sub_max[ch], albedo[ch]);
  }
  for (int ch = 0; ch < 3; ++ch) sub_max[ch] = std::clamp(sub_max[ch], 1e-6f, 1.0f);
  e.sub_max = sub_max;
  const Rgb g_sh_avg = rgb_average(g_sh);
  Rgb g_sh_scale, t_sh_scale;
  for (int ch = 0; ch < 3; ++ch) {
    g_sh_scale[ch] = g_sh_avg[ch] > 1e-9f ? 1.0f / std::sqrt(kPi * g_sh_avg[ch]) : 0.0f;
    t_sh_scale[ch] = 1.0f / std::sqrt(n_sh[ch]);
  }

  // ---- the dielectric specular layer over it ----
  // T0 = (1 − F_ms) − (F0 − F_ms) E0 − (1 − F0) E_S0: linear in the curves the tables weight by.
  const Rgb a1 = 1.0f - fms, ae = f0 - fms, as = 1.0f - f0;
  Rgb t0[kEnergyMu];
  for (int k = 0; k < kEnergyMu; ++k) t0[k] = a1 - ae * e.spec_e.node[k] - as * e.spec_es.node[k];
  // κ: the largest factor with κ T0(μ) ≤ T(μ, φ) at every node (T − κ T0 is bilinear in a cell,
  // so it holds between nodes too).
  Rgb kappa(1.0f);
  if (e.anisotropic) {
    for (int k = 0; k < kEnergyMu; ++k) {
      // min over j of T/T0 is (min over j of T)/T0: one division per node.
      Rgb t_min(std::numeric_limits<float>::infinity());
      for (int j = 0; j < kAnisoT; ++j) {
        const SpecAlbedo n = e.aniso.node(k, j);
        const Rgb t = a1 - ae * n.e - as * n.es;
        for (int ch = 0; ch < 3; ++ch) t_min[ch] = std::min(t_min[ch], t[ch]);
      }
      for (int ch = 0; ch < 3; ++ch)
        if (t0[k][ch] > 1e-6f) kappa[ch] = std::min(kappa[ch], std::max(0.0f, t_min[ch]) / t0[k][ch]);
    }
  }
  // W_sub = ∫ T0(μi) f_sub cos dωi, with C and the sheen colour.
  const Rgb avg_t0_g = rgb_average_product(t0, g_sh);
  Rgb g_share;  // ∫T0 g_sh cos / ḡ_sh: what the separable term hands on, per unit g_sh(μo)
  for (int ch = 0; ch < 3; ++ch) g_share[ch] = g_sh_avg[ch] > 1e-9f ? avg_t0_g[ch] / g_sh_avg[ch] : 0.0f;
  const bool sheen = m.sheen > 0;
  Rgb w_sub[kEnergyMu];
  for (int k = 0; k < kEnergyMu; ++k) {
    const Rgb t0_on = a1 * e_on.node[k] - a1 * w_on[0].node[k] - ae * w_on[1].node[k];
    if (sheen) {
      const Rgb t0_sheen = a1 * kSheen[k] - ae * sheen_w0.node[k] - as * sheen_w1.node[k];
      const Rgb t0_esh_on = a1 * w_sh[0].node[k] - a1 * w_sh[1].node[k] - ae * w_sh[2].node[k];
      w_sub[k] = sw * t0_sheen + c * (t_sh[k] * (t0_on - sw * t0_esh_on) * inv_n_sh + g_sh[k] * g_share);
    } else {
      w_sub[k] = c * (t0_on * inv_n_sh + g_sh[k] * g_share);
    }
  }
  const Rgb t0_avg = rgb_average(t0);
  Rgb w_sub_max(0.0f);  // N_τ ≥ κ T̄0 and ≥ κ W_sub/s
  for (int k = 0; k < kEnergyMu; ++k)
    for (int ch = 0; ch < 3; ++ch) w_sub_max[ch] = std::max(w_sub_max[ch], w_sub[k][ch]);
  Rgb n_tau, t_scale, p_scale;
  for (int ch = 0; ch < 3; ++ch) {
    n_tau[ch] = std::max({1e-9f, kappa[ch] * t0_avg[ch], kappa[ch] * w_sub_max[ch] / sub_max[ch]});
    t_scale[ch] = kappa[ch] / std::sqrt(n_tau[ch]);
    p_scale[ch] = kappa[ch] * kappa[ch] / n_tau[ch];
  }
  Rgb p[kEnergyMu], diel_g[kEnergyMu];
  for (int k = 0; k < kEnergyMu; ++k)
    for (int ch = 0; ch < 3; ++ch) {
      const float diel_t = t0[k][ch] * t_scale[ch];
      p[k][ch] = t0[k][ch] * w_sub[k][ch] * p_scale[ch];
      diel_g[k][ch] = std::max(0.0f, sub_max[ch] * t0[k][ch] - p[k][ch]);
      float* node = e.nodes.v[k];
      node[LayerNodes::kDielT + ch] = diel_t;
      node[LayerNodes::kCoupleOn + ch] = diel_t * t_sh[k][ch] * t_sh_scale[ch];
      node[LayerNodes::kCoupleG + ch] = diel_t * g_sh[k][ch] * g_sh_scale[ch];
      node[LayerNodes::kDielX + ch] = e.anisotropic ? p[k][ch] : diel_g[k][ch];
    }
  for (int k = 0; k < kEnergyMu; ++k) e.nodes.v[k][LayerNodes::kSpecE] = e.spec_e.node[k];
  const Rgb t_avg = a1 - ae * e_avg - as * es_avg;
  // ḡ_d: of s T(wo) − diel_p(μo), or, isotropic, of the diel_g curve itself (the same unless clamped).
  const Rgb g_d_avg = e.anisotropic ? sub_max * t_avg - rgb_average(p) : rgb_average(diel_g);
  for (int ch = 0; ch < 3; ++ch) e.diel_g_scale[ch] = g_d_avg[ch] > 1e-9f ? 1.0f / (kPi * g_d_avg[ch]) : 0.0f;
  const float on_a = 1.0f / (1.0f + (kPiOver2 - 2.0f / 3.0f) * r);  // fon_factor's A and B = σA
  e.on_a = e.diff_norm * on_a * kInvPi, e.on_b = e.diff_norm * r * on_a * kInvPi;
  e.ss_scale = e.ss_norm * kInvPi;

  // ---- the clearcoat over everything ----
  const float wcc = clearcoat_.weight;
  AlbedoCurve coat_e;  // the clearcoat lobe's albedo per unit weight
  if (wcc > 0) coat_e = AlbedoCurve::from_table(kCoat, kCoatAvg, gloss);
  e.coat_c = 1.0f - wcc * row_lerp(kCoatMax, gloss);
  for (int k = 0; k < kEnergyMu; ++k) e.nodes.v[k][LayerNodes::kCoatG] = 1.0f - wcc * coat_e.node[k] - e.coat_c;
  const float a2 = sqr(clearcoat_.alpha);  // D_gtr1 = (α² − 1) / (π ln α² (1 + (α² − 1) cos²θh))
  e.coat_d_a2 = a2;
  e.coat_d_scale = wcc * (a2 - 1.0f) / (kPi * std::log(a2));
  const AlphaXY a = specular_.alpha, ag = specular_.alpha_g;
  e.d_inv_ax2 = 1.0f / (a.x * a.x), e.d_inv_ay2 = 1.0f / (a.y * a.y), e.d_norm = 1.0f / (kPi * a.x * a.y);
  e.g_ax2 = ag.x * ag.x, e.g_ay2 = ag.y * ag.y;
  e.c4 = float4(c), e.one_minus_c4 = float4(1.0f - c), e.ms_metal4 = float4(e.ms_metal);
  e.f04 = float4(f0), e.one_minus_f04 = float4(1.0f - f0), e.fms4 = float4(fms), e.a14 = float4(a1), e.ae4 = float4(ae);
  e.sheen_w4 = float4(sw), e.sub_max4 = float4(sub_max), e.diel_g_scale4 = float4(e.diel_g_scale);
  const float coat_spread = (1.0f - wcc * coat_e.average) - e.coat_c;  // T̄_cc − c
  e.coat_spread = coat_spread;
  if (wcc > 0 && coat_spread > 1e-7f) {
    // ρ̄: the base's hemispherical mean albedo (an upper bound on the dielectric's), 1 when white.
    const Rgb rho_d = 1.0f - (1.0f - sub_max) * t_avg;
    const Rgb rho_m = c * (e_avg - es_avg) + Rgb(es_avg) + e.ms_metal * (1.0f - e_avg);
    const Rgb rho = mix(rho_d, rho_m, m.metallic);
    e.coat_g_scale = rho * (kInvPi / coat_spread);
    e.coat_g_estimate = disney_luminance(rho) * (1.0f - e.coat_c);
  } else {
    e.coat_g_scale = Rgb(0.0f);
  }
  e.coat_g_scale4 = float4(e.coat_g_scale);
}

SpecAlbedo DisneyBrdf::spec_albedo(Vec3 w) const {
  if (energy_.anisotropic) return energy_.aniso.at(w);
  const CurvePosition p(w.z);
  return {energy_.spec_e.at(p), energy_.spec_es.at(p)};
}

// The layers of init_energy, evaluated. Every factor is symmetric in (wo, wi).
template <bool kCoat, bool kTiltedCoat>
Rgb DisneyBrdf::eval_principled(Vec3 wo, Vec3 wi, const HalfVector& hv) const {
  using N = LayerNodes;
  const EnergyTerms& e = energy_;
  // The anisotropic columns first: their logarithms are the longest chain, the rest overlaps them.
  float qo = 1, qi = 1;
  if (e.anisotropic) e.aniso.columns(wo, wi, &qo, &qi);
  // Every square root of both directions in one batch (the compiler packs it into one vector
  // instruction): √μ for the curves, the specular and the clearcoat Smith roots (smith.h).
  const float mo = std::min(wo.z, 1.0f), mi = std::min(wi.z, 1.0f);
  constexpr float kCoatA2 = ClearcoatLobe::kAlphaG * ClearcoatLobe::kAlphaG;
  // Without a coat, its two roots are not taken: the other four are one vector instruction.
  // D_gtr2_aniso(h) with h = (wo + wi)/|wo + wi| and |wo + wi| = 2 cosθd: no normalisation.
  const Vec3 sum = wo + wi;
  const float len2 = dot(sum, sum);
  float root[8] = {mo, mi,
                   e.g_ax2 * wo.x * wo.x + e.g_ay2 * wo.y * wo.y + wo.z * wo.z,
                   e.g_ax2 * wi.x * wi.x + e.g_ay2 * wi.y * wi.y + wi.z * wi.z,
                   kCoatA2 + (1.0f - kCoatA2) * wo.z * wo.z, kCoatA2 + (1.0f - kCoatA2) * wi.z * wi.z, len2, 1.0f};
  // With a coat the roots fill two vector instructions, and |wo + wi| (for cos θd) rides in the
  // second; without one, the first four are one instruction and |wo + wi| is taken on its own.
  for (int k = 0; k < (kCoat ? 8 : 4); ++k) root[k] = std::sqrt(root[k]);
  // cos θd = |wo + wi|/2, the same float as half_vector's (the caller's one is not read).
  const float cos_d = 0.5f * (kCoat ? root[6] : std::sqrt(len2));
  const float dt = sum.x * sum.x * e.d_inv_ax2 + sum.y * sum.y * e.d_inv_ay2 + sum.z * sum.z;
  // The four quotients of a pair in one vector division: D·V of the specular lobe, the Oren–Nayar
  // term's s/t, 1/(cosθi + cosθo) of the subsurface shape, and the clearcoat's D·V (GTR1's
  // 1 + (α² − 1) cos²θh = (sx² + sy² + α² sz²)/|s|², without the cancellation of 1 − cos²θh).
  const float sd = dot(wi, wo) - wi.z * wo.z;
  const Float4 num{e.d_norm * len2 * len2 * 0.5f, e.on_b * sd, 1.0f, e.coat_d_scale * len2 * 0.5f};
  const Float4 den{dt * dt * (wi.z * root[2] + wo.z * root[3]), sd > 0 ? std::max(wi.z, wo.z) : 1.0f, wi.z + wo.z,
                   kCoat ? (sum.x * sum.x + sum.y * sum.y + e.coat_d_a2 * sum.z * sum.z) * (wi.z * root[4] + wo.z * root[5]) : 1.0f};
  const Float4 quot = num / den;
  const float dv = quot[0];
  // Schlick weights (1 − cos)⁵ of θd, θi and θo at once.
  Float4 w = Float4{1.0f, 1.0f, 1.0f, 1.0f} - Float4{cos_d, wi.z, wo.z, 1.0f};
  w = w < 0.0f ? Float4{} : w;
  const Float4 w2 = w * w, w5 = w2 * w2 * w;
  const float s = w5[0];
  const CurvePosition po = CurvePosition::from_root(root[0]), pi = CurvePosition::from_root(root[1]);
  alignas(16) float no[N::kWidth], ni[N::kWidth];  // every curve at μo and at μi
  e.nodes.at(po, no);
  e.nodes.at(pi, ni);
  SpecAlbedo ao, ai;
  if (e.anisotropic) {
    ao = e.aniso.at_column(qo, po), ai = e.aniso.at_column(qi, pi);
  } else {
    ao.e = no[N::kSpecE], ai.e = ni[N::kSpecE];
  }
  const float ms = (1.0f - ao.e) * (1.0f - ai.e) * e.ms_scale;
  const float metallic = material_.metallic;
  Float4 f{};
  if (metallic > 0) f = (e.c4 + e.one_minus_c4 * s) * (dv * metallic) + e.ms_metal4 * (ms * metallic);
  if (metallic < 1) {
    // The substrate: fon_factor and the subsurface shape, their normalisations and 1/π folded in.
    float on = e.on_a + quot[1];
    if (e.ss_scale > 0) on += e.ss_scale * hk_subsurface_from(w5[1], w5[2], quot[2], cos_d, e.sigma);
    // The dielectric layer over it: T(μo) T(μi) f_sub with the couplings multiplied in.
    Float4 diel = (e.f04 + e.one_minus_f04 * s) * dv + e.fms4 * ms +
                  e.c4 * (N::rgb(no, N::kCoupleOn) * N::rgb(ni, N::kCoupleOn) * on + N::rgb(no, N::kCoupleG) * N::rgb(ni, N::kCoupleG));
    if (material_.sheen > 0) diel += N::rgb(no, N::kDielT) * N::rgb(ni, N::kDielT) * e.sheen_w4 * s;
    if (e.anisotropic) {
      // s T(w) − diel_p(μ), T = (1 − F_ms) − (F0 − F_ms) E − (1 − F0) E_S, clamped at 0.
      auto g_d = [&](const SpecAlbedo& a, const float* n) {
        return max0(e.sub_max4 * (e.a14 - e.ae4 * a.e - e.one_minus_f04 * a.es) - N::rgb(n, N::kDielX));
      };
      diel += g_d(ao, no) * g_d(ai, ni) * e.diel_g_scale4;
    } else {
      diel += N::rgb(no, N::kDielX) * N::rgb(ni, N::kDielX) * e.diel_g_scale4;
    }
    f += diel * (1.0f - metallic);
  }
  if constexpr (kCoat) {
    if constexpr (kTiltedCoat) {
      // A coat with its own normal: its lobe in its frame, and what it passes read at the cosines
      // to that normal (the layering is then approximate: docs/brdf.md).
      const float cc = tilted_coat(wo, wi, hv);
      f = f * e.coat_c + e.coat_g_scale4 * (coat_g(wo) * coat_g(wi) * e.coat_tilt_scale) + cc;
    } else {
      // ClearcoatLobe::eval with GTR1's constant precomputed: w D_gtr1 F_schlick(0.04) V.
      const float cc = quot[3] * mix(0.04f, 1.0f, s);
      f = f * e.coat_c + e.coat_g_scale4 * (std::max(0.0f, no[N::kCoatG]) * std::max(0.0f, ni[N::kCoatG])) + cc;
    }
  }
  return rgb(f);
}

Rgb DisneyBrdf::eval(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0 || wi.z <= 0) return {};  // a BRDF: both directions above the surface
  if (options_.model == Model::principled && !coat_tilted_) {
    // The principled layers take cos θd = |wo + wi|/2 themselves and read no half vector (only a
    // tilted coat does): not building h saves its root and three divisions. The same floats.
    const HalfVector hv{{0.0f, 0.0f, 1.0f}, 0.0f};
    return with_khr_sheen(clearcoat_.weight > 0 ? eval_principled<true, false>(wo, wi, hv) : eval_principled<false, false>(wo, wi, hv), wo, wi);
  }
  return with_khr_sheen(eval_half(wo, wi, half_vector(wo, wi)), wo, wi);
}

EvalPdf DisneyBrdf::eval_pdf(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0 || wi.z <= 0) return {};
  const HalfVector hv = half_vector(wo, wi);
  return {with_khr_sheen(eval_half(wo, wi, hv), wo, wi), pdf_mixture(wo, wi, hv.h, lobe_probabilities(wo))};
}

Rgb DisneyBrdf::eval_half(Vec3 wo, Vec3 wi, const HalfVector& hv) const {
  if (options_.model == Model::principled) {
    if (!(clearcoat_.weight > 0)) return eval_principled<false, false>(wo, wi, hv);
    return coat_tilted_ ? eval_principled<true, true>(wo, wi, hv) : eval_principled<true, false>(wo, wi, hv);
  }
  Rgb f = diffuse_.eval(wo, wi, hv) + specular_.eval(wo, wi, hv);
  if (clearcoat_.weight > 0) f += Rgb(coat_tilted_ ? tilted_coat(wo, wi, hv) : clearcoat_.eval(wo, wi, hv));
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
    const float e_ss = spec_albedo(wo).e;
    const Rgb ms = mix(energy_.ms_dielectric, energy_.ms_metal, material_.metallic);
    cosine += disney_luminance(ms) * (1.0f - e_ss);
    // The single-scattering lobe reflects E(μo) of what reaches it; the diffuse layer sits under
    // the dielectric coat and receives what that coat transmits.
    spec_p = spec * e_ss;
    cosine -= diffuse_estimate_ * std::min(1.0f, disney_luminance(mix(energy_.f0_dielectric, Rgb(1.0f), s)) * e_ss);
    // The clearcoat's separable term is cosine-distributed too; the base under it is scaled.
    if (clearcoat_.weight > 0) cosine = cosine * energy_.coat_c + energy_.coat_g_estimate;
  } else {
    spec_p = spec * energy_.spec_e.at(CurvePosition(wo.z));
  }
  float cc_p = cc;
  if (khr_sheen_.active()) {
    // The KHR sheen layer reflects C E(μo) (cosine-sampled, with the diffuse lobe) and passes at
    // most 1 − c E(μo) to everything below.
    const float pass = khr_sheen_.pass(wo.z);
    cosine = cosine * pass + disney_luminance(khr_sheen_.color()) * khr_sheen_.albedo(wo.z);
    spec_p *= pass, cc_p *= pass;
  }
  const float total = cosine + spec_p + cc_p;
  return {cosine / total, spec_p / total, cc_p / total};
}

float DisneyBrdf::pdf_mixture(Vec3 wo, Vec3 wi, Vec3 h, const LobeProbabilities& p) const {
  float pdf = p.specular * specular_.pdf(wo, wi, h);
  if (p.diffuse > 0) pdf += p.diffuse * diffuse_.pdf(wo, wi, h);
  if (p.clearcoat > 0) {
    if (!coat_tilted_) {
      pdf += p.clearcoat * clearcoat_.pdf(wo, wi, h);
    } else if (const Vec3 hc = coat_frame_.to_local(h); hc.z > 0 && dot(wo, h) > 0) {
      pdf += p.clearcoat * clearcoat_.pdf(coat_frame_.to_local(wo), coat_frame_.to_local(wi), hc);
    }
  }
  return pdf;
}

float DisneyBrdf::pdf(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0 || wi.z <= 0) return 0.0f;
  return pdf_mixture(wo, wi, half_vector(wo, wi).h, lobe_probabilities(wo));
}

BrdfSample DisneyBrdf::sample(Vec3 wo, Vec2 u, float u_lobe) const {
  if (!(wo.z > 0)) return {};
  const LobeProbabilities p = lobe_probabilities(wo);
  std::optional<Vec3> sampled;
  Lobe lobe;
  if (u_lobe < p.diffuse) {
    sampled = diffuse_.sample(wo, u), lobe = Lobe::diffuse;
  } else if (u_lobe < p.diffuse + p.specular || p.clearcoat == 0) {
    sampled = specular_.sample(wo, u), lobe = Lobe::specular;
  } else {
    if (coat_tilted_) {
      sampled = clearcoat_.sample(coat_frame_.to_local(wo), u);
      if (sampled) sampled = coat_frame_.to_world(*sampled);
    } else {
      sampled = clearcoat_.sample(wo, u);
    }
    lobe = Lobe::clearcoat;
  }
  if (!sampled || !(sampled->z > 0)) return {};  // failed, or reflected below the horizon
  const Vec3 wi = *sampled;

  BrdfSample s;
  s.wi = wi;
  const HalfVector hv = half_vector(wo, wi);
  s.pdf = pdf_mixture(wo, wi, hv.h, p);
  if (!(s.pdf > 0) || !std::isfinite(s.pdf)) return {};
  s.f = with_khr_sheen(eval_half(wo, wi, hv), wo, wi);
  s.weight = s.f * (wi.z / s.pdf);
  s.lobe = lobe;
  return s;
}

}  // namespace facet
