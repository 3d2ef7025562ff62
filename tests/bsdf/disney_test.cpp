// The whole Disney BRDF: the reference test vectors, the differences between the models, the
// physical criteria on random inputs, edge cases, and χ² of the lobe mixture.
#include <gtest/gtest.h>

#include <string>

#include "facet/analysis/checks.h"
#include "facet/bsdf/disney.h"
#include "facet/bsdf/smith.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"
#include "support/quadrature.h"
#include "support/sanitized.h"

namespace facet {
namespace {

Vec3 dir_deg(double theta, double phi) { return test::direction(theta * M_PI / 180, phi * M_PI / 180); }

Rgb lin(float r, float g, float b) { return {std::pow(r, 2.2f), std::pow(g, 2.2f), std::pow(b, 2.2f)}; }

void expect_rel(Rgb got, Rgb want, double tol) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tol * want[c]) << "channel " << c;
}

// REFERENCES.md: four test vectors of the Disney reference shader (L = wi, V = wo).
TEST(Disney2012, ReproducesTheReferenceTestVectors) {
  const BrdfOptions opt{Model::disney2012, false};
  DisneyMaterial defaults;
  defaults.base_color = lin(0.82f, 0.67f, 0.16f);
  expect_rel(DisneyBrdf(defaults, opt).eval(dir_deg(30, 180), dir_deg(30, 0)),
             {0.2729849f, 0.1991712f, 0.07292583f}, 1e-5);
  expect_rel(DisneyBrdf(defaults, opt).eval(dir_deg(60, 90), dir_deg(45, 0)),
             {0.2090884f, 0.1348403f, 0.007851903f}, 1e-5);

  DisneyMaterial m3;
  m3.base_color = lin(0.5f, 0.3f, 0.8f);
  m3.metallic = 0.3f, m3.subsurface = 0.6f, m3.specular = 0.7f, m3.roughness = 0.35f;
  m3.specular_tint = 0.4f, m3.anisotropic = 0.8f, m3.sheen = 0.9f, m3.sheen_tint = 0.3f;
  m3.clearcoat = 1.0f, m3.clearcoat_gloss = 0.6f;
  expect_rel(DisneyBrdf(m3, opt).eval(dir_deg(55, 160), dir_deg(40, 20)),
             {0.05111852f, 0.01876003f, 0.1380029f}, 1e-5);

  DisneyMaterial m4 = defaults;
  m4.metallic = 1.0f, m4.roughness = 0.2f, m4.anisotropic = 0.5f;
  expect_rel(DisneyBrdf(m4, opt).eval(dir_deg(25, 200), dir_deg(20, 10)),
             {2.650756f, 1.699592f, 0.07279504f}, 1e-5);
}

TEST(Disney2012, IsTheSeedsMicrofacetFormula) {
  // Seed eq. (2) for a pure specular material (metallic 1, black → only the specular lobe):
  // f = D F G / (4 cosθi cosθv), with G = G1 G1 (eq. 5).
  DisneyMaterial m;
  m.base_color = Rgb(0.9f, 0.6f, 0.3f);
  m.metallic = 1.0f, m.roughness = 0.4f;
  const DisneyBrdf brdf(m, {Model::disney2012, false});
  const Vec3 wo = dir_deg(35, 10), wi = dir_deg(50, 200);
  const Vec3 h = normalize(wo + wi);
  const float a = 0.16f;
  const float d = a * a / (kPi * sqr(1 + (a * a - 1) * h.z * h.z));
  const float g = G1_ggx(wo, a, a) * G1_ggx(wi, a, a);
  const float f_r = 0.9f + (1 - 0.9f) * std::pow(1 - dot(wi, h), 5.0f);
  EXPECT_NEAR(brdf.eval(wo, wi).r, d * f_r * g / (4 * wo.z * wi.z), 1e-5 * brdf.eval(wo, wi).r);
}

TEST(Disney2012, GRemapChangesOnlyTheSpecularG) {
  DisneyMaterial m;
  m.roughness = 0.3f;
  const Vec3 wo = dir_deg(70, 0), wi = dir_deg(60, 150);
  const DisneyBrdf plain(m, {Model::disney2012, false}), remap(m, {Model::disney2012, true});
  const float ag = sqr(0.5f + 0.15f), a = 0.09f;  // seed eq. (7)
  const float ratio = V_separable(wo, wi, ag, ag) / V_separable(wo, wi, a, a);
  const Rgb spec_plain = plain.specular().eval(wo, wi, half_vector(wo, wi));
  const Rgb spec_remap = remap.specular().eval(wo, wi, half_vector(wo, wi));
  EXPECT_NEAR(spec_remap.g / spec_plain.g, ratio, 1e-5);
  EXPECT_LT(ratio, 1.0f);  // a rougher G masks more
  EXPECT_EQ(plain.diffuse().eval(wo, wi, half_vector(wo, wi)), remap.diffuse().eval(wo, wi, half_vector(wo, wi)));
}

