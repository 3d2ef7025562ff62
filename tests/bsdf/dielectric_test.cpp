// Tests of facet/bsdf/dielectric.h: Snell and Fresnel closed forms, the transmission masking
// term, generalised reciprocity, the sampler against its density (χ² on the sphere), and energy:
// a white interface (solid or thin, either side) carries exactly the flux it receives.
#include "facet/bsdf/dielectric.h"

#include <cmath>

#include <gtest/gtest.h>

#include "facet/analysis/chi2.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

Vec3 dir(float mu, float phi = 0.3f) {
  const float s = std::sqrt(std::max(0.0f, 1 - mu * mu));
  return {s * std::cos(phi), s * std::sin(phi), mu};
}

TEST(Dielectric, RefractObeysSnellAndStopsAtTheCriticalAngle) {
  const Vec3 n{0, 0, 1};
  for (float eta : {1.5f, 2.4f, 1 / 1.5f}) {
    for (float mu : {0.1f, 0.5f, 0.95f}) {
      const Vec3 wo = dir(mu);
      Vec3 wt;
      const float sin_o = std::sqrt(1 - mu * mu);
      const bool ok = refract(wo, n, eta, &wt);
      if (sin_o / eta >= 1) {
        EXPECT_FALSE(ok) << "eta " << eta << " mu " << mu;
        EXPECT_FLOAT_EQ(F_dielectric(mu, eta), 1.0f);
        continue;
      }
      ASSERT_TRUE(ok);
      EXPECT_NEAR(std::sqrt(sin2_theta(wt)) * eta, sin_o, 1e-5f);  // n1 sin θ1 = n2 sin θ2
      EXPECT_LT(wt.z, 0);
      EXPECT_NEAR(wt.x / std::sqrt(sin2_theta(wt)), -wo.x / sin_o, 1e-5f);  // the plane of incidence
    }
  }
  // Critical angle of glass seen from inside: sin θc = 1/1.5.
  const float mu_c = std::sqrt(1 - 1 / 2.25f);
  Vec3 wt;
  EXPECT_TRUE(refract(dir(mu_c + 1e-3f), n, 1 / 1.5f, &wt));
  EXPECT_FALSE(refract(dir(mu_c - 1e-3f), n, 1 / 1.5f, &wt));
}

TEST(Dielectric, TransmissionMaskingIsTheBetaFunction) {
  EXPECT_NEAR(G2_transmission(0, 0), 1.0f, 1e-6f);
  EXPECT_NEAR(G2_transmission(1, 1), 1.0f / 6.0f, 1e-6f);  // B(2, 2)
  EXPECT_NEAR(G2_transmission(2.5f, 0), 1 / 3.5f, 1e-6f);  // B(a, 1) = 1/a
  for (double x : {1.0, 1.3, 2.0, 7.5, 40.0, 1e4}) EXPECT_NEAR(log_gamma_ge1(x), std::lgamma(x), 1e-8 * std::max(1.0, x)) << x;
  // Below the height-uncorrelated product and the reflection form 1/(1 + Λo + Λi).
  EXPECT_LT(G2_transmission(0.7f, 0.4f), 1 / (1 + 0.7f + 0.4f));
  EXPECT_FLOAT_EQ(G2_transmission(std::numeric_limits<float>::infinity(), 1), 0.0f);
}

// f(wo, wi)/η_o² = f(wi, wo)/η_i², η the index on each direction's side (+z: 1, −z: η).
TEST(Dielectric, GeneralisedReciprocity) {
  Pcg32 rng(7, 1);
  for (bool thin : {false, true})
    for (float r : {0.1f, 0.4f, 0.9f})
      for (float ior : {1.1f, 1.5f, 2.4f}) {
        const DielectricBsdf d(r, ior, thin, Rgb(0.9f, 0.7f, 0.5f));
        int compared = 0;
        for (int i = 0; i < 400; ++i) {
          const Vec3 wo = square_to_uniform_sphere({rng.next_float(), rng.next_float()});
          const Vec3 wi = square_to_uniform_sphere({rng.next_float(), rng.next_float()});
          const auto index2 = [&](Vec3 w) { return thin || w.z > 0 ? 1.0f : ior * ior; };
          const Rgb a = d.eval(wo, wi) / index2(wo), b = d.eval(wi, wo) / index2(wi);
          for (int c = 0; c < 3; ++c) {
            ASSERT_GE(a[c], 0.0f);
            ASSERT_NEAR(a[c], b[c], 2e-4f * std::max(1.0f, std::abs(b[c]))) << "thin " << thin << " r " << r << " ior " << ior;
          }
          compared += a.g > 0;
        }
        EXPECT_GT(compared, 100);
      }
}

