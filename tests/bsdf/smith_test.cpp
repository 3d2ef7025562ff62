// Smith masking: Λ against its closed form, the seed's G1 (eq. 6) against the Λ form, the
// projected-area identity, the visibility forms, and single-scattering energy against the
// reference table in REFERENCES.md.
#include <gtest/gtest.h>

#include "facet/bsdf/gtr.h"
#include "facet/bsdf/smith.h"
#include "facet/bsdf/vndf.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"
#include "support/quadrature.h"

namespace facet {
namespace {

TEST(Smith, LambdaMatchesHeitzClosedForm) {
  // Heitz 2014, eq. 72: Λ = (−1 + √(1 + 1/a²))/2 with a = 1/(α tanθ).
  for (double alpha : {0.01, 0.2, 0.6, 1.0}) {
    for (double theta : {0.0, 0.1, 0.7, 1.2, 1.55}) {
      const Vec3 w = test::direction(theta, 0.3);
      const double expected = theta == 0 ? 0.0 : (-1.0 + std::sqrt(1.0 + sqr(alpha * std::tan(theta)))) / 2.0;
      EXPECT_NEAR(lambda_ggx(w, float(alpha), float(alpha)), expected, 1e-5 * (1 + expected));
    }
  }
  EXPECT_TRUE(std::isinf(lambda_ggx({1, 0, 0}, 0.5f, 0.5f)));
  EXPECT_EQ(G1_ggx({1, 0, 0}, 0.5f, 0.5f), 0.0f);
}

TEST(Smith, SeedG1EqualsTheLambdaForm) {
  // Seed eq. (6) is Walter's tan form; where s·h > 0 it is 1/(1 + Λ) (Heitz 2014, §5.1).
  Pcg32 rng(4);
  for (int i = 0; i < 100000; ++i) {
    const Vec3 s = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    const Vec3 h = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
    const float a = 0.001f + rng.next_float();
    const float walter = G1_walter(s, h, a);
    if (dot(s, h) > 0) {
      ASSERT_NEAR(walter, G1_ggx(s, a, a), 2e-6f);
    } else {
      ASSERT_EQ(walter, 0.0f);  // the χ⁺ factor: back-facing microfacets are never visible
    }
  }
}

TEST(Smith, AnisotropicReducesToIsotropicAndRotates) {
  const Vec3 w = normalize(Vec3{0.3f, 0.5f, 0.4f});
  EXPECT_FLOAT_EQ(lambda_ggx(w, 0.4f, 0.4f), lambda_ggx({std::hypot(w.x, w.y), 0, w.z}, 0.4f, 0.4f));
  // Swapping the axes and the roughnesses together changes nothing.
  EXPECT_FLOAT_EQ(lambda_ggx(w, 0.2f, 0.7f), lambda_ggx({w.y, w.x, w.z}, 0.7f, 0.2f));
}

TEST(Smith, ProjectedAreaIdentity) {
  // ∫ G1(wo, m) max(0, wo·m) D(m) dm = cos θo (Heitz 2014, eq. 7).
  const std::pair<float, float> alphas[] = {{0.01f, 0.01f}, {0.1f, 0.1f}, {0.5f, 0.5f}, {1.0f, 1.0f},
                                            {0.05f, 0.4f}, {0.8f, 0.2f}};
  for (const auto& [x, y] : alphas) {
    const float ax = x, ay = y;  // clang 14 cannot capture structured bindings
    for (double theta_o : {0.0, 0.5, 1.0, 1.4, 1.55}) {
      const Vec3 wo = test::direction(theta_o, 0.9);
      const double g1 = G1_ggx(wo, ax, ay);
      const double i = test::integrate_hemisphere(
          [&](Vec3 m) { return g1 * std::max(0.0f, dot(wo, m)) * D_gtr2_aniso(m, ax, ay); }, 3000, 512);
      EXPECT_NEAR(i, wo.z, 1e-3) << ax << "," << ay << " theta_o " << theta_o;
    }
  }
}

TEST(Smith, VisibilityFormsEqualGOverFourCosines) {
  Pcg32 rng(5);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 wo = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    const Vec3 wi = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    if (wo.z < 1e-3f || wi.z < 1e-3f) continue;
    const float ax = 0.001f + rng.next_float(), ay = 0.001f + rng.next_float();
    const float denom = 4.0f * wo.z * wi.z;
    ASSERT_NEAR(V_separable(wo, wi, ax, ay) * denom / G2_separable(wo, wi, ax, ay), 1.0f, 1e-4f);
    ASSERT_NEAR(V_correlated(wo, wi, ax, ay) * denom / G2_correlated(wo, wi, ax, ay), 1.0f, 1e-4f);
    // Height correlation never masks more than independent masking would: G2c ≥ G1·G1.
    ASSERT_GE(G2_correlated(wo, wi, ax, ay), G2_separable(wo, wi, ax, ay) * (1 - 1e-6f));
  }
  // Both stay finite at grazing angles, where G → 0 and cos → 0.
  EXPECT_TRUE(std::isfinite(V_separable({1, 0, 0}, {0, 0, 1}, 0.5f, 0.5f)));
  EXPECT_TRUE(std::isfinite(V_correlated({1, 0, 1e-30f}, {0, 0, 1}, 0.5f, 0.5f)));
}

// Single-scattering GGX with F = 1: E(μ) = ∫ D G / (4 μ cosθi) cosθi dωi, by quadrature over h.
double energy(float alpha, double mu, bool correlated) {
  const Vec3 wo = test::direction(std::acos(mu), 0.0);
  return test::integrate_hemisphere(
      [&](Vec3 h) {
        const float wo_h = dot(wo, h);
        if (wo_h <= 0) return 0.0;
        const Vec3 wi = reflect(wo, h);
        if (wi.z <= 0) return 0.0;
        const double v = correlated ? V_correlated(wo, wi, alpha, alpha) : V_separable(wo, wi, alpha, alpha);
        // f cosθi dωi with dωi = 4 (wo·h) dωh
        return double(D_gtr2(h, alpha)) * v * wi.z * 4.0 * wo_h;
      },
      600, 256);
}

double energy_avg(float alpha, bool correlated) {
  return 2.0 * test::simpson([&](double mu) { return mu == 0 ? 0.0 : energy(alpha, mu, correlated) * mu; }, 0.0, 1.0, 32);
}

TEST(Smith, SingleScatteringEnergyMatchesTheReferenceTable) {
  // REFERENCES.md, "Energy": roughness, E_avg separable, E(μ=1) separable, E_avg height-correlated.
  const double table[][4] = {{0.25, 0.98703, 0.99562, 0.98722},
                             {0.50, 0.87936, 0.91593, 0.88223},
                             {0.75, 0.64276, 0.62700, 0.65621},
                             {1.00, 0.37664, 0.30825, 0.40914}};
  for (const auto& row : table) {
    const float alpha = float(row[0] * row[0]);
    EXPECT_NEAR(energy_avg(alpha, false), row[1], 2e-3) << "roughness " << row[0];
    EXPECT_NEAR(energy_avg(alpha, true), row[3], 2e-3) << "roughness " << row[0];
    if (row[0] < 1.0) {
      EXPECT_NEAR(energy(alpha, 1.0, false), row[2], 2e-3) << "roughness " << row[0];
    }
  }
  // At α = 1 and normal incidence the integral has the closed form 1 − ln 2 (REFERENCES.md).
  EXPECT_NEAR(energy(1.0f, 1.0, false), 1.0 - std::log(2.0), 1e-3);
}

}  // namespace
}  // namespace facet