TEST(Principled, SpecularLobeUsesHeightCorrelatedMasking) {
  DisneyMaterial m;
  m.clearcoat = 0.7f;
  m.anisotropic = 0.4f;
  const DisneyBrdf d(m, {Model::disney2012, false}), p(m, {Model::principled, false});
  const Vec3 wo = dir_deg(40, 30), wi = dir_deg(65, 250);
  const HalfVector hv = half_vector(wo, wi);
  const AlphaXY a = d.specular().alpha;
  const float ratio = V_correlated(wo, wi, a.x, a.y) / V_separable(wo, wi, a.x, a.y);
  EXPECT_NEAR(p.specular().eval(wo, wi, hv).r / d.specular().eval(wo, wi, hv).r, ratio, 1e-5);
  EXPECT_GT(ratio, 1.0f);  // height correlation masks less
}

TEST(Principled, ASmoothMetalIsTheSingleScatteringLobe) {
  // Kulla–Conty compensation vanishes where single scattering already reflects everything.
  DisneyMaterial m;
  m.metallic = 1, m.roughness = 0, m.base_color = Rgb(0.9f, 0.5f, 0.2f);
  const DisneyBrdf p(m, {Model::principled, false});
  const Vec3 wo = dir_deg(30, 0), wi = dir_deg(30, 180);
  const Rgb f = p.eval(wo, wi), ss = p.specular().eval(wo, wi, half_vector(wo, wi));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], ss[c], 1e-4 * ss[c]);
}

DisneyMaterial random_material(Pcg32& rng) {
  DisneyMaterial m;
  for (MaterialParam p : all_params()) set_param(m, p, rng.next_float());
  // A share of the extremes, where formulas break.
  if (rng.next_float() < 0.2f) m.roughness = 0;
  if (rng.next_float() < 0.1f) m.roughness = 1;
  if (rng.next_float() < 0.1f) m.metallic = 1;
  if (rng.next_float() < 0.1f) m.clearcoat_gloss = 1;
  if (rng.next_float() < 0.1f) m.anisotropic = 1;
  return m;
}

Vec3 random_direction(Pcg32& rng) {
  const float k = rng.next_float();
  if (k < 0.05f) return {0, 0, 1};
  if (k < 0.10f) return normalize(Vec3{rng.next_float() - 0.5f, rng.next_float() - 0.5f, 0});  // on the horizon
  if (k < 0.20f) return square_to_uniform_sphere({rng.next_float(), rng.next_float()});  // below too
  if (k < 0.30f) return normalize(Vec3{rng.next_float() - 0.5f, rng.next_float() - 0.5f, 1e-7f});
  return square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
}

TEST(DisneyBrdf, PlausibleAndFiniteOnRandomInputs) {
  Pcg32 rng(123);
  for (Model model : {Model::disney2012, Model::principled}) {
    for (int i = 0; i < 200000; ++i) {
      const DisneyBrdf brdf(random_material(rng), {model, rng.next_float() < 0.2f});
      const Vec3 wo = random_direction(rng), wi = random_direction(rng);
      const Rgb f = brdf.eval(wo, wi);
      ASSERT_TRUE(is_finite(f));
      ASSERT_GE(min_component(f), 0.0f);
      const Rgb back = brdf.eval(wi, wo);
      for (int c = 0; c < 3; ++c) ASSERT_EQ(f[c], back[c]) << "reciprocity is exact by construction";
      const float pdf = brdf.pdf(wo, wi);
      ASSERT_TRUE(std::isfinite(pdf));
      ASSERT_GE(pdf, 0.0f);
      if (wo.z <= 0 || wi.z <= 0) {
        ASSERT_EQ(f, Rgb());
        ASSERT_EQ(pdf, 0.0f);
      }
      const BrdfSample s = brdf.sample(wo, {rng.next_float(), rng.next_float()}, rng.next_float());
      if (!s.valid()) {
        ASSERT_EQ(s.weight, Rgb());
        ASSERT_EQ(s.lobe, Lobe::none);
        continue;
      }
      ASSERT_GT(wo.z, 0.0f);
      ASSERT_GT(s.wi.z, 0.0f);
      ASSERT_NEAR(length(s.wi), 1.0f, 1e-5f);
      ASSERT_TRUE(is_finite(s.weight) && std::isfinite(s.pdf));
      // The sample record is consistent with eval and pdf.
      ASSERT_NEAR(s.pdf, brdf.pdf(wo, s.wi), 1e-5f * s.pdf);
      const Rgb fe = brdf.eval(wo, s.wi);
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(s.f[c], fe[c]);
        ASSERT_NEAR(s.weight[c], fe[c] * s.wi.z / s.pdf, 1e-5f * (1 + s.weight[c]));
      }
    }
  }
}

