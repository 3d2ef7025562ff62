// tests/bsdf/glsl_brdf_test.cpp — `.brdf` files evaluated by a real GLSL implementation
// (bsdf/glsl_brdf.h: desktop GL 4.3 compute on Mesa's llvmpipe, no display) and the FileBrdf kind
// behind AnyBrdf: every shared file compiles and evaluates; GLSL errors carry the file's line; the
// closed forms (Lambert's albedo is its reflectance, a normalised Blinn-Phong's albedo at normal
// incidence); BRDF Explorer's disney.brdf against facet's disney2012; χ² of the tabulated sampler;
// facet fit of a file's parameters, and of the Disney ones to a file.
// Skips where no GL 4.3 context can be had.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "facet/analysis/checks.h"
#include "facet/analysis/file_sampler.h"
#include "facet/analysis/fit.h"
#include "facet/analysis/measured_checks.h"
#include "facet/bsdf/bsdf.h"
#include "facet/bsdf/disney.h"
#include "facet/bsdf/file_brdf.h"
#include "facet/bsdf/glsl_brdf.h"
#include "facet/error.h"
#include "facet/gl/compute.h"
#include "facet/math/numeric.h"
#include "facet/plot/views.h"
#include "facet/sampling/pcg32.h"
#include "facet/scene/material_spec.h"
#include "facet/sampling/warp.h"
#include "support/files.h"

