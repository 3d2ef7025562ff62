// facet fit: random materials (every parameter drawn; anisotropy 0 because MERL data is isotropic)
// are tabulated in MERL layout and fitted with every parameter free.
//
// Noise-free data: every parameter is identifiable, and the fit recovers it. The one caveat is
// specularTint on a near-pure metal: the dielectric layer's F0 is (1 − metallic)·0.08·specular·
// tint, and below (1 − metallic)·specular = 0.01 it is under 10⁻³ of the reflectance, where the
// float evaluation's rounding starts to matter (in 40 random materials the only two misses of
// ±0.02 had (1 − metallic)·specular = 0.006 and 0.0003).
//
// Data with 3 % noise (a good measurement): what the data determine is the specular colour at
// normal incidence, F0 = mix(0.08·specular·tint, baseColor, metallic), and the diffuse colour
// (1 − metallic)·baseColor; specular, metallic and specularTint are three ways of splitting them,
// and the split is ill-conditioned — the fits reach a lower error than the true parameters with
// specular off by up to 0.5. So the noisy test asserts roughness, base colour, metallic (looser),
// F0 and the diffuse colour, and that the fit is at least as good as the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "facet/analysis/fit.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kMaterials = 2;  // under ASan each fit is ~5x slower; the release run does four
#else
constexpr int kMaterials = 3;  // the tolerances below hold with margin for the first ten of these seeds (measured); three keep the suite short
#endif

DisneyMaterial random_material(Pcg32& rng) {
  DisneyMaterial m;
  m.base_color = {rng.next_float(), rng.next_float(), rng.next_float()};
  m.metallic = rng.next_float(), m.subsurface = rng.next_float(), m.specular = rng.next_float();
  m.roughness = 0.1f + 0.9f * rng.next_float(), m.specular_tint = rng.next_float(), m.anisotropic = 0;
  m.sheen = rng.next_float(), m.sheen_tint = rng.next_float(), m.clearcoat = rng.next_float();
  m.clearcoat_gloss = rng.next_float();
  return m;
}

// The table of `m`, each value multiplied by exp(σ·z) with z uniform, zero-mean and of unit
// variance, drawn per bin and channel from a hash of the direction pair (so it is reproducible).
MerlBrdf noisy_table(const DisneyMaterial& m, BrdfOptions options, float sigma) {
  const DisneyBrdf brdf(m, options);
  return MerlBrdf::tabulate([&](Vec3 wo, Vec3 wi) {
    Rgb f = brdf.eval(wo, wi);
    if (sigma == 0) return f;
    uint32_t bits[4];
    std::memcpy(&bits[0], &wo.x, 4), std::memcpy(&bits[1], &wo.z, 4), std::memcpy(&bits[2], &wi.x, 4), std::memcpy(&bits[3], &wi.y, 4);
    Pcg32 rng((uint64_t(bits[0] ^ bits[3]) << 32) | bits[1], bits[2]);
    for (int c = 0; c < 3; ++c) f[c] *= std::exp(sigma * std::sqrt(12.0f) * (rng.next_float() - 0.5f));
    return f;
  });
}

Rgb f0(const DisneyMaterial& m) {
  const float lum = disney_luminance(m.base_color);
  const Rgb tint = lum > 0 ? m.base_color / lum : Rgb(1.0f);
  return mix(m.specular * 0.08f * mix(Rgb(1.0f), tint, m.specular_tint), m.base_color, m.metallic);
}

void print(int k, const DisneyMaterial& m, const FitResult& r) {
  std::printf("material %d: %.2f s, %d iterations, RMS log error %.2e; metallic %.3f -> %.3f, specular %.3f -> %.3f, sheen %.3f -> %.3f\n",
              k, r.seconds, r.iterations, r.rms_log_error, m.metallic, r.material.metallic, m.specular, r.material.specular, m.sheen,
              r.material.sheen);
}

