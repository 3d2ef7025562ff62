// KHR_materials_sheen's fibre layer (bsdf/sheen.h): the Charlie distribution's normalisation, the
// projected-area table against Monte Carlo over the microfacet normals (an estimate independent of
// the generator's closed-form φ integral), the albedo table against sampling the lobe the library
// evaluates, and the layer's three criteria: f ≥ 0, reciprocity, and no gain over a white base.
#include <gtest/gtest.h>

#include <cstdio>

#include "facet/analysis/checks.h"
#include "facet/bsdf/disney.h"
#include "facet/bsdf/sheen.h"
#include "facet/math/quadrature.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

Vec3 view(float mu) { return {std::sqrt(1 - mu * mu), 0, mu}; }

// ∫ g(w) dω over the hemisphere by stratified uniform sampling (n × n jittered strata).
template <typename G>
double hemisphere_integral(int n, uint64_t seed, const G& g) {
  Pcg32 rng(seed);
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3 w = square_to_uniform_hemisphere({(float(i) + rng.next_float()) / float(n), (float(j) + rng.next_float()) / float(n)});
      sum += g(w);
    }
  return sum / (double(n) * n) * 2 * kPi;
}

TEST(CharlieSheen, DistributionIsNormalised) {
  // ∫ D(m) cosθm dm = (2 + 1/α) ∫ sin^(1/α+1)θ cosθ dθ = 1, here by Gauss–Legendre in cos θ.
  const GaussLegendre q(256);
  for (float rough : {kCharlieRoughnessMin, 0.2f, 0.5f, 1.0f}) {
    const double a = charlie_alpha(rough);
    double sum = 0;
    for (size_t i = 0; i < q.x.size(); ++i) {
      const double c = q.x[i];
      sum += q.w[i] * D_charlie(1 - c * c, a) * c * 2 * M_PI;
    }
    EXPECT_NEAR(sum, 1.0, 2e-3) << rough;
  }
  EXPECT_EQ(charlie_alpha(0.0f), kCharlieRoughnessMin * kCharlieRoughnessMin);  // the spec's default 0
}

TEST(CharlieSheen, ProjectedAreaMatchesMonteCarloOverNormals) {
  // P(μ) = ∫ max(0, w·m) D(m) dm, sampled over m directly; P(1) = 1 exactly (Λ(1) = 0).
  for (float rough : {0.1f, 0.37f, 0.8f}) {
    const float a = charlie_alpha(rough);
    const CharlieSheen s(Rgb(1.0f), rough);
    EXPECT_NEAR(s.projected_area(1.0f), 1.0f, 2e-3f) << rough;
    for (float mu : {0.03f, 0.2f, 0.55f, 0.9f}) {
      const Vec3 w = view(mu);
      const double mc = hemisphere_integral(700, 5, [&](Vec3 m) { return std::max(0.0f, dot(w, m)) * D_charlie(1.0f - m.z * m.z, a); });
      // Interpolation between rows and √μ nodes: well under 1 % here.
      EXPECT_NEAR(s.projected_area(mu), mc, 0.01 * mc) << rough << " " << mu;
    }
  }
}

TEST(CharlieSheen, AlbedoMatchesSamplingTheLobe) {
  // E(μ) off the nodes (roughness between rows, μ between nodes) against ∫ f cos dωi by cosine
  // sampling of the lobe as the library evaluates it.
  for (float rough : {0.08f, 0.33f, 0.71f, 1.0f}) {
    const CharlieSheen s(Rgb(1.0f), rough);
    for (float mu : {0.02f, 0.15f, 0.5f, 0.95f}) {
      const Vec3 wo = view(mu);
      Pcg32 rng(11);
      constexpr int n = 500;
      double sum = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const Vec3 wi = square_to_cosine_hemisphere({(float(i) + rng.next_float()) / n, (float(j) + rng.next_float()) / n});
          if (wi.z > 0) sum += double(s.eval(wo, wi).r) * kPi;
        }
      const double mc = sum / (double(n) * n);
      EXPECT_NEAR(s.albedo(mu), mc, 0.004 + 0.01 * mc) << rough << " " << mu;
      EXPECT_LE(s.albedo(mu), 1.0f);
    }
  }
}

DisneyMaterial white_with_sheen(float rough) {
  DisneyMaterial m;
  m.base_color = Rgb(1.0f);
  m.khr_sheen_color = Rgb(1.0f);
  m.khr_sheen_roughness = rough;
  return m;
}

