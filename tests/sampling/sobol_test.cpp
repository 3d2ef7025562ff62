// The renderer's Owen-scrambled Sobol samples: the byte tables reproduce the second dimension's
// definition, 2^m samples of one dimension pair form a (0, m, 2)-net (one point in every
// elementary interval of area 2^−m), 1D dimensions are stratified, and different pixels and
// dimensions are decorrelated.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "facet/sampling/sobol.h"

namespace facet {
namespace {

TEST(Sobol, TablesMatchTheDefinitionOfTheSecondDimension) {
  for (uint32_t i : {0u, 1u, 2u, 3u, 255u, 256u, 65535u, 123456789u, 0xffffffffu})
    EXPECT_EQ(sobol_detail::sobol_dim1(i), sobol_detail::sobol_dim1_reference(i)) << i;
  // The first points of the (unscrambled) second dimension: 0, 1/2, 3/4, 1/4, 3/8, ...
  EXPECT_EQ(sobol_detail::sobol_dim1(1), 0x80000000u);
  EXPECT_EQ(sobol_detail::sobol_dim1(2), 0xc0000000u);
  EXPECT_EQ(sobol_detail::sobol_dim1(3), 0x40000000u);
}

TEST(Sobol, TheFastFormIsTheDefinition) {
  for (uint32_t key : {3u, 0x12345678u})
    for (uint32_t i : {0u, 1u, 5u, 1000u, 0x7fffffffu}) {
      SobolSampler s(key, i);
      for (uint32_t d = 0; d < 4; ++d) {
        const Vec2 a = s.next_2d(), b = SobolSampler::reference_2d(key, i, d);
        EXPECT_EQ(a.x, b.x);
        EXPECT_EQ(a.y, b.y);
      }
    }
}

TEST(Sobol, EveryDimensionPairIsA02NetAndEvery1DDimensionIsStratified) {
  const int m = 8, n = 1 << m;
  for (uint32_t key : {1u, 77u, 0xdeadbeefu}) {
    std::vector<std::vector<Vec2>> pairs(3);
    std::vector<std::vector<float>> singles(2);
    for (int i = 0; i < n; ++i) {
      SobolSampler s(key, uint32_t(i));
      pairs[0].push_back(s.next_2d());
      singles[0].push_back(s.next_1d());
      pairs[1].push_back(s.next_2d());
      singles[1].push_back(s.next_1d());
      pairs[2].push_back(s.next_2d());
    }
    for (const auto& pts : pairs) {
      for (int k = 0; k <= m; ++k) {  // intervals of 2^k × 2^(m−k) cells
        const int nx = 1 << k, ny = 1 << (m - k);
        std::set<int> cells;
        for (const Vec2& p : pts) {
          ASSERT_GE(p.x, 0.0f);
          ASSERT_LT(p.x, 1.0f);
          cells.insert(int(p.y * float(ny)) * nx + int(p.x * float(nx)));
        }
        EXPECT_EQ(cells.size(), size_t(n)) << "key " << key << " split " << k;
      }
    }
    for (const auto& xs : singles) {
      std::set<int> cells;
      for (float x : xs) cells.insert(int(x * float(n)));
      EXPECT_EQ(cells.size(), size_t(n));
    }
  }
}

TEST(Sobol, PixelsAndDimensionsAreDecorrelated) {
  // The same sample index in two pixels, and two pairs of one pixel, give different points; and
  // the correlation between two dimensions over many samples is near zero.
  const int n = 4096;
  double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < n; ++i) {
    SobolSampler a(5, uint32_t(i)), b(6, uint32_t(i));
    const Vec2 pa = a.next_2d(), qa = a.next_2d(), pb = b.next_2d();
    EXPECT_FALSE(pa.x == pb.x && pa.y == pb.y);
    const double x = pa.x, y = qa.x;
    sxy += x * y, sx += x, sy += y, sxx += x * x, syy += y * y;
  }
  const double cov = sxy / n - (sx / n) * (sy / n);
  const double corr = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
  EXPECT_LT(std::abs(corr), 0.05);  // |ρ| of independent uniforms: ~1/√n = 0.016
}

}  // namespace
}  // namespace facet
