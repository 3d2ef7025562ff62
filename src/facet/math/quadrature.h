// facet/math/quadrature.h — GaussLegendre(n): the n-point Gauss–Legendre nodes x and weights w on
// [0, 1] (Newton's iteration on the Legendre polynomial), for the build-time energy tables, the
// baked DFG table and the tilted coat's normalisation.
#pragma once

#include <cmath>
#include <vector>

namespace facet {

struct GaussLegendre {
  std::vector<double> x, w;  // on [0, 1]
  explicit GaussLegendre(int n) : x(n), w(n) {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1;
      for (int it = 0; it < 100; ++it) {
        double p1 = 1, p2 = 0;
        for (int j = 0; j < n; ++j) {
          const double p3 = p2;
          p2 = p1;
          p1 = ((2 * j + 1) * z * p2 - j * p3) / (j + 1);
        }
        dp = n * (z * p1 - p2) / (z * z - 1);
        const double z1 = z;
        z = z1 - p1 / dp;
        if (std::abs(z - z1) < 1e-15) break;
      }
      x[i] = 0.5 * (1 - z);
      w[i] = 1.0 / ((1 - z * z) * dp * dp);
    }
  }
};

}  // namespace facet
