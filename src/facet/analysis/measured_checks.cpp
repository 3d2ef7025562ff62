// facet/analysis/measured_checks.cpp — see measured_checks.h.
#include "facet/analysis/measured_checks.h"

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "facet/analysis/checks.h"
#include "facet/math/numeric.h"

namespace facet {

Chi2Result chi2_measured(const MerlBrdf& m, Vec3 wo, int64_t samples, uint64_t seed, const Chi2Config& config) {
  constexpr int ny = MerlBrdf::kSampleTheta, nx = MerlBrdf::kSamplePhi;
  const double c = m.cosine_fraction(wo);
  // wo in its own frame (φo = 0), where the cells are defined.
  const float st = std::sqrt(std::max(0.0f, 1 - wo.z * wo.z));
  const Vec3 wl{st, 0, wo.z};
  std::vector<double> expected(size_t(ny) * nx, 0.0);
  double total = 0;
  for (int y = 0; y < ny; ++y) {
    const double omega = MerlBrdf::cell_solid_angle(y);
    for (int x = 0; x < nx; ++x) {
      // Over the cell, uniform in solid angle of h: the valid fraction (wo·h > 0, wi above the
      // horizon) and the mean of the cosine branch's density in h, cos θi/π · 4 wo·h; 16 × 16
      // midpoints, 96 × 96 in a cell the horizon cuts (where a BRDF that stays large at grazing
      // angles, like a Fresnel term alone, would otherwise show the quadrature's error).
      double valid = 0, cosine = 0;
      for (int k : {16, 96}) {
        valid = 0, cosine = 0;
        for (int a = 0; a < k; ++a)
          for (int b = 0; b < k; ++b) {
            const Vec3 h = MerlBrdf::cell_half_vector(y, x, (a + 0.5) / k, (b + 0.5) / k);
            const float oh = dot(wl, h);
            const Vec3 wi = h * (2 * oh) - wl;
            if (!(oh > 0) || !(wi.z > 0)) continue;
            valid += 1;
            cosine += wi.z * kInvPi * 4 * oh;
          }
        valid /= k * k, cosine /= k * k;
        if (valid == 0 || valid == 1) break;
      }
      const double e = (1 - c) * m.tabulated_cell_probability(wo, y, x) * valid + c * cosine * omega;
      expected[size_t(y) * nx + size_t(x)] = e;
      total += e;
    }
  }
  std::vector<double> observed(expected.size(), 0.0);
  Pcg32 rng(seed, 0x6d657266ULL);
  int64_t failed = 0;
  for (int64_t i = 0; i < samples; ++i) {
    const BrdfSample s = m.sample(wo, {rng.next_float(), rng.next_float()}, rng.next_float());
    int y = 0, x = 0;
    if (!s.valid() || !MerlBrdf::sampling_cell(wo, s.wi, &y, &x)) {
      ++failed;
      continue;
    }
    observed[size_t(y) * nx + size_t(x)] += 1;
  }
  Chi2Result r;
  r.pdf_integral = total;
  r.failed_fraction = double(failed) / double(samples);
  // Cells, pooled below min_expected, plus one cell for the failed samples.
  double chi2 = 0, pool_e = 0, pool_o = 0;
  int cells = 0;
  const double n = double(samples);
  for (size_t i = 0; i < expected.size(); ++i) {
    const double e = expected[i] * n;
    if (e < config.min_expected) {
      pool_e += e, pool_o += observed[i];
      if (e == 0 && observed[i] > 0) {
        r.message = fmt::format("{} samples in a cell the density gives no probability", observed[i]);
        return r;
      }
      continue;
    }
    chi2 += (observed[i] - e) * (observed[i] - e) / e;
    ++cells;
  }
  const double fail_e = std::max(0.0, 1 - total) * n;
  pool_e += fail_e, pool_o += double(failed);
  if (pool_e >= config.min_expected) {
    chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
    ++cells;
  }
  r.statistic = chi2;
  r.dof = std::max(1, cells - 1);
  r.p_value = gamma_q(0.5 * r.dof, 0.5 * chi2);
  r.threshold = chi2_sidak_threshold(config.significance, config.num_tests);
  r.passed = r.p_value >= r.threshold;
  r.message = fmt::format("chi2 = {:.1f}, dof = {}, p = {:.4g} (threshold {:.3g}), native cells", chi2, r.dof, r.p_value, r.threshold);
  return r;
}

Chi2Result chi2_rgl(const RglBrdf& b, Vec3 wo, int64_t samples, uint64_t seed, const Chi2Config& config) {
  Chi2Config c = config;
  c.u_cells = 24, c.v_cells = 48;
  const AnyBrdf any(&b);
  return chi2_brdf_wi(functions_of(any), wo, samples, seed, c);
}

}  // namespace facet
