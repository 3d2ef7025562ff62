// Piecewise-constant distributions: sampled frequencies match the stated probabilities (a χ²
// statistic, fixed seed), densities integrate to one, zero-weight bins are never drawn.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/sampling/distribution.h"
#include "facet/sampling/pcg32.h"

namespace facet {
namespace {

TEST(Distribution1D, FrequenciesMatchProbabilities) {
  const std::vector<float> w = {1, 0, 3, 0.5f, 0, 2, 7, 0.25f};
  const Distribution1D d(w);
  EXPECT_DOUBLE_EQ(d.total(), 13.75);
  Pcg32 rng(7);
  const int n = 200000;
  std::vector<int> count(w.size(), 0);
  for (int i = 0; i < n; ++i) {
    float r = 0;
    const size_t k = d.sample_discrete(rng.next_float(), &r);
    ASSERT_GE(r, 0.0f);
    ASSERT_LT(r, 1.0f);
    ++count[k];
  }
  double chi2 = 0;
  int dof = -1;
  for (size_t k = 0; k < w.size(); ++k) {
    const double expected = n * d.probability(k);
    if (w[k] == 0) {
      EXPECT_EQ(count[k], 0) << k;
      continue;
    }
    chi2 += (count[k] - expected) * (count[k] - expected) / expected;
    ++dof;
  }
  EXPECT_LT(chi2, 22.5) << "dof " << dof;  // 5 dof: p ≈ 4e-4
}

TEST(Distribution1D, ContinuousDensityMatchesBinProbability) {
  const Distribution1D d({2, 1, 1});
  EXPECT_FLOAT_EQ(d.density(0.1f), 1.5f);  // 2/4 probability over a bin of width 1/3
  EXPECT_FLOAT_EQ(d.density(0.9f), 0.75f);
  size_t bin = 9;
  const float x = d.sample_continuous(0.25f, &bin);  // half of the first bin's CDF interval
  EXPECT_EQ(bin, 0u);
  EXPECT_NEAR(x, 1.0f / 6.0f, 1e-6f);
}

TEST(Distribution1D, AllZeroIsEmpty) {
  const Distribution1D d({0, 0, 0});
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(d.probability(1), 0.0f);
}

TEST(Distribution2D, SampleDensityIsTheStatedDensityAndIntegratesToOne) {
  const int nx = 6, ny = 4;
  std::vector<float> w(nx * ny);
  for (int i = 0; i < nx * ny; ++i) w[size_t(i)] = float((i * 7) % 5);
  const Distribution2D d(w, nx, ny);
  double integral = 0;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) integral += d.density({(float(x) + 0.5f) / float(nx), (float(y) + 0.5f) / float(ny)}) / double(nx * ny);
  EXPECT_NEAR(integral, 1.0, 1e-6);
  Pcg32 rng(3);
  std::vector<int> count(w.size(), 0);
  const int n = 240000;
  for (int i = 0; i < n; ++i) {
    float pdf = 0;
    const Vec2 p = d.sample({rng.next_float(), rng.next_float()}, &pdf);
    ASSERT_NEAR(pdf, d.density(p), 1e-4f * pdf);
    ASSERT_GT(pdf, 0.0f);
    ++count[size_t(int(p.y * ny) * nx + int(p.x * nx))];
  }
  double chi2 = 0;
  for (size_t k = 0; k < w.size(); ++k) {
    const double expected = n * w[k] / 47.0;  // Σw = 47
    if (w[k] == 0) {
      EXPECT_EQ(count[k], 0);
      continue;
    }
    chi2 += (count[k] - expected) * (count[k] - expected) / expected;
  }
  EXPECT_LT(chi2, 50.0);  // 18 dof: p ≈ 7e-5
}

}  // namespace
}  // namespace facet
