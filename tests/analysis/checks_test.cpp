// The plausibility checks detect what they claim to detect, on BRDFs known to be wrong, and
// measure correct ones exactly where a closed form exists.
#include <gtest/gtest.h>

#include "facet/analysis/checks.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

// A Lambertian BRDF of albedo rho, cosine-sampled: the closed-form reference.
BrdfFunctions lambert(float rho) {
  return {
      [rho](Vec3 wo, Vec3 wi) { return wo.z > 0 && wi.z > 0 ? Rgb(rho * kInvPi) : Rgb(); },
      [rho](Vec3 wo, Vec2 u, float) {
        BrdfSample s;
        if (wo.z <= 0) return s;
        s.wi = square_to_cosine_hemisphere(u);
        if (s.wi.z <= 0) return BrdfSample{};
        s.pdf = pdf_cosine_hemisphere(s.wi);
        s.f = Rgb(rho * kInvPi);
        s.weight = Rgb(rho);
        s.lobe = Lobe::diffuse;
        return s;
      },
      [](Vec3 wo, Vec3 wi) { return wo.z > 0 ? pdf_cosine_hemisphere(wi) : 0.0f; },
  };
}

TEST(Checks, LambertAlbedoIsExact) {
  const AlbedoEstimate e = directional_albedo(lambert(0.7f), {0, 0, 1}, 10000, 1);
  EXPECT_NEAR(e.mean.r, 0.7f, 1e-6f);
  EXPECT_NEAR(e.std_error.r, 0.0f, 1e-6f);
}

TEST(Checks, PairsOfACorrectBrdf) {
  const PairCheck p = check_pairs(lambert(0.5f), 10000, 1);
  EXPECT_EQ(p.negative, 0);
  EXPECT_EQ(p.non_finite, 0);
  EXPECT_EQ(p.worst_reciprocity, 0.0);
}

TEST(Checks, DetectsNonReciprocity) {
  BrdfFunctions b = lambert(0.5f);
  b.eval = [](Vec3 wo, Vec3 wi) { return wo.z > 0 && wi.z > 0 ? Rgb(kInvPi * (1 + 0.01f * wo.z)) : Rgb(); };
  EXPECT_GT(check_pairs(b, 1000, 1).worst_reciprocity, 1e-3);
}

TEST(Checks, TheTypicalReciprocityErrorIsTheMedianAwayFromGrazing) {
  // f(wo, wi) = e^{cos θo}: a pair's error is 1 − e^{−|cos θo − cos θi|}. With the test's directions
  // (cos θ uniform, 2 % at normal incidence, 10 % grazing and left out), the median over the pairs
  // above 10° elevation is 0.2199 (numpy, 4·10⁶ pairs; 0.2150 without the normal-incidence share).
  // 20 000 pairs: the median's standard error is ~0.002.
  BrdfFunctions b = lambert(0.5f);
  b.eval = [](Vec3 wo, Vec3 wi) { return wo.z > 0 && wi.z > 0 ? Rgb(std::exp(wo.z)) : Rgb(); };
  const PairCheck p = check_pairs(b, 20000, 1);
  EXPECT_NEAR(p.median_reciprocity, 0.2199, 0.008);
  EXPECT_NEAR(p.worst_reciprocity, 1 - std::exp(-1.0), 0.01);
  EXPECT_EQ(check_pairs(lambert(0.5f), 1000, 1).median_reciprocity, 0.0);
}

TEST(Checks, DetectsNegativeAndNonFiniteValues) {
  BrdfFunctions b = lambert(0.5f);
  b.eval = [](Vec3 wo, Vec3 wi) { return Rgb(wo.z - wi.z); };
  EXPECT_GT(check_pairs(b, 1000, 1).negative, 0);
  b.eval = [](Vec3 wo, Vec3) { return wo.z == 1.0f ? Rgb(NAN) : Rgb(0.1f); };
  EXPECT_GT(check_pairs(b, 1000, 1).non_finite, 0);  // normal incidence is among the pairs
}

TEST(Checks, AlbedoSeesAnEnergyGain) {
  const AlbedoEstimate e = directional_albedo(lambert(1.2f), {0.6f, 0, 0.8f}, 1000, 1);
  EXPECT_GT(e.mean.g, 1.0f);
}

TEST(Checks, Chi2FailsAWrongBrdfPdf) {
  BrdfFunctions b = lambert(0.5f);
  b.pdf = [](Vec3, Vec3 wi) { return pdf_uniform_hemisphere(wi); };
  Chi2Config cfg;
  EXPECT_FALSE(chi2_brdf(b, {0, 0, 1}, 100000, 1, cfg).passed);
  EXPECT_TRUE(chi2_brdf(lambert(0.5f), normalize(Vec3{0.5f, 0, 0.5f}), 100000, 1, cfg).passed);
}

}  // namespace
}  // namespace facet