TEST(Fit, RecoversEveryParameterFromNoiseFreeData) {
  Pcg32 rng(2024);
  for (int k = 0; k < kMaterials; ++k) {
    const DisneyMaterial m = random_material(rng);
    FitOptions opt;
    opt.bins = 1000;
    const FitResult r = fit_measured(noisy_table(m, opt.options, 0), opt);
    const DisneyMaterial& f = r.material;
    print(k, m, r);
    EXPECT_LT(r.rms_log_error, 1e-6) << "material " << k;
    // The tolerances ...
    EXPECT_NEAR(f.roughness, m.roughness, 0.02) << "material " << k;
    EXPECT_NEAR(f.metallic, m.metallic, 0.05) << "material " << k;
    // specular reaches a near-pure metal's BRDF only through (1 − metallic)·0.08·specular of F0
    // (5·10⁻⁴ for material 3: metallic 0.973, specular 0.223): there F0 itself is what is recovered.
    if (1 - m.metallic >= 0.05f) {
      EXPECT_NEAR(f.specular, m.specular, 0.05) << "material " << k;
    } else {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(f0(f)[c], f0(m)[c], 0.002) << "material " << k << " F0 channel " << c;
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.base_color[c], m.base_color[c], 0.02) << "material " << k << " channel " << c;
    // ... and the other lobes.
    for (MaterialParam q : {MaterialParam::subsurface, MaterialParam::sheen, MaterialParam::clearcoat, MaterialParam::clearcoat_gloss})
      EXPECT_NEAR(get_param(f, q), get_param(m, q), 0.02) << "material " << k << " " << param_name(q);
    // sheenTint, like specularTint, reaches the BRDF only through (1 − metallic)·sheen (0.027·sheen
    // for material 3, where the fit matches the data to 1e-7 with the tint 0.03 off).
    if ((1 - m.metallic) * m.sheen >= 0.05f) {
      EXPECT_NEAR(f.sheen_tint, m.sheen_tint, 0.02) << "material " << k;
    }
    if ((1 - m.metallic) * m.specular >= 0.01f) {
      EXPECT_NEAR(f.specular_tint, m.specular_tint, 0.02) << "material " << k;
    }
    EXPECT_EQ(f.anisotropic, 0.0f);
  }
}

// In disney2012 (no energy coupling between the layers) the BRDF depends on metallic, specular,
// specularTint, baseColor and sheen only through D = (1 − metallic)·baseColor, the tint colour
// τ = D / lum(D), F0 = P + Q·τ with P = (1 − m)·0.08·specular·(1 − specularTint) and
// Q = (1 − m)·0.08·specular·specularTint + m·lum(D)/(1 − m), and the sheen colour
// (1 − m)·sheen·mix(1, τ, sheenTint). Moving metallic and solving for the rest keeps all four:
// a one-parameter family of materials with the same BRDF, which no fit can tell apart.
DisneyMaterial disney2012_partner(const DisneyMaterial& m, float metallic) {
  const Rgb d = (1 - m.metallic) * m.base_color;
  const float lum_d = disney_luminance(d);
  const float p = (1 - m.metallic) * 0.08f * m.specular * (1 - m.specular_tint);
  const float q = (1 - m.metallic) * 0.08f * m.specular * m.specular_tint + m.metallic * lum_d / (1 - m.metallic);
  DisneyMaterial n = m;
  n.metallic = metallic;
  n.base_color = d / (1 - metallic);
  const float st = (q - metallic * lum_d / (1 - metallic)) / (0.08f * (1 - metallic));  // specular·specularTint
  const float s1 = p / (0.08f * (1 - metallic));                                          // specular·(1 − specularTint)
  n.specular = st + s1;
  n.specular_tint = st / n.specular;
  n.sheen = m.sheen * (1 - m.metallic) / (1 - metallic);
  return n;
}

