// GTR distributions: the normalisation ∫ D(h) cosθh dω = 1 for α from 0.001 to 1 (≤ 1e-3), the
// closed-form constants against the general one, and χ² of the D·cos samplers.
#include <gtest/gtest.h>

#include "facet/analysis/chi2.h"
#include "facet/bsdf/gtr.h"
#include "support/quadrature.h"

namespace facet {
namespace {

const float kAlphas[] = {0.001f, 0.002f, 0.005f, 0.01f, 0.03f, 0.1f, 0.25f, 0.5f, 0.75f, 0.999f, 1.0f};

// ∫ D cosθ dω for an isotropic D: 2π ∫ D(θ) cosθ sinθ dθ.
double projected_area(const std::function<float(Vec3)>& d) {
  return 2.0 * M_PI * test::integrate_theta([&](double t) {
    return double(d(test::direction(t, 0.0))) * std::cos(t) * std::sin(t);
  }, 20000);
}

TEST(Gtr, Gtr2IsNormalised) {
  for (float a : kAlphas)
    EXPECT_NEAR(projected_area([a](Vec3 h) { return D_gtr2(h, a); }), 1.0, 1e-3) << "alpha " << a;
}

TEST(Gtr, Gtr1IsNormalised) {
  for (float a : kAlphas)
    EXPECT_NEAR(projected_area([a](Vec3 h) { return D_gtr1(h, a); }), 1.0, 1e-3) << "alpha " << a;
}

TEST(Gtr, GeneralGammaIsNormalised) {
  for (float gamma : {0.5f, 1.0f, 1.5f, 2.0f, 3.0f, 5.0f, 10.0f})
    for (float a : kAlphas)
      EXPECT_NEAR(projected_area([a, gamma](Vec3 h) { return D_gtr(h, a, gamma); }), 1.0, 1e-3)
          << "alpha " << a << " gamma " << gamma;
}

TEST(Gtr, AnisotropicGgxIsNormalised) {
  const std::pair<float, float> cases[] = {{0.001f, 0.001f}, {0.01f, 0.1f}, {0.3f, 0.03f}, {0.5f, 1.0f}, {1.0f, 1.0f}};
  for (const auto& [x, y] : cases) {
    const float ax = x, ay = y;  // clang 14 cannot capture structured bindings
    const double i = test::integrate_hemisphere(
        [&](Vec3 h) { return double(D_gtr2_aniso(h, ax, ay)) * h.z; }, 4000, 512);
    EXPECT_NEAR(i, 1.0, 1e-3) << ax << " " << ay;
  }
}

TEST(Gtr, ClosedFormConstantsAreTheGeneralOnes) {
  for (double a : {0.001, 0.01, 0.2, 0.5, 0.9}) {
    const double a2 = a * a;
    EXPECT_NEAR(gtr_normalization(a, 2.0), a2 / M_PI, 1e-12 * a2 / M_PI + 1e-15);
    EXPECT_NEAR(gtr_normalization(a, 1.0), (a2 - 1.0) / (M_PI * std::log(a2)), 1e-12);
    // The formula as REFERENCES.md writes it, for a γ where it does not overflow.
    const double g = 3.0;
    EXPECT_NEAR(gtr_normalization(a, g) / ((g - 1) * (a2 - 1) / (M_PI * (1 - std::pow(a2, 1 - g)))), 1.0, 1e-10);
    // Continuity at γ = 1 and α = 1.
    EXPECT_NEAR(gtr_normalization(a, 1.0 + 1e-9), gtr_normalization(a, 1.0), 1e-7);
  }
  EXPECT_DOUBLE_EQ(gtr_normalization(1.0, 2.0), 1.0 / M_PI);
  EXPECT_NEAR(gtr_normalization(1.0 - 1e-9, 2.0), 1.0 / M_PI, 1e-8);
  // D_gtr with γ = 2 and 1 is D_gtr2 and D_gtr1.
  const Vec3 h = normalize(Vec3{0.1f, 0.2f, 0.9f});
  EXPECT_NEAR(D_gtr(h, 0.3f, 2.0f) / D_gtr2(h, 0.3f), 1.0, 1e-5);
  EXPECT_NEAR(D_gtr(h, 0.3f, 1.0f) / D_gtr1(h, 0.3f), 1.0, 1e-5);
  EXPECT_NEAR(D_gtr2_aniso(h, 0.3f, 0.3f) / D_gtr2(h, 0.3f), 1.0, 1e-5);
}

TEST(Gtr, SeedFormMatchesTheTextbookForm) {
  // Seed eq. (3) with c: c / (α² cos² + sin²)^γ = c / (1 + (α² − 1) cos²)^γ.
  for (float a : {0.05f, 0.4f}) {
    for (float theta : {0.0f, 0.3f, 1.0f, 1.5f}) {
      const Vec3 h = test::direction(theta, 0.4);
      const double c2 = double(h.z) * h.z;
      const double textbook = (a * a / M_PI) / std::pow(1.0 + (a * a - 1.0) * c2, 2.0);
      EXPECT_NEAR(D_gtr2(h, a) / textbook, 1.0, 1e-4);
    }
  }
}

TEST(Gtr, SamplersFollowDCos) {
  const float alphas[] = {0.001f, 0.02f, 0.3f, 1.0f};
  const int tests = 4 * 4;
  Chi2Config cfg;
  cfg.num_tests = tests;
  const Chi2Domain domain{Chi2Param::log_theta_hemisphere, std::nullopt};
  for (float a : alphas) {
    struct Case {
      const char* name;
      std::function<Vec3(Vec2)> sample;
      std::function<double(Vec3)> pdf;
    } cases[] = {
        {"gtr1", [a](Vec2 u) { return sample_gtr1_h(a, u); }, [a](Vec3 h) { return double(pdf_gtr1_h(h, a)); }},
        {"gtr2", [a](Vec2 u) { return sample_gtr2_h(a, u); }, [a](Vec3 h) { return double(pdf_gtr2_h(h, a)); }},
        {"gtr(1.5)", [a](Vec2 u) { return sample_gtr_h(a, 1.5f, u); }, [a](Vec3 h) { return double(pdf_gtr_h(h, a, 1.5f)); }},
        {"gtr(4)", [a](Vec2 u) { return sample_gtr_h(a, 4.0f, u); }, [a](Vec3 h) { return double(pdf_gtr_h(h, a, 4.0f)); }},
    };
    for (const Case& c : cases) {
      const Chi2Result r = chi2_test(
          domain, [&](Pcg32& rng) -> std::optional<Vec3> { return c.sample({rng.next_float(), rng.next_float()}); },
          c.pdf, 1000000, 5, cfg);
      EXPECT_TRUE(r.passed) << c.name << " alpha " << a << ": " << r.message;
      EXPECT_NEAR(r.pdf_integral, 1.0, 1e-3) << c.name << " alpha " << a;
    }
  }
}

TEST(Gtr, GeneralSamplerAgreesWithClosedFormsAtGamma1And2) {
  Pcg32 rng(9);
  for (int i = 0; i < 1000; ++i) {
    const Vec2 u{rng.next_float(), rng.next_float()};
    const float a = 0.01f + 0.98f * rng.next_float();
    const Vec3 g2 = sample_gtr2_h(a, u), g = sample_gtr_h(a, 2.0f, {u.x, 1.0f - u.y});
    EXPECT_NEAR(g2.z, g.z, 1e-4f);
    const Vec3 g1 = sample_gtr1_h(a, u), g1b = sample_gtr_h(a, 1.0f, u);
    EXPECT_NEAR(g1.z, g1b.z, 1e-6f);
  }
}

}  // namespace
}  // namespace facet