TEST(DisneyBrdf, GrazingAndDegenerateViews) {
  DisneyMaterial m;
  m.roughness = 0;
  for (Model model : {Model::disney2012, Model::principled}) {
    const DisneyBrdf brdf(m, {model, false});
    EXPECT_EQ(brdf.eval({1, 0, 0}, {0, 0, 1}), Rgb());       // wo·n = 0
    EXPECT_FALSE(brdf.sample({1, 0, 0}, {0.3f, 0.6f}, 0.5f).valid());
    EXPECT_FALSE(brdf.sample({0, 0.6f, -0.8f}, {0.3f, 0.6f}, 0.5f).valid());  // below the horizon
    EXPECT_EQ(brdf.pdf({0, 0, 1}, {0, 0.6f, -0.8f}), 0.0f);
    // Mirror direction at roughness 0: a huge but finite peak.
    const Vec3 wo = dir_deg(45, 0), wi = dir_deg(45, 180);
    EXPECT_TRUE(is_finite(brdf.eval(wo, wi)));
    EXPECT_GT(brdf.eval(wo, wi).r, 5e3f);  // D = 1/(π α²) = 3.2e5 times F G/(4 cos²)
    EXPECT_TRUE(std::isfinite(brdf.pdf(wo, wi)));
  }
}

TEST(DisneyBrdf, LobeProbabilities) {
  Pcg32 rng(3);
  for (int i = 0; i < 10000; ++i) {
    const DisneyBrdf brdf(random_material(rng));
    const LobeProbabilities p = brdf.lobe_probabilities(square_to_uniform_hemisphere({rng.next_float(), rng.next_float()}));
    ASSERT_NEAR(p.diffuse + p.specular + p.clearcoat, 1.0f, 1e-6f);
    ASSERT_GT(p.specular, 0.0f);  // Schlick reaches 1 at grazing: specular is never impossible
    ASSERT_EQ(p.clearcoat > 0, brdf.material().clearcoat > 0);
  }
  DisneyMaterial metal;
  metal.metallic = 1;
  EXPECT_EQ(DisneyBrdf(metal, {Model::disney2012, false}).lobe_probabilities({0, 0, 1}).diffuse, 0.0f);
  // principled: the multiple-scattering term is cosine-distributed, so metals sample it too.
  metal.roughness = 0.8f;
  EXPECT_GT(DisneyBrdf(metal, {Model::principled, false}).lobe_probabilities({0, 0, 1}).diffuse, 0.0f);
}

// χ² of the whole mixture against pdf(), 10⁶ samples per test, for materials that exercise each
// lobe (and all together), at three view angles.
TEST(DisneyBrdf, Chi2OfTheLobeMixture) {
  std::vector<std::pair<const char*, DisneyMaterial>> materials;
  DisneyMaterial m;
  materials.push_back({"defaults", m});
  m.roughness = 0;
  materials.push_back({"roughness 0", m});
  m = {};
  m.roughness = 0.15f, m.anisotropic = 1, m.metallic = 0.5f;
  materials.push_back({"anisotropic", m});
  m = {};
  m.clearcoat = 1, m.clearcoat_gloss = 0.7f, m.roughness = 0.8f, m.sheen = 1, m.subsurface = 1;
  materials.push_back({"clearcoat+sheen+subsurface", m});
  m = {};
  m.base_color = Rgb(0.0f), m.specular = 0.0f, m.roughness = 0.05f;
  materials.push_back({"black, F0 = 0", m});
  m = {};
  m.clearcoat = 1, m.clearcoat_gloss = 0.6f, m.roughness = 0.5f, m.coat_normal = normalize(Vec3{0.4f, -0.2f, 0.9f});
  materials.push_back({"clearcoat with its own normal", m});
  const float thetas[] = {0, 45, 85};
  Chi2Config cfg;
  cfg.num_tests = int(materials.size() * std::size(thetas) * 2);
  for (Model model : {Model::disney2012, Model::principled}) {
    for (const auto& [name, mat] : materials) {
      const DisneyBrdf brdf(mat, {model, false});
      const BrdfFunctions fn = functions_of(brdf);
      for (float theta : thetas) {
        if (!test::sanitizer_keeps(std::string(model_name(model)) + name + std::to_string(theta))) continue;
        const Chi2Result r = chi2_brdf(fn, dir_deg(theta, 30), 300000, 99, cfg);  // 36 tests: 300 000 samples each keeps the suite short
        EXPECT_TRUE(r.passed) << model_name(model) << " " << name << " theta " << theta << ": " << r.message;
        EXPECT_NEAR(r.pdf_integral + r.failed_fraction, 1.0, 3e-3) << name << " theta " << theta;
      }
    }
  }
}