namespace facet {
namespace {

const std::string kShared = std::string(FACET_SOURCE_DIR) + "/../shared/data/brdf-explorer";
const std::string kOwn = std::string(FACET_SOURCE_DIR) + "/tests/data/brdf";

#define REQUIRE_GL()                                                                   \
  do {                                                                                 \
    if (const std::string why = gl::gl_unavailable(); !why.empty()) GTEST_SKIP() << why; \
  } while (0)
#define REQUIRE_SHARED() \
  if (!std::filesystem::exists(kShared)) GTEST_SKIP() << kShared << " is absent"

std::string error_of(const std::string& text) {
  try {
    GlslBrdf g(parse_brdf_file(text, "broken.brdf"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "compiled";
}

TEST(GlslBrdf, EvaluatesTheFilesOwnFunctionInItsDialect) {
  REQUIRE_GL();
  // BRDF Explorer's dialect: int literals where floats are meant (1/PI, x < 0, 2*a).
  const BrdfFile f = parse_brdf_file(R"(analytic
::begin parameters
float k 0 4 2
bool halve 1
color c 0.25 0.5 1
::end parameters
::begin shader
vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) {
  if (dot(N, L) < 0) return vec3(0);
  float s = halve ? 1/2 + 0.5 : 1;
  return c * k * s * L.x + vec3(0, V.y, 2*X.x - 1 + Y.y - 1);
}
::end shader
)", "dialect.brdf");
  GlslBrdf g(f);
  const Vec3 wo{0.0f, 0.6f, 0.8f}, wi{0.6f, 0.0f, 0.8f};
  const Rgb v = g.eval(wo, wi);
  // 1/2 is an int division (0) in GLSL as in C: s = 0.5.
  EXPECT_FLOAT_EQ(v.r, 0.25f * 2 * 0.5f * 0.6f);
  EXPECT_FLOAT_EQ(v.g, 0.5f * 2 * 0.5f * 0.6f + 0.6f);
  EXPECT_FLOAT_EQ(v.b, 1.0f * 2 * 0.5f * 0.6f + 1.0f);
  EXPECT_EQ(g.eval(wo, {0.6f, 0.0f, -0.8f}).r, 0.0f);
  g.set_param("halve", 0.0f);
  EXPECT_FLOAT_EQ(g.eval(wo, wi).r, 0.25f * 2 * 0.6f);
  g.set_param("c", "1,1,1");
  EXPECT_FLOAT_EQ(g.eval(wo, wi).r, 2 * 0.6f);
}

TEST(GlslBrdf, BatchesAgreeWithSinglePairsAndSpanDispatches) {
  REQUIRE_GL();
  GlslBrdf g(load_brdf_file(kOwn + "/ward.brdf"));
  const size_t n = GlslBrdf::kBatch + 1000;  // two dispatches
  std::vector<Vec3> wo(n), wi(n);
  Pcg32 rng(7, 1);
  for (size_t i = 0; i < n; ++i) {
    wo[i] = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    wi[i] = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
  }
  std::vector<Rgb> f(n);
  g.eval(wo, wi, f);
  for (size_t i : {size_t(0), size_t(12345), GlslBrdf::kBatch - 1, GlslBrdf::kBatch, n - 1}) {
    const Rgb one = g.eval(wo[i], wi[i]);
    EXPECT_EQ(one.r, f[i].r) << i;
    EXPECT_GT(f[i].r, 0.0f) << i;
  }
}

TEST(GlslBrdf, CompileErrorsCarryTheBrdfFilesOwnLine) {
  REQUIRE_GL();
  // Line 8 of the file: an undeclared name.
  const std::string e = error_of("analytic\n# c\n::begin parameters\nfloat a 0 1 0.5\n::end parameters\n::begin shader\n"
                                 "vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) {\n  return vec3(a * undeclared);\n}\n::end shader\n");
  EXPECT_EQ(e.rfind("broken.brdf:8: GLSL: ", 0), 0u) << e;
  EXPECT_NE(e.find("undeclared"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  // A BRDF with the wrong signature: the error is in facet's call, reported at the shader.
  const std::string w = error_of("analytic\n::begin shader\nvec3 BRDF(vec3 L) { return L; }\n::end shader\n");
  EXPECT_EQ(w.rfind("broken.brdf:3: GLSL: ", 0), 0u) << w;
  EXPECT_NE(w.find("vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y)"), std::string::npos) << w;
  // A syntax error on line 4.
  const std::string s = error_of("analytic\n::begin shader\nvec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) {\n  return vec3(1) +;\n}\n::end shader\n");
  EXPECT_EQ(s.rfind("broken.brdf:4: GLSL: ", 0), 0u) << s;
}

TEST(GlslBrdf, EverySharedFileCompilesAndEvaluates) {
  REQUIRE_GL();
  REQUIRE_SHARED();
  int files = 0;
  std::vector<Vec3> wo(4096), wi(4096);
  Pcg32 rng(3, 3);
  for (size_t i = 0; i < wo.size(); ++i) {
    // Away from the horizon (cos θ ≥ 0.05), where every shared file is finite.
    const auto dir = [&] {
      const float z = 0.05f + 0.95f * rng.next_float(), phi = kTwoPi * rng.next_float(), r = std::sqrt(1 - z * z);
      return Vec3{r * std::cos(phi), r * std::sin(phi), z};
    };
    wo[i] = dir(), wi[i] = dir();
    if (i % 2) wi[i] = {-wo[i].x, -wo[i].y, wo[i].z};  // the mirror direction: sharp lobes' peaks
  }
  std::vector<Rgb> f(wo.size());
  for (const auto& entry : std::filesystem::directory_iterator(kShared)) {
    if (entry.path().extension() != ".brdf") continue;
    const GlslBrdf glsl(load_brdf_file(entry.path().string()));
    glsl.eval(wo, wi, f);
    size_t finite = 0, nonzero = 0;
    for (const Rgb& v : f) finite += is_finite(v), nonzero += max_component(v) != 0;
    EXPECT_EQ(finite, f.size()) << entry.path();
    // Every file but the vector visualiser (0 unless a vector is chosen) is non-zero at its peaks.
    if (entry.path().stem() != "showVectors") {
      EXPECT_GT(nonzero, f.size() / 4) << entry.path() << ": a BRDF that is 0 almost everywhere";
    }
    ++files;
  }
  EXPECT_EQ(files, 23);
}

// The table (what the renderer reads) against the GLSL at random pairs: trilinear in MERL's bins,
// close where the function is smooth (Lambert exactly, Oren-Nayar to a few per cent).
TEST(FileBrdf, TableFollowsTheGlsl) {
  REQUIRE_GL();
  REQUIRE_SHARED();
  const auto lambert = FileBrdf::load(kShared + "/lambert.brdf");
  const auto oren = FileBrdf::load(kShared + "/orennayar.brdf");
  Pcg32 rng(9, 9);
  double worst_lambert = 0, mean_oren = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Vec3 wo = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    const Vec3 wi = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    worst_lambert = std::max(worst_lambert, double(std::abs(lambert->eval(wo, wi).r - lambert->eval_exact(wo, wi).r)));
    const float a = oren->eval(wo, wi).r, b = oren->eval_exact(wo, wi).r;
    mean_oren += std::abs(a - b) / std::max(1e-6f, b) / n;
  }
  EXPECT_LT(worst_lambert, 1e-6);
  EXPECT_LT(mean_oren, 0.02);
}

// Lambert: f = reflectance/π, so E(wo) = reflectance at every wo, for the GLSL (exact, through
// eval_batch) and for the table's sampler; a wrong reflectance is seen.
TEST(FileBrdf, LambertAlbedoEqualsItsReflectance) {
  REQUIRE_GL();
  REQUIRE_SHARED();
  const auto file = FileBrdf::load(kShared + "/lambert.brdf", {{"reflectance", "0.7"}});
  EXPECT_TRUE(file->isotropic());
  const AnyBrdf brdf(file.get());
  const BrdfFunctions fn = functions_of(brdf);
  ASSERT_TRUE(bool(fn.eval_batch));
  for (float c : {1.0f, 0.5f, 0.1f}) {
    const Vec3 wo{std::sqrt(1 - c * c), 0, c};
    const AlbedoEstimate e = directional_albedo(fn, wo, 200000, 3);
    // Every weight is f cos/p̄ with p̄ within a few % of cos/π: s.e. ~1e-3; 5 s.e. bound.
    EXPECT_NEAR(e.mean.r, 0.7, 5 * e.std_error.r + 1e-4) << c;
    EXPECT_LT(e.std_error.r, 5e-3);
    EXPECT_GT(std::abs(e.mean.r - 0.75), 10 * e.std_error.r) << "the estimate cannot tell 0.7 from 0.75";
  }
}

// The normalised Blinn-Phong (n + 8)/(8π) (N·H)^n at wo = N: with θh = θi/2,
// E = (n + 8) [2 (1 − c^(n+4))/(n + 4) − (1 − c^(n+2))/(n + 2)], c = cos(π/4); and BRDF Explorer's
// unnormalised blinnphong.brdf, (N·H)^n / (N·L): E = 8π (1 − c^(n+2))/(n + 2).
TEST(FileBrdf, BlinnPhongAlbedoAtNormalIncidenceMatchesItsClosedForm) {
  REQUIRE_GL();
  const double c = std::sqrt(0.5);
  for (float n : {10.0f, 50.0f, 200.0f}) {
    const auto file = FileBrdf::load(kOwn + "/blinnphong_normalised.brdf", {{"n", fmt::format("{}", n)}});
    const AnyBrdf brdf(file.get());
    const AlbedoEstimate e = directional_albedo(functions_of(brdf), {0, 0, 1}, 400000, 11);
    const double closed = (n + 8) * (2 * (1 - std::pow(c, n + 4)) / (n + 4) - (1 - std::pow(c, n + 2)) / (n + 2));
    EXPECT_NEAR(e.mean.r, closed, 4 * e.std_error.r + 1e-4) << "n " << n << " se " << e.std_error.r;
  }
  if (!std::filesystem::exists(kShared)) return;
  const double n = 100;
  const auto shared = FileBrdf::load(kShared + "/blinnphong.brdf");
  const AnyBrdf brdf(shared.get());
  const AlbedoEstimate e = directional_albedo(functions_of(brdf), {0, 0, 1}, 400000, 12);
  const double closed = 8 * 3.14159265358979323846 * (1 - std::pow(c, n + 2)) / (n + 2);
  EXPECT_NEAR(e.mean.r, closed, 4 * e.std_error.r + 1e-4) << "se " << e.std_error.r;
}

// The albedo view of a file (plot::albedo_data) estimates from the GLSL itself: cosine-weighted,
// stratified, one batch for every angle. At θo = 0 it meets the same closed form within 4 of the
// standard errors it reports; a wrong estimator (the cosine left out of the weight, 1/π off) is
// far outside them.
TEST(FileBrdf, AlbedoViewEstimatesTheGlslsAlbedo) {
  REQUIRE_GL();
  const double c = std::sqrt(0.5), n = 20;
  MaterialSpec spec;
  spec.name = "blinn-phong";
  spec.brdf_file = FileBrdf::load(kOwn + "/blinnphong_normalised.brdf", {{"n", "20"}});
  plot::AlbedoOptions o;
  o.samples = 40000, o.step = 30;
  const plot::Table t = plot::albedo_data({spec}, o);
  ASSERT_GE(t.rows.size(), 4u);
  const double closed = (n + 8) * (2 * (1 - std::pow(c, n + 4)) / (n + 4) - (1 - std::pow(c, n + 2)) / (n + 2));
  const double mean = t.rows[0][1], se = t.rows[0][5];
  EXPECT_EQ(t.rows[0][0], 0.0);
  EXPECT_GT(se, 0.0);
  EXPECT_LT(se, 0.01);  // s.e. ≈ 3e-3 at 40 000 stratified samples
  EXPECT_NEAR(mean, closed, 4 * se + 1e-4) << "se " << se;
  EXPECT_GT(std::abs(mean - closed / kPi), 10 * se);  // what a 1/π slip would give
}

// BRDF Explorer's disney.brdf and facet's disney2012 implement the same notes. disney.brdf takes
// baseColor in gamma 2.2 (its mon2lin), facet linear: the file gets lin^(1/2.2). Directions from
// 0.1 above the horizon (near it both lose digits in 1/(NdotL + NdotV)).
TEST(FileBrdf, BrdfExplorersDisneyMatchesFacetsDisney2012) {
  REQUIRE_GL();
  REQUIRE_SHARED();
  BrdfFile base = load_brdf_file(kShared + "/disney.brdf");
  Pcg32 rng(2012, 5);
  double worst = 0;
  const char* names[] = {"metallic", "subsurface", "specular", "roughness", "specularTint", "anisotropic",
                         "sheen", "sheenTint", "clearcoat", "clearcoatGloss"};
  for (int m = 0; m < 40; ++m) {
    DisneyMaterial mat;
    mat.base_color = {rng.next_float(), rng.next_float(), rng.next_float()};
    float* fields[] = {&mat.metallic, &mat.subsurface, &mat.specular, &mat.roughness, &mat.specular_tint, &mat.anisotropic,
                       &mat.sheen, &mat.sheen_tint, &mat.clearcoat, &mat.clearcoat_gloss};
    BrdfFile f = base;
    for (int k = 0; k < 10; ++k) {
      *fields[k] = rng.next_float();
      if (k == 3) *fields[k] = 0.1f + 0.9f * *fields[k];  // roughness ≥ 0.1: peaks a float grid resolves
      set_param(f, names[k], *fields[k]);
    }
    set_param(f, "baseColor", fmt::format("{},{},{}", std::pow(mat.base_color.r, 1 / 2.2f), std::pow(mat.base_color.g, 1 / 2.2f),
                                          std::pow(mat.base_color.b, 1 / 2.2f)));
    const GlslBrdf glsl(f);
    const DisneyBrdf facet_brdf(mat, {Model::disney2012, false});
    std::vector<Vec3> wo(256), wi(256);
    for (size_t i = 0; i < wo.size(); ++i) {
      const auto dir = [&] {
        const float z = 0.1f + 0.9f * rng.next_float(), phi = kTwoPi * rng.next_float(), r = std::sqrt(1 - z * z);
        return Vec3{r * std::cos(phi), r * std::sin(phi), z};
      };
      wo[i] = dir(), wi[i] = dir();
    }
    std::vector<Rgb> g(wo.size());
    glsl.eval(wo, wi, g);
    for (size_t i = 0; i < wo.size(); ++i) {
      const Rgb a = facet_brdf.eval(wo[i], wi[i]);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(a[c]) - g[i][c]) / std::max(1e-3, double(std::abs(a[c]))));
    }
  }
  // Float precision of two float implementations (pow(x, 2.2) and back included).
  EXPECT_LT(worst, 2e-4);
  RecordProperty("worst_relative_difference", fmt::format("{:.3g}", worst));
}

// χ² of facet's tabulated sampler (the table of the file) in its own cells, for three files; and
// it fails when the sampler is fed a table that is not its own (a broken sampler).
TEST(FileBrdf, TabulatedSamplerPassesChi2ForThreeFiles) {
  REQUIRE_GL();
  REQUIRE_SHARED();
  Chi2Config cc;
  cc.num_tests = 9;
  for (const char* name : {"cooktorrance.brdf", "walter.brdf", "orennayar.brdf"}) {
    const auto file = FileBrdf::load(kShared + "/" + name);
    for (float theta : {10.0f, 50.0f, 80.0f}) {
      const float t = theta * kPi / 180;
      const Vec3 wo{std::sin(t), 0, std::cos(t)};
      const Chi2Result r = chi2_measured(file->table(), wo, 200000, 17, cc);
      EXPECT_TRUE(r.passed) << name << " theta " << theta << ": " << r.message;
    }
  }
}

}  // namespace
}  // namespace facet

// ---- facet fit of .brdf files (analysis/fit.h) -------------------------------------------------------

namespace facet {
namespace {

MerlBrdf::BatchEval batch_of(const GlslBrdf& g) {
  return [&g](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) { g.eval(wo, wi, f); };
}

double param_value(const FileFitResult& r, const std::string& name) {
  for (const BrdfParam& q : r.params)
    if (q.name == name) return q.value.r;
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

// A Ward lobe fitted to Ward at other values recovers them, the anisotropic pair included (the
// bins are turned about the normal: a bin centre alone never sees alpha_y).
TEST(FileFit, WardRecoversItsOwnParametersFromTheDefaults) {
  REQUIRE_GL();
  BrdfFile target_file = load_brdf_file(kOwn + "/ward.brdf");
  set_param(target_file, "rho_d", 0.3f), set_param(target_file, "rho_s", 0.15f);
  set_param(target_file, "alpha_x", 0.12f), set_param(target_file, "alpha_y", 0.3f);
  const GlslBrdf target(target_file);
  const std::vector<FitBin> bins = fit_bins(batch_of(target), 1500, 1);
  GlslBrdf model(load_brdf_file(kOwn + "/ward.brdf"));  // 0.1, 0.2, 0.2, 0.2
  FileFitOptions opt;
  opt.starts = 4;
  const FileFitResult r = fit_brdf_file(model, bins, opt);
  EXPECT_EQ(r.fitted.size(), 4u);
  EXPECT_NEAR(param_value(r, "rho_d"), 0.3, 1e-3);
  EXPECT_NEAR(param_value(r, "rho_s"), 0.15, 1e-3);
  EXPECT_NEAR(param_value(r, "alpha_x"), 0.12, 1e-3);
  EXPECT_NEAR(param_value(r, "alpha_y"), 0.3, 1e-3);
  EXPECT_LT(r.rms_log_error, 1e-4);
  EXPECT_GT(r.start_rms_log_error, 100 * r.rms_log_error);
  EXPECT_EQ(r.non_finite, 0);
  // The model is left at the fit: its GLSL now reproduces the target.
  EXPECT_NEAR(model.eval(bins[7].wo, bins[7].wi).g, target.eval(bins[7].wo, bins[7].wi).g, 1e-3 * target.eval(bins[7].wo, bins[7].wi).g);
  RecordProperty("ward_fit", fmt::format("rms {:.3g}, {} batches, {:.2f} s", r.rms_log_error, r.evaluations, r.seconds));
}

// A held parameter stays where it is and the rest fit around it; a name the file lacks, or a
// file with nothing to fit, is an InputError; a target that is not finite is refused.
TEST(FileFit, HeldParametersAndBadInput) {
  REQUIRE_GL();
  BrdfFile target_file = load_brdf_file(kOwn + "/ward.brdf");
  set_param(target_file, "rho_s", 0.15f), set_param(target_file, "alpha_x", 0.25f), set_param(target_file, "alpha_y", 0.25f);
  const GlslBrdf target(target_file);
  const std::vector<FitBin> bins = fit_bins(batch_of(target), 800, 3);
  GlslBrdf model(load_brdf_file(kOwn + "/ward.brdf"));
  FileFitOptions opt;
  opt.starts = 3;
  opt.fixed = {"rho_d"};
  const FileFitResult r = fit_brdf_file(model, bins, opt);
  EXPECT_EQ(r.fitted, (std::vector<std::string>{"rho_s", "alpha_x", "alpha_y"}));
  EXPECT_EQ(param_value(r, "rho_d"), 0.1f);  // the target's too: the others recover
  EXPECT_NEAR(param_value(r, "rho_s"), 0.15, 1e-3);
  EXPECT_NEAR(param_value(r, "alpha_x"), 0.25, 1e-3);

  opt.fixed = {"nosuch"};
  EXPECT_THROW(fit_brdf_file(model, bins, opt), InputError);
  GlslBrdf bools(parse_brdf_file("analytic\n::begin parameters\nbool on 1\n::end parameters\n::begin shader\n"
                                 "vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) { return vec3(on ? 0.3 : 0.1); }\n::end shader\n",
                                 "bools.brdf"));
  opt.fixed = {};
  try {
    fit_brdf_file(bools, bins, opt);
    ADD_FAILURE() << "nothing to fit, no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bools.brdf: nothing to fit"), std::string::npos) << e.what();
  }
  const GlslBrdf infinite(parse_brdf_file("analytic\n::begin parameters\nfloat k 0 1 0\n::end parameters\n::begin shader\n"
                                          "vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) { return vec3(1.0 / k); }\n::end shader\n",
                                          "inf.brdf"));
  EXPECT_THROW(fit_bins(batch_of(infinite), 100, 1), InputError);
}

// The Disney parameters fitted to BRDF Explorer's disney.brdf (the same notes, in GLSL) recover
// the file's values: base colour (the file linearises it with pow 2.2), metallic, roughness.
TEST(FileFit, DisneyParametersOfBrdfExplorersDisney) {
  REQUIRE_GL();
  REQUIRE_SHARED();
  BrdfFile f = load_brdf_file(kShared + "/disney.brdf");
  set_param(f, "baseColor", "0.9,0.6,0.3");
  set_param(f, "metallic", 0.7f), set_param(f, "roughness", 0.35f), set_param(f, "sheen", 0.0f);
  const GlslBrdf target(f);
  FitOptions opt;
  opt.options.model = Model::disney2012;
  opt.bins = 1200, opt.starts = 6, opt.threads = 1;
  for (MaterialParam q : {MaterialParam::subsurface, MaterialParam::sheen, MaterialParam::sheen_tint, MaterialParam::clearcoat,
                          MaterialParam::clearcoat_gloss, MaterialParam::specular_tint})
    opt.fixed.push_back({q, 0.0f});
  opt.fixed.push_back({MaterialParam::specular, 0.5f});
  const FitResult r = fit_disney(fit_bins(batch_of(target), opt.bins, 2), opt);
  EXPECT_NEAR(r.material.metallic, 0.7, 5e-3);
  EXPECT_NEAR(r.material.roughness, 0.35, 5e-3);
  EXPECT_NEAR(r.material.base_color.r, std::pow(0.9, 2.2), 5e-3);
  EXPECT_NEAR(r.material.base_color.g, std::pow(0.6, 2.2), 5e-3);
  EXPECT_NEAR(r.material.base_color.b, std::pow(0.3, 2.2), 5e-3);
  EXPECT_LT(r.rms_log_error, 1e-3);
}

}  // namespace
}  // namespace facet