TEST(CharlieSheen, LayerIsNonNegativeAndReciprocal) {
  Pcg32 rng(3);
  for (int i = 0; i < 20000; ++i) {
    DisneyMaterial m;
    m.roughness = rng.next_float(), m.metallic = rng.next_float(), m.clearcoat = rng.next_float() < 0.3f ? 1.0f : 0.0f;
    m.khr_sheen_color = {rng.next_float(), rng.next_float(), rng.next_float()};
    m.khr_sheen_roughness = rng.next_float();
    const DisneyBrdf b(m);
    const Vec3 wo = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    const Vec3 wi = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    const Rgb f = b.eval(wo, wi), g = b.eval(wi, wo);
    for (int ch = 0; ch < 3; ++ch) {
      ASSERT_GE(f[ch], 0.0f);
      ASSERT_TRUE(std::isfinite(f[ch]));
      ASSERT_NEAR(f[ch], g[ch], 1e-5f * std::max(1.0f, f[ch])) << i;
    }
  }
}

TEST(CharlieSheen, WhiteLayerNeverGainsAndTheUnscaledSumDoes) {
  // A white fibre layer over a white principled base, at every sheen roughness and from grazing to
  // normal views: albedo ≤ 1 (within 3 s.e.), and it loses only what the fibres scatter twice.
  // The same lobe added without albedo scaling gains: the check can fail.
  const int64_t n = 200000;
  for (float rough : {0.0f, 0.3f, 1.0f})
    for (float base_rough : {0.2f, 0.7f}) {
      DisneyMaterial m = white_with_sheen(rough);
      m.roughness = base_rough;
      const DisneyBrdf b(m);
      const BrdfFunctions fn = functions_of(b);
      DisneyMaterial base = m;
      base.khr_sheen_color = Rgb(0.0f);
      const DisneyBrdf under(base);
      const CharlieSheen& s = b.khr_sheen();
      BrdfFunctions sum = functions_of(b);
      sum.eval = [&](Vec3 wo, Vec3 wi) { return under.eval(wo, wi) + s.eval(wo, wi); };
      sum.sample = [&](Vec3 wo, Vec2 u, float u_lobe) {
        BrdfSample x = b.sample(wo, u, u_lobe);
        if (x.valid()) x.f = sum.eval(wo, x.wi), x.weight = x.f * (x.wi.z / x.pdf);
        return x;
      };
      for (float mu : {0.05f, 0.3f, 1.0f}) {
        const AlbedoEstimate e = directional_albedo(fn, view(mu), n, 17);
        EXPECT_LE(e.mean[0], 1.001 + 3 * e.std_error[0]) << rough << " " << base_rough << " " << mu;
        EXPECT_GT(e.mean[0], 0.85) << rough << " " << base_rough << " " << mu;
        std::printf("sheen r %g base r %g mu %g: %.4f +- %.4f\n", rough, base_rough, mu, e.mean[0], e.std_error[0]);
        if (mu == 0.05f) {
          const AlbedoEstimate naive = directional_albedo(sum, view(mu), n, 17);
          EXPECT_GT(naive.mean[0], 1.02 + 3 * naive.std_error[0]) << rough << " " << base_rough;
        }
      }
    }
}

TEST(CharlieSheen, SamplerMatchesItsDensity) {
  for (float rough : {0.05f, 0.5f}) {
    DisneyMaterial m = white_with_sheen(rough);
    m.base_color = {0.2f, 0.3f, 0.5f}, m.metallic = 0.5f, m.roughness = 0.3f;
    const DisneyBrdf b(m);
    for (float mu : {0.1f, 0.7f}) {
      const Chi2Result r = chi2_brdf(functions_of(b), view(mu), 400000, 9, Chi2Config{});
      EXPECT_TRUE(r.passed) << rough << " " << mu << ": " << r.message;
      EXPECT_NEAR(r.pdf_integral + r.failed_fraction, 1.0, 5e-3) << rough << " " << mu;
    }
  }
}

TEST(CharlieSheen, InactiveWithoutColour) {
  DisneyMaterial m;
  m.khr_sheen_roughness = 0.5f;
  const DisneyBrdf with(m), without(DisneyMaterial{});
  EXPECT_FALSE(with.khr_sheen().active());
  const Vec3 wo = view(0.4f), wi = normalize(Vec3{-0.3f, 0.2f, 0.6f});
  EXPECT_EQ(with.eval(wo, wi).r, without.eval(wo, wi).r);
}

}  // namespace
}  // namespace facet