TEST(Fit, Disney2012HasAFamilyOfMaterialsWithOneBrdfAndPrincipledDoesNot) {
  DisneyMaterial m;
  m.base_color = {0.8f, 0.5f, 0.3f}, m.metallic = 0.5f, m.specular = 0.4f, m.specular_tint = 0.3f, m.roughness = 0.4f;
  m.sheen = 0.3f, m.sheen_tint = 0.5f, m.subsurface = 0.2f, m.clearcoat = 0.3f;
  const DisneyMaterial n = disney2012_partner(m, 0.48f);
  ASSERT_GT(n.specular, 0.45f);  // a different material, every parameter in range
  ASSERT_LE(n.specular, 1.0f);
  ASSERT_LE(n.base_color.r, 1.0f);
  // The largest relative difference between the two BRDFs over random direction pairs.
  const auto largest_difference = [&](Model model) {
    BrdfOptions o;
    o.model = model;
    const DisneyBrdf a(m, o), b(n, o);
    Pcg32 rng(3);
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
      const Vec3 wo = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
      const Vec3 wi = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
      const Rgb fa = a.eval(wo, wi), fb = b.eval(wo, wi);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(fa[c]) - double(fb[c])) / double(fa[c]));
    }
    return worst;
  };
  const double max_rel_2012 = largest_difference(Model::disney2012);
  const double max_rel_principled = largest_difference(Model::principled);
  std::printf("partner: specular %.3f, specularTint %.3f; largest relative difference %.2e (disney2012), %.2e (principled)\n", n.specular,
              n.specular_tint, max_rel_2012, max_rel_principled);
  EXPECT_LT(max_rel_2012, 1e-5);  // the same BRDF, to float rounding
  EXPECT_GT(max_rel_principled, 0.01);  // the energy coupling tells them apart
}

TEST(Fit, Disney2012RecoversWhatTheModelDetermines) {
  Pcg32 rng(7);
  for (int k = 0; k < std::min(kMaterials, 3); ++k) {
    const DisneyMaterial m = random_material(rng);
    FitOptions opt;
    opt.options.model = Model::disney2012;
    opt.bins = 1000;
    const FitResult r = fit_measured(noisy_table(m, opt.options, 0), opt);
    const DisneyMaterial& f = r.material;
    print(k, m, r);
    EXPECT_LT(r.rms_log_error, 1e-6) << "material " << k;
    EXPECT_NEAR(f.roughness, m.roughness, 0.02) << "material " << k;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(f0(f)[c], f0(m)[c], 0.005) << "material " << k << " channel " << c;
      EXPECT_NEAR((1 - f.metallic) * f.base_color[c], (1 - m.metallic) * m.base_color[c], 0.005) << "material " << k;
    }
    for (MaterialParam q : {MaterialParam::subsurface, MaterialParam::sheen_tint, MaterialParam::clearcoat, MaterialParam::clearcoat_gloss})
      EXPECT_NEAR(get_param(f, q), get_param(m, q), 0.02) << "material " << k << " " << param_name(q);
    EXPECT_NEAR((1 - f.metallic) * f.sheen, (1 - m.metallic) * m.sheen, 0.01) << "material " << k;
  }
}

TEST(Fit, WithThreePercentNoiseRecoversWhatTheDataDetermine) {
  Pcg32 rng(2024);
  for (int k = 0; k < kMaterials; ++k) {
    const DisneyMaterial m = random_material(rng);
    FitOptions opt;
    opt.bins = 1000;
    const MerlBrdf table = noisy_table(m, opt.options, 0.03f);
    const FitResult r = fit_measured(table, opt);
    const DisneyMaterial& f = r.material;
    print(k, m, r);
    // The error of the true parameters on the same bins: every parameter held.
    FitOptions truth = opt;
    for (MaterialParam q : all_params()) truth.fixed.emplace_back(q, get_param(m, q));
    const double truth_error = fit_measured(table, truth).rms_log_error;
    EXPECT_GT(truth_error, 1e-3);  // the noise is there
    EXPECT_LE(r.rms_log_error, truth_error) << "material " << k;
    // Tolerances: 1.3x the largest error in 30 such fits (worst: roughness 0.011, metallic 0.12,
    // base colour 0.035, F0 0.030, diffuse colour 0.040).
    EXPECT_NEAR(f.roughness, m.roughness, 0.015) << "material " << k;
    EXPECT_NEAR(f.metallic, m.metallic, 0.15) << "material " << k;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(f.base_color[c], m.base_color[c], 0.045) << "material " << k << " channel " << c;
      EXPECT_NEAR(f0(f)[c], f0(m)[c], 0.04) << "material " << k << " channel " << c;
      EXPECT_NEAR((1 - f.metallic) * f.base_color[c], (1 - m.metallic) * m.base_color[c], 0.05) << "material " << k;
    }
  }
}