// ---- a file's own importance sampler (isFunc, analysis/file_sampler.h) -------------------------------

namespace facet {
namespace {

// The isFunc section compiles with the file's parameters and BRDF in scope; its values are the
// GLSL's: Lambert's cosine sampler returns pdf = cos/pi and f = reflectance/pi at its samples.
TEST(FileSampler, IsFuncRunsWithTheFilesParametersAndBrdf) {
  REQUIRE_GL();
  const auto f = FileBrdf::load(kOwn + "/lambert_sampled.brdf", {{"reflectance", "0.6"}});
  ASSERT_TRUE(f->glsl().has_sampler());
  std::vector<Vec3> wo(64, normalize(Vec3{0.3f, 0.1f, 0.9f}));
  std::vector<Vec2> u(64);
  Pcg32 rng(3);
  for (Vec2& x : u) x = {rng.next_float(), rng.next_float()};
  std::vector<FileSample> s(64);
  f->glsl().sample(wo, u, s);
  for (const FileSample& x : s) {
    EXPECT_NEAR(length(x.wi), 1.0f, 1e-5f);
    EXPECT_NEAR(x.pdf, x.wi.z / kPi, 1e-6f);
    EXPECT_NEAR(x.f.g, 0.6f / kPi, 1e-6f);
  }
  EXPECT_FALSE(FileBrdf::load(kOwn + "/ward.brdf")->glsl().has_sampler());
}

// An unbiased sampler passes (Lambert's cosine sampler; a Phong lobe and diffuse mixture with the
// mixture's pdf), and each way of biasing one fails: the mixture's pdf with the wrong lobe weight,
// a sampler that never reaches the hemisphere below 60°, a pdf 10 % too large on one side.
TEST(FileSampler, UnbiasedSamplersPassAndEachBiasFails) {
  REQUIRE_GL();
  for (const char* name : {"lambert_sampled", "phong_sampled"}) {
    const auto f = FileBrdf::load(kOwn + "/" + name + ".brdf");
    const FileSamplerCheck c = check_file_sampler(*f, 400000, 1);
    EXPECT_TRUE(c.passed) << name << ": worst |z| " << c.worst_z << " at " << c.worst_where;
    EXPECT_NEAR(c.own_albedo, c.facet_albedo, 4 * std::hypot(c.own_albedo_se, c.facet_albedo_se) + 1e-6) << name;
    RecordProperty(std::string(name) + "_worst_z", fmt::format("{:.2f} (threshold {:.2f})", c.worst_z, c.threshold));
  }
  const std::string phong = test::read_text_file(kOwn + "/phong_sampled.brdf");
  const auto broken = [&](const std::string& from, const std::string& to) {
    std::string text = phong;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return std::make_shared<FileBrdf>(parse_brdf_file(text, "broken.brdf"));
  };
  const std::pair<std::string, std::string> biases[] = {
      // the pdf's lobe weight is not the sampler's
      {"    return ps * (n + 1)", "    ps = 0.5;\n    return ps * (n + 1)"},
      // the diffuse part only reaches cos(theta) > 0.5, its pdf renormalised to that cap
      {"        u = (u - ps) / (1 - ps);\n", "        u = 0.75 * (u - ps) / (1 - ps);\n"},
      // 10 % too much pdf where y > 0
      {"    pdf = phongPdf(wi, normal);", "    pdf = phongPdf(wi, normal) * (wi.y > 0 ? 1.1 : 1.0);"},
  };
  int k = 0;
  for (const auto& [from, to] : biases) {
    const FileSamplerCheck c = check_file_sampler(*broken(from, to), 400000, 1);
    EXPECT_FALSE(c.passed) << to << ": worst |z| " << c.worst_z << " at " << c.worst_where;
    RecordProperty(fmt::format("bias{}_worst_z", k++), fmt::format("{:.1f} at {}", c.worst_z, c.worst_where));
  }
}

// An error in the isFunc section carries the file's own line.
TEST(FileSampler, IsFuncCompileErrorsCarryTheFilesLine) {
  REQUIRE_GL();
  const std::string text = "analytic\n::begin parameters\nfloat k 0 1 0.5\n::end parameters\n::begin shader\n"
                           "vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) { return vec3(k); }\n::end shader\n"
                           "::begin isFunc\nvec3 sampleBRDF(float u, float v, vec3 N, vec3 X, vec3 Y, out vec3 wi, out float pdf) {\n"
                           "  wi = N; pdf = undefined_thing;\n  return vec3(0);\n}\n::end isFunc\n";
  const std::string e = error_of(text);
  EXPECT_NE(e.find("broken.brdf:10: GLSL: "), std::string::npos) << e;
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

// The EGL device platform (EGL_EXT_platform_device), which a GPU driver without Mesa offers, runs
// the same GLSL: Mesa offers it too (its software device), so it is checked here by asking for it
// first. The context is one per process, made on first use: CTest runs this test in a process of
// its own; run among other tests in one process, it skips.
TEST(GlContext, DevicePlatformEvaluatesTheSameGlsl) {
  ::setenv("FACET_EGL_PLATFORM", "device", 1);
  REQUIRE_GL();
  if (gl::egl_platform() != "device") GTEST_SKIP() << "the process's context was made before (platform " << gl::egl_platform() << ")";
  EXPECT_NE(gl::ComputeProgram::renderer().find("EGL device platform"), std::string::npos) << gl::ComputeProgram::renderer();
  BrdfFile f = load_brdf_file(kOwn + "/ward.brdf");
  set_param(f, "rho_d", 0.3f), set_param(f, "alpha_x", 0.5f);
  const GlslBrdf g(f);
  const float f0 = g.eval(Vec3{0, 0, 1}, Vec3{0, 0, 1}).g;
  EXPECT_NEAR(f0, 0.3 / kPi + 0.2 / (4 * kPi * 0.5 * 0.2), 1e-6);
}

}  // namespace
}  // namespace facet
