// `facet verify` as a library call: both models pass a reduced sweep, and Disney 2012's known
// energy gain is reported, not hidden.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <set>
#include <sstream>

#include "facet/analysis/verify.h"
#include "support/sanitized.h"

namespace facet {
namespace {

VerifyConfig small(Model model) {
  VerifyConfig c;
  c.options.model = model;
  c.samples = 20000;
  c.pairs = 2000;
  c.random_materials = 6;
  c.seed = 5;
  c.furnace_samples = 50000;
  return c;
}

TEST(Verify, SweepHasEveryParameterAtThreeValuesAndRandomMaterials) {
  const auto m = verify_materials(200, 1);
  EXPECT_EQ(m.size(), 33u + 22u + 200u);  // one at a time, corner cases (3 with the KHR sheen layer), random
  // With transmission (principled): 18 glass and sheets, 2 mixed, and every fourth random one.
  const auto t = verify_materials(200, 1, true);
  EXPECT_EQ(t.size(), 33u + 22u + 20u + 200u);
  int transmissive = 0;
  for (const NamedMaterial& n : t) transmissive += is_transmissive(n.material);
  EXPECT_EQ(transmissive, 20 + 50);
  EXPECT_EQ(m[0].name, "baseColor=0");
  EXPECT_EQ(m[3 * 4 + 2].name, "roughness=1");
  EXPECT_EQ(m[3 * 4 + 2].material.roughness, 1.0f);
  const size_t first_random = 33 + 22;
  EXPECT_EQ(m[first_random].name, "random#0");
  EXPECT_EQ(verify_materials(5, 7)[first_random + 1].material.metallic, verify_materials(5, 7)[first_random + 1].material.metallic)
      << "the same seed gives the same materials";
  EXPECT_NE(verify_materials(5, 7)[first_random].material.metallic, verify_materials(5, 8)[first_random].material.metallic);
}

// Each model passes the reduced sweep (75 fixed materials, 6 random, 20 000 samples: albedo s.e.
// ≤ 3e-3, furnace rows at 50 000 samples), and Disney 2012's known gain is reported as such. One
// test per model, so that CTest runs them side by side.
void expect_model_passes(Model model) {
  VerifyConfig c = small(model);
  // The glass and sheet rows of this sweep are TransmissiveRowsAreCheckedOverTheSphere's (the same
  // seeds); here the opaque ones and the whole furnace. Under the sanitizers a quarter of them
  // (support/sanitized.h), and the row the gain is read from.
  c.select = [](const std::string& name, const DisneyMaterial& m) {
    return !is_transmissive(m) && (test::sanitizer_keeps(name) || name == "roughness=1");
  };
  c.select_furnace = [](const std::string& row) { return test::sanitizer_keeps(row) || row == "metal roughness 1"; };
  const VerifyReport r = run_verify(c);
  EXPECT_TRUE(r.passed) << model_name(model);
  std::ostringstream out;
  print_verify_report(r, out, false);
  EXPECT_NE(out.str().find("result: PASS"), std::string::npos);
  EXPECT_NE(out.str().find("white furnace"), std::string::npos);
  // Isotropic, anisotropic at φo = 0°, 45°, 90°, layered; principled adds clear glass
  // (5 roughnesses × 3 iors × outside, inside).
  if (!test::kSanitized) {
    ASSERT_EQ(r.furnace.size(), model == Model::principled ? 60u : 30u);
  }
  if (model == Model::disney2012) {
    EXPECT_FALSE(r.energy_conserving_model);
    EXPECT_GT(r.gains, 0) << "the Burley diffuse gains energy at grazing angles";
    EXPECT_NE(out.str().find("known property"), std::string::npos);
    // A rough white dielectric at grazing view: Disney's diffuse is the gain (≈ 1.5).
    for (const MaterialVerdict& v : r.rows) {
      if (v.material.name == "roughness=1") {
        EXPECT_GT(v.albedo_max, 1.3);
      }
    }
    const auto metal1 = std::find_if(r.furnace.begin(), r.furnace.end(), [](const FurnaceRow& f) { return f.name == "metal roughness 1"; });
    ASSERT_NE(metal1, r.furnace.end());
    EXPECT_LT(metal1->albedo[0], 0.32);  // white metal, roughness 1: 1 − ln 2
  } else {
    EXPECT_TRUE(r.energy_conserving_model);
    EXPECT_EQ(r.gains, 0) << "no material with white baseColor reflects more than it receives";
    for (const FurnaceRow& f : r.furnace) {
      EXPECT_TRUE(f.passed);
      for (double a : f.albedo) EXPECT_NEAR(a, 1.0, 0.01);
    }
  }
}

TEST(Verify, BothModelsPassAndDisneysGainIsReported) { expect_model_passes(Model::disney2012); }
TEST(Verify, PrincipledPassesTheReducedSweep) { expect_model_passes(Model::principled); }

TEST(Verify, TheResultLineCountsWhatRan) {
  // Materials, and the furnace's rows only where the furnace ran (--furnace-samples 0 skips it):
  // "0 of 80 materials", not "0 of 140 materials and furnace rows" with no furnace table.
  VerifyReport r;
  r.rows.resize(3);
  for (MaterialVerdict& v : r.rows) v.passed = true;
  r.rows[1].passed = false;
  r.furnace.resize(4);
  r.furnace[2].passed = false;
  r.config.furnace_samples = 0;
  std::ostringstream skipped;
  print_verify_report(r, skipped, false);
  EXPECT_NE(skipped.str().find("(1 of 3 materials failed a check)"), std::string::npos) << skipped.str();
  r.config.furnace_samples = 1000;
  r.furnace[0].albedo = r.furnace[1].albedo = r.furnace[2].albedo = r.furnace[3].albedo = std::vector<double>(r.config.furnace_cos.size(), 1.0);
  std::ostringstream ran;
  print_verify_report(r, ran, false);
  EXPECT_NE(ran.str().find("(1 of 3 materials and 1 of 4 furnace rows failed a check)"), std::string::npos) << ran.str();
}

TEST(Verify, AShortenedRunGivesNoFalseRedVerdict) {
  // `facet verify --random 5 --samples 10000 --pairs 1000 --furnace-samples 0` (seed 1) failed
  // glass,r=1,ior=2.4 on χ² (p 1.1e-5 against the Šidák threshold 2.3e-5) before a failed test of
  // facet's sampler was re-run with 4x the samples to decide. The row alone, same seeds.
  VerifyConfig c;
  c.random_materials = 5, c.samples = 10000, c.pairs = 1000, c.furnace_samples = 0, c.seed = 1;
  c.select = [](const std::string& name, const DisneyMaterial&) { return name == "glass,r=1,ior=2.4"; };
  const VerifyReport r = run_verify(c);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_TRUE(r.rows[0].passed) << r.rows[0].chi2_message;
}

TEST(Verify, AnEnergyConservingModelFailsOnAGain) {
  // The furnace check of an energy-conserving model is a real check: disney2012's numbers would
  // fail it. (Evaluated directly: the verdict logic is the one run_verify uses.) The furnace only.
  VerifyConfig c = small(Model::disney2012);
  c.random_materials = 0;
  c.select = [](const std::string&, const DisneyMaterial&) { return false; };
  const VerifyReport r = run_verify(c);
  EXPECT_TRUE(r.rows.empty());
  int outside = 0;
  for (const FurnaceRow& f : r.furnace)
    for (double a : f.albedo) outside += a < 0.99 || a > 1.001;
  EXPECT_GT(outside, 10);
}

TEST(Verify, IsIndependentOfThreadCount) {
  // Determinism, not statistics: few samples and one χ² angle (the same code paths: the χ²
  // quadrature, not the samples, is most of the cost), the furnace included.
  VerifyConfig a = small(Model::principled);
  a.random_materials = 3, a.samples = 4000, a.pairs = 500, a.furnace_samples = 4000;
  a.chi2_theta_deg = {50.0f};
  // Every third row (an FNV hash of its name: opaque, glass and random ones among them), and under
  // the sanitizers a quarter of those: each row is seeded by its index, so a row's result depends
  // on the thread count or does not, whichever rows run with it.
  const auto third = [](const std::string& name) { return (test::name_hash(name) >> 8) % 3 == 0 && test::sanitizer_keeps(name); };
  a.select = [third](const std::string& name, const DisneyMaterial&) { return third(name); };
  a.select_furnace = third;
  VerifyConfig b = a;
  a.threads = 1, b.threads = 2;
  const VerifyReport ra = run_verify(a), rb = run_verify(b);
  ASSERT_EQ(ra.rows.size(), rb.rows.size());
  if (!test::kSanitized) {
    EXPECT_GT(std::count_if(ra.rows.begin(), ra.rows.end(), [](const MaterialVerdict& v) { return is_transmissive(v.material.material); }), 0);
  }
  for (size_t i = 0; i < ra.rows.size(); ++i) {
    EXPECT_EQ(ra.rows[i].albedo_max, rb.rows[i].albedo_max);
    EXPECT_EQ(ra.rows[i].chi2_min_p, rb.rows[i].chi2_min_p);
  }
  ASSERT_EQ(ra.furnace.size(), rb.furnace.size());
  for (size_t i = 0; i < ra.furnace.size(); ++i) EXPECT_EQ(ra.furnace[i].albedo, rb.furnace[i].albedo);
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

// Issue target: every material of the default sweep, with white baseColor, has albedo in
// [0.99, 1.001] (± 3 standard errors) at every (θo, φo). Here every fixed material and check with
// 20 random materials at a fifth of the samples (albedo s.e. ≤ 3e-3 per estimate); the whole
// default sweep (275 materials, 100 000 samples, and the furnace table) is `facet verify` itself,
// which .ci/run runs once, and whose report tests/cli/check_verify_readme.py holds the README's
// excerpt against (docs/testing.md).
TEST(Verify, PrincipledDefaultSweepMeetsTheStrictEnergyTarget) {
  VerifyConfig c;
  c.options.model = Model::principled;
  c.furnace_samples = 0;
  c.random_materials = 20, c.samples = 20000, c.pairs = 2000;
  // Energy is this test's target; the same sweep's sampling is PrincipledPassesTheReducedSweep's.
  c.chi2_theta_deg = {};
  const VerifyReport r = run_verify(c);
  EXPECT_EQ(r.rows.size(), 275u - 200u + 20u);
  EXPECT_EQ(r.gains, 0);
  EXPECT_EQ(r.losses, 0);
  EXPECT_TRUE(r.passed);
}

// fn with its eval replaced, the sampler unchanged: each sample's f and weight come from the new eval.
BrdfFunctions with_eval(BrdfFunctions fn, const std::function<Rgb(Vec3, Vec3)>& eval) {
  auto sample = fn.sample;
  fn.sample = [sample, eval](Vec3 wo, Vec2 u, float ul) {
    BrdfSample s = sample(wo, u, ul);
    if (s.valid()) s.f = eval(wo, s.wi), s.weight = s.f * (std::abs(s.wi.z) / s.pdf);
    return s;
  };
  fn.eval = eval;
  return fn;
}

// verify must fail a model that is wrong by a few per cent: the specular lobe scaled by 0.95 (a
// loss) or by 1.05 (a gain), f = f_principled + (s − 1) f_spec, with the sampler unchanged.
BrdfFunctions scaled_specular(const DisneyBrdf& b, float scale) {
  BrdfFunctions fn = functions_of(b);
  const auto eval = [&b, scale](Vec3 wo, Vec3 wi) {
    const Rgb f = b.eval(wo, wi);
    if (wo.z <= 0 || wi.z <= 0) return f;
    const Rgb spec = b.specular().eval(wo, wi, half_vector(wo, wi));
    const Rgb g = f + spec * (scale - 1.0f);
    return Rgb(std::max(0.0f, g.r), std::max(0.0f, g.g), std::max(0.0f, g.b));
  };
  return with_eval(fn, eval);
}

// The rows the broken-model tests look at: the specular lobe's (metals, roughness, anisotropy) and
// the metal furnace rows, with their seeds in the whole sweep. A third of the sweep's work.
VerifyConfig specular_rows() {
  VerifyConfig c = small(Model::principled);
  c.random_materials = 4;
  c.furnace_samples = 20000;
  c.chi2_theta_deg = {};  // the broken models keep their sampler: what fails is energy
  c.select = [](const std::string& name, const DisneyMaterial&) {
    return name.rfind("metallic=", 0) == 0 || name.rfind("roughness=", 0) == 0 || name.rfind("aniso=1", 0) == 0 || name.rfind("random#", 0) == 0;
  };
  c.select_furnace = [](const std::string& row) { return row.rfind("metal", 0) == 0; };
  return c;
}

void expect_scaled_specular_fails(float scale) {
  VerifyConfig c = specular_rows();
  c.functions = [scale](const DisneyBrdf& b) { return scaled_specular(b, scale); };
  const VerifyReport r = run_verify(c);
  EXPECT_FALSE(r.passed) << scale;
  if (scale < 1) {
    EXPECT_GT(r.losses, 0);
  } else {
    EXPECT_GT(r.gains, 0);
  }
  int furnace_failed = 0;
  for (const FurnaceRow& f : r.furnace) furnace_failed += !f.passed;
  EXPECT_GT(furnace_failed, 5) << scale;
  std::ostringstream out;
  print_verify_report(r, out, false);
  EXPECT_NE(out.str().find(scale < 1 ? "LOSS: FAIL" : "GAIN: FAIL"), std::string::npos);
  EXPECT_NE(out.str().find("result: FAIL"), std::string::npos);
}

TEST(Verify, FailsAModelWithALobeScaledByFivePerCent) { expect_scaled_specular_fails(0.95f); }
TEST(Verify, FailsAModelWithALobeScaledUpByFivePerCent) { expect_scaled_specular_fails(1.05f); }
// The unbroken model passes the same rows: the failures above are the scaling's.
TEST(Verify, TheUnbrokenModelPassesTheSpecularRows) { EXPECT_TRUE(run_verify(specular_rows()).passed); }

// The KHR sheen layer added without its albedo scaling (f_base + f_sheen): its rows must fail on a
// gain, and only they (the layer loses by design, so a loss alone never fails it).
BrdfFunctions unscaled_khr_sheen(const DisneyBrdf& b) {
  BrdfFunctions fn = functions_of(b);
  if (!b.khr_sheen().active()) return fn;
  DisneyMaterial base = b.material();
  base.khr_sheen_color = Rgb(0.0f);
  const auto under = std::make_shared<const DisneyBrdf>(base, b.options());
  const auto eval = [&b, under](Vec3 wo, Vec3 wi) {
    return wo.z > 0 && wi.z > 0 ? under->eval(wo, wi) + b.khr_sheen().eval(wo, wi) : Rgb();
  };
  return with_eval(fn, eval);
}

TEST(Verify, FailsAKhrSheenLayerWithoutAlbedoScaling) {
#ifdef FACET_SANITIZED_TESTS
  GTEST_SKIP() << "statistics: the release build's job (the verify code paths run in the other verify tests)";
#endif
  VerifyConfig c = small(Model::principled);
  c.random_materials = 4;
  c.furnace_samples = 0;
  c.functions = unscaled_khr_sheen;
  c.chi2_theta_deg = {};  // the sampler is unchanged: what fails is energy
  // The sheen rows and, as the rows that must not fail, the base layers' one-at-a-time rows.
  c.select = [](const std::string& name, const DisneyMaterial&) {
    return name.find("khrSheen") != std::string::npos || name.rfind("sheen", 0) == 0 || name.rfind("metallic=", 0) == 0 || name.rfind("random#", 0) == 0;
  };
  const VerifyReport r = run_verify(c);
  EXPECT_FALSE(r.passed);
  int sheen_failed = 0, other_failed = 0;
  for (const MaterialVerdict& v : r.rows) {
    const bool sheen = max_component(v.material.material.khr_sheen_color) > 0;
    (sheen ? sheen_failed : other_failed) += !v.passed;
    if (sheen) {
      EXPECT_TRUE(v.energy_gain) << v.material.name;
    }
  }
  EXPECT_EQ(sheen_failed, 3);
  EXPECT_EQ(other_failed, 0);
}

// The same for transmission: the transmitted part of every transmissive material scaled by 0.95
// (a loss) or 1.05 (a gain), sampler unchanged. Only glass rows may fail, and they must.
BrdfFunctions scaled_transmission(const AnyBrdf& b, float scale) {
  BrdfFunctions fn = functions_of(b);
  const auto eval = [&b, scale](Vec3 wo, Vec3 wi) {
    const Rgb f = b.eval(wo, wi);
    return wo.z * wi.z < 0 ? f * scale : f;
  };
  return with_eval(fn, eval);
}

// Glass and sheets, the opaque rows of every third parameter (they must not fail), the glass
// furnace rows.
void expect_scaled_transmission_fails(float scale) {
  VerifyConfig c = small(Model::principled);
  c.random_materials = 4;
  c.furnace_samples = 20000;
  c.transmissive_functions = [scale](const AnyBrdf& b) { return scaled_transmission(b, scale); };
  c.chi2_theta_deg = {};  // the sampler is unchanged: what fails is energy
  c.select = [](const std::string& name, const DisneyMaterial& m) {
    return is_transmissive(m) || name.rfind("metallic=", 0) == 0 || name.rfind("specular=", 0) == 0 || name.rfind("random#", 0) == 0;
  };
  c.select_furnace = [](const std::string& row) { return row.rfind("glass", 0) == 0; };
  const VerifyReport r = run_verify(c);
  EXPECT_FALSE(r.passed) << scale;
  int glass_failed = 0, other_failed = 0;
  for (const MaterialVerdict& v : r.rows) (is_transmissive(v.material.material) ? glass_failed : other_failed) += !v.passed;
  EXPECT_GT(glass_failed, 10) << scale;
  EXPECT_EQ(other_failed, 0) << scale;
  int furnace_failed = 0;
  for (const FurnaceRow& f : r.furnace) furnace_failed += !f.passed;
  EXPECT_GT(furnace_failed, 20) << scale;
  if (scale < 1) EXPECT_GT(r.losses, 0);
  else EXPECT_GT(r.gains, 0);
}

TEST(Verify, FailsATransmissionScaledByFivePerCent) { expect_scaled_transmission_fails(0.95f); }
TEST(Verify, FailsATransmissionScaledUpByFivePerCent) { expect_scaled_transmission_fails(1.05f); }

// A transmissive material's checks: the generalised reciprocity holds to float precision, the
// flux albedo of each view is 1 for white glass, and χ² runs on both halves of the sphere.
TEST(Verify, TransmissiveRowsAreCheckedOverTheSphere) {
  VerifyConfig c = small(Model::principled);
  c.random_materials = 0;
  c.furnace_samples = 0;
  c.select = [](const std::string& name, const DisneyMaterial& m) { return is_transmissive(m) && test::sanitizer_keeps(name); };
  const VerifyReport r = run_verify(c);
  int glass = 0;
  for (const MaterialVerdict& v : r.rows) {
    if (!is_transmissive(v.material.material)) continue;
    ++glass;
    EXPECT_TRUE(v.passed) << v.material.name << ": " << v.chi2_message;
    EXPECT_LT(v.pairs.worst_reciprocity, 1e-5) << v.material.name;
    EXPECT_GT(v.albedo_min, 0.97) << v.material.name;  // white: reflected + transmitted flux is 1
  }
  EXPECT_EQ(glass, test::kSanitized ? int(r.rows.size()) : 20);
  EXPECT_GT(glass, 0);
}

}  // namespace
}  // namespace facet