TEST(Fit, TheResultDoesNotDependOnTheThreadCount) {
  Pcg32 rng(11);
  const DisneyMaterial m = random_material(rng);
  FitOptions opt;
  opt.bins = 600;
  const MerlBrdf table = noisy_table(m, opt.options, 0.03f);
  opt.threads = 1;
  const FitResult one = fit_measured(table, opt);
  opt.threads = 0;
  const FitResult all = fit_measured(table, opt);
  for (MaterialParam q : all_params()) EXPECT_EQ(get_param(one.material, q), get_param(all.material, q)) << param_name(q);
  EXPECT_EQ(one.rms_log_error, all.rms_log_error);
  EXPECT_EQ(one.iterations, all.iterations);
}

TEST(Fit, FixedParametersStayFixed) {
  DisneyMaterial m;
  m.base_color = {0.6f, 0.3f, 0.2f}, m.roughness = 0.4f, m.metallic = 0.0f;
  FitOptions opt;
  opt.bins = 600;
  opt.fixed = {{MaterialParam::metallic, 0.0f}, {MaterialParam::specular, 0.5f}, {MaterialParam::sheen, 0.0f},
               {MaterialParam::clearcoat, 0.0f}, {MaterialParam::subsurface, 0.0f}};
  const FitResult r = fit_measured(noisy_table(m, opt.options, 0), opt);
  EXPECT_EQ(r.material.metallic, 0.0f);
  EXPECT_EQ(r.material.specular, 0.5f);
  EXPECT_EQ(r.material.sheen, 0.0f);
  EXPECT_NEAR(r.material.roughness, 0.4f, 0.01f);
  EXPECT_NEAR(r.material.base_color.r, 0.6f, 0.01f);
  EXPECT_LT(r.rms_log_error, 1e-6);
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

TEST(Fit, SaysWhatTheDataDoNotDetermine) {
  // A pure metal has no diffuse or dielectric specular part: its sheen, subsurface, specular
  // (the dielectric F0) and specularTint change nothing, and with no clearcoat its gloss neither;
  // the fit says so instead of printing their arbitrary values as results. Roughness, metallic
  // and the base colour are determined.
  DisneyMaterial m;
  m.metallic = 1, m.roughness = 0.3f, m.base_color = {0.95f, 0.64f, 0.54f};
  FitOptions opt;
  opt.bins = 300;
  opt.starts = 8;
  const FitResult r = fit_measured(noisy_table(m, opt.options, 0.0f), opt);
  const auto said = [&](MaterialParam q) { return std::find(r.undetermined.begin(), r.undetermined.end(), q) != r.undetermined.end(); };
  for (MaterialParam q : {MaterialParam::sheen, MaterialParam::subsurface, MaterialParam::specular, MaterialParam::specular_tint})
    EXPECT_TRUE(said(q)) << param_name(q);
  for (MaterialParam q : {MaterialParam::roughness, MaterialParam::metallic, MaterialParam::base_color_r, MaterialParam::base_color_g})
    EXPECT_FALSE(said(q)) << param_name(q);
  // A rough dielectric with every lobe on determines its diffuse and specular parts.
  DisneyMaterial d;
  d.roughness = 0.5f, d.sheen = 0.5f, d.subsurface = 0.5f, d.clearcoat = 0.5f, d.base_color = {0.6f, 0.3f, 0.2f};
  const FitResult rd = fit_measured(noisy_table(d, opt.options, 0.0f), opt);
  for (MaterialParam q : {MaterialParam::roughness, MaterialParam::specular, MaterialParam::clearcoat, MaterialParam::base_color_r})
    EXPECT_EQ(std::find(rd.undetermined.begin(), rd.undetermined.end(), q), rd.undetermined.end()) << param_name(q);
}

}  // namespace
}  // namespace facet
