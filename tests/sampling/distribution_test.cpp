// Piecewise-constant distributions: sampled frequencies match the stated probabilities (a χ²
// statistic, fixed seed), densities integrate to one, zero-weight bins are never drawn.
#include <gtest/gtest.h>

#include <algorithm>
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

// The guide table changes the search, not the inversion: every u gives the bin a binary search of
// the CDF gives (an independent CDF here, std::upper_bound), on spiky, sparse and tiny
// distributions, at random u, at the CDF's own values and at the ends of [0, 1).
TEST(Distribution1D, GuidedSearchIsTheBinarySearch) {
  Pcg32 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const size_t n = trial < 3 ? size_t(trial + 1) : size_t(1 + rng.next_u32() % (trial % 2 ? 5000u : 64u));
    std::vector<float> w(n);
    for (float& x : w) {
      const float r = rng.next_float();
      x = r < 0.3f ? 0.0f : r < 0.35f ? 1e4f * r : r;  // zeros, spikes (a sun), the rest
    }
    if (std::all_of(w.begin(), w.end(), [](float x) { return x == 0; })) w[0] = 1;
    const Distribution1D d(w);
    std::vector<double> cdf(n + 1, 0.0);
    for (size_t i = 0; i < n; ++i) cdf[i + 1] = cdf[i] + double(w[i]);
    for (double& c : cdf) c /= cdf.back();
    auto reference = [&](float u) {
      size_t i = size_t(std::upper_bound(cdf.begin(), cdf.end(), double(u)) - cdf.begin());
      i = std::clamp<size_t>(i, 1, n) - 1;
      while (i + 1 < n && !(w[i] > 0)) ++i;
      while (i > 0 && !(w[i] > 0)) --i;
      return i;
    };
    std::vector<float> us = {0.0f, 0x1.fffffep-1f, 0.5f};
    for (int k = 0; k < 2000; ++k) us.push_back(rng.next_float());
    for (double c : cdf) us.push_back(std::min(float(c), 0x1.fffffep-1f)), us.push_back(std::nextafter(std::min(float(c), 0x1.fffffep-1f), 0.0f));
    for (float u : us) ASSERT_EQ(d.sample_discrete(u), reference(u)) << "n " << n << " u " << u;
  }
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
