// facet/analysis/measured_checks.h — the χ² test of a measured BRDF's tabulated sampler in the
// sampler's own cells. Its density is piecewise constant in the half vector on rings as thin as
// 3.8·10⁻⁴ rad, which the general test's Simpson quadrature (chi2.h) cannot integrate; here the
// expected count of every cell is exact for the tabulated branch and a smooth 16 × 16 quadrature
// for the cosine branch, so the test checks what sample() does against what pdf() claims.
//
//   chi2_measured(m, wo, n, seed, config)   a Chi2Result as chi2_brdf gives, with the integral of
//                                           the claimed density and the failed fraction
#pragma once

#include "facet/analysis/chi2.h"
#include "facet/bsdf/merl.h"

namespace facet {

Chi2Result chi2_measured(const MerlBrdf& m, Vec3 wo, int64_t samples, uint64_t seed, const Chi2Config& config);

}  // namespace facet