// The flux albedo ∫ f |cos θi| (η_i/η_o)² dωi by the sampler, and independently by uniform sphere
// sampling (rough only: a sharp lobe needs the sampler).
struct Albedo {
  double mean, se;
};
Albedo sampled_albedo(const DielectricBsdf& d, Vec3 wo, int n, uint64_t seed) {
  Pcg32 rng(seed, 3);
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const BrdfSample b = d.sample(wo, {rng.next_float(), rng.next_float()}, rng.next_float());
    const double w = b.valid() ? double(b.weight.g) * d.flux_scale(wo, b.wi) : 0.0;
    s += w, s2 += w * w;
  }
  const double m = s / n;
  return {m, std::sqrt(std::max(0.0, s2 / n - m * m) / n)};
}
Albedo uniform_albedo(const DielectricBsdf& d, Vec3 wo, int n, uint64_t seed) {
  Pcg32 rng(seed, 5);
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 wi = square_to_uniform_sphere({rng.next_float(), rng.next_float()});
    const double w = double(d.eval(wo, wi).g) * std::abs(wi.z) * d.flux_scale(wo, wi) * 4 * kPi;
    s += w, s2 += w * w;
  }
  const double m = s / n;
  return {m, std::sqrt(std::max(0.0, s2 / n - m * m) / n)};
}

TEST(Dielectric, WhiteInterfaceCarriesAllTheFluxItReceives) {
  int cases = 0;
  for (bool thin : {false, true})
    for (float r : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f})
      for (float ior : {1.1f, 1.5f, 2.4f})
        for (bool inside : {false, true})
          for (float mu : {0.08f, 0.5f, 0.95f}) {
            DielectricBsdf d(r, ior, thin, Rgb(1.0f));
            if (inside) d = d.flipped();
            const Vec3 wo = dir(mu);
            const Albedo a = sampled_albedo(d, wo, 40000, 11 + cases);
            // 1% is the bound; the tables' quadrature error is a few 10⁻³.
            EXPECT_NEAR(a.mean, 1.0, 0.01 + 3 * a.se) << "thin " << thin << " r " << r << " ior " << ior << " inside " << inside << " mu " << mu;
            if (r >= 0.5f) {
              const Albedo u = uniform_albedo(d, wo, 200000, 17 + cases);
              EXPECT_NEAR(u.mean, a.mean, 4 * std::hypot(u.se, a.se) + 2e-3) << "uniform estimate, r " << r << " ior " << ior;
            }
            ++cases;
          }
}

// A smooth interface transmits 1 − F(θ) of the flux (Fresnel, exact), reflects F.
TEST(Dielectric, SmoothInterfaceSplitsFluxByFresnel) {
  for (float ior : {1.5f, 2.4f})
    for (bool inside : {false, true})
      for (float mu : {0.2f, 0.6f, 0.9f}) {
        DielectricBsdf d(0.0f, ior, false, Rgb(1.0f));
        if (inside) d = d.flipped();
        const Vec3 wo = dir(mu);
        Pcg32 rng(5, 9);
        double t = 0;
        const int n = 20000;
        for (int i = 0; i < n; ++i) {
          const BrdfSample b = d.sample(wo, {rng.next_float(), rng.next_float()}, rng.next_float());
          if (b.valid() && b.wi.z < 0) t += b.weight.g * d.flux_scale(wo, b.wi);
        }
        const float F = F_dielectric(mu, inside ? 1 / ior : ior);
        EXPECT_NEAR(t / n, 1 - F, 0.01) << "ior " << ior << " inside " << inside << " mu " << mu;
      }
}

TEST(Dielectric, TintColoursTransmissionOnly) {
  const DielectricBsdf d(0.5f, 1.5f, false, Rgb(1.0f, 0.5f, 0.25f));
  const Vec3 wo = dir(0.7f);
  const Rgb r = d.eval(wo, dir(0.6f, 3.0f)), t = d.eval(wo, dir(-0.6f, 3.0f));
  EXPECT_FLOAT_EQ(r.r, r.b);
  EXPECT_NEAR(t.g / t.r, 0.5f, 1e-5f);
  EXPECT_NEAR(t.b / t.r, 0.25f, 1e-5f);
}

TEST(Dielectric, SamplerMatchesItsDensityOverTheSphere) {
  Chi2Config cfg;
  cfg.num_tests = 8;
  int k = 0;
  for (bool thin : {false, true})
    for (float r : {0.35f, 0.8f})
      for (bool inside : {false, true}) {
        DielectricBsdf d(r, 1.5f, thin, Rgb(1.0f));
        if (inside) d = d.flipped();
        const Vec3 wo = dir(0.6f);
        const Chi2Result res = chi2_test(
            {Chi2Param::cos_theta_sphere, std::nullopt},
            [&](Pcg32& rng) -> std::optional<Vec3> {
              const BrdfSample s = d.sample(wo, {rng.next_float(), rng.next_float()}, rng.next_float());
              if (!s.valid()) return std::nullopt;
              return s.wi;
            },
            [&](Vec3 wi) { return double(d.pdf(wo, wi)); }, 400000, 100 + k++, cfg);
        EXPECT_TRUE(res.passed) << "thin " << thin << " r " << r << " inside " << inside << ": " << res.message;
        EXPECT_NEAR(res.pdf_integral + res.failed_fraction, 1.0, 0.01);  // what is not a direction is a failed sample
      }
}

}  // namespace
}  // namespace facet