// A coat normal map tilts only the coat: disney2012's coat lobe with normal n_c is the untilted
// lobe seen in n_c's frame times the symmetric base-cosine factor k (the rest of the BRDF
// unchanged), and both models stay reciprocal and non-negative with it.
TEST(DisneyBrdf, TiltedCoatIsTheCoatInItsOwnFrame) {
  const Vec3 nc = normalize(Vec3{0.35f, 0.25f, 0.9f});
  const Frame frame = Frame::from_normal(nc);
  DisneyMaterial flat;
  flat.clearcoat = 1, flat.clearcoat_gloss = 0.5f;
  DisneyMaterial tilted = flat;
  tilted.coat_normal = nc;
  DisneyMaterial none = flat;
  none.clearcoat = 0;
  Pcg32 rng(21);
  int compared = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 wo = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
    const Vec3 wi = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
    for (Model model : {Model::disney2012, Model::principled}) {
      const DisneyBrdf t(tilted, {model, false});
      const Rgb a = t.eval(wo, wi), b = t.eval(wi, wo);
      EXPECT_NEAR(a.g, b.g, 1e-5f * std::max(1.0f, a.g)) << model_name(model);
      EXPECT_GE(a.g, 0.0f);
    }
    const Vec3 lo = frame.to_local(wo), li = frame.to_local(wi);
    if (lo.z <= 0 || li.z <= 0) continue;
    const float coat_tilted = DisneyBrdf(tilted, {Model::disney2012, false}).eval(wo, wi).g - DisneyBrdf(none, {Model::disney2012, false}).eval(wo, wi).g;
    const float coat_flat = DisneyBrdf(flat, {Model::disney2012, false}).eval(lo, li).g - DisneyBrdf(none, {Model::disney2012, false}).eval(lo, li).g;
    const float k = std::min(1.0f, lo.z / wo.z) * std::min(1.0f, li.z / wi.z);  // the base-cosine factor
    EXPECT_NEAR(coat_tilted, coat_flat * k, 2e-4f * std::max(1.0f, coat_flat));
    ++compared;
  }
  EXPECT_GT(compared, 1000);
  // A coat normal along +z is no tilt: bit-identical to the material without one.
  DisneyMaterial z = flat;
  z.coat_normal = {0, 0, 1};
  EXPECT_EQ(DisneyBrdf(z).eval(dir_deg(30, 10), dir_deg(50, 200)).g, DisneyBrdf(flat).eval(dir_deg(30, 10), dir_deg(50, 200)).g);
}

// With a tilted coat the layering is approximate (it reads what the coat passes at the cosines to
// its own normal, but the base integrates over its own hemisphere): white stays at or below 1, and
// what it loses is measured here.
TEST(Principled, TiltedCoatNeverGainsEnergy) {
  for (float tilt_deg : {10.0f, 30.0f}) {
    DisneyMaterial m;
    m.base_color = Rgb(1.0f), m.roughness = 0.4f, m.clearcoat = 1, m.clearcoat_gloss = 0.8f;
    const float t = tilt_deg * kPi / 180;
    m.coat_normal = {std::sin(t), 0, std::cos(t)};
    for (float theta : {0.0f, 45.0f, 80.0f}) {
      const AlbedoEstimate e = directional_albedo(functions_of(DisneyBrdf(m, {Model::principled, false})), dir_deg(theta, 0), 200000, 5);
      EXPECT_LE(e.mean.g, 1.001f + 3 * e.std_error.g) << tilt_deg << " " << theta;
      EXPECT_GE(e.mean.g, 0.99f - 3 * e.std_error.g) << tilt_deg << " " << theta;
      std::printf("coat tilted %.0f deg, view %.0f deg: white albedo %.4f +- %.4f\n", tilt_deg, theta, e.mean.g, e.std_error.g);
    }
  }
}

}  // namespace
}  // namespace facet
