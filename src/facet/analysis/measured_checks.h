// facet/analysis/measured_checks.h — the χ² test of a measured BRDF's tabulated sampler in the
// sampler's own cells. Its density is piecewise constant in the half vector on rings as thin as
// 3.8·10⁻⁴ rad, which the general test's Simpson quadrature (chi2.h) cannot integrate; here the
// expected count of every cell is exact for the tabulated branch and a smooth 16 × 16 quadrature
// for the cosine branch, so the test checks what sample() does against what pdf() claims.
//
//   chi2_measured(m, wo, n, seed, config)   a Chi2Result as chi2_brdf gives, with the integral of
//                                           the claimed density and the failed fraction
//   chi2_rgl(b, wo, n, seed, config)        an RGL file's sampler (bsdf/rgl.h) against its pdf, in
//                                           24 × 48 cells uniform in wi's solid angle
#pragma once

#include "facet/analysis/chi2.h"
#include "facet/bsdf/merl.h"
#include "facet/bsdf/rgl.h"

namespace facet {

Chi2Result chi2_measured(const MerlBrdf& m, Vec3 wo, int64_t samples, uint64_t seed, const Chi2Config& config);
// The cells are in wi, not in the half vector: the paper's parameterisation puts a kink at every
// node of u(wm), which half-vector cells' quadrature misses by up to 45 % of the integral.
Chi2Result chi2_rgl(const RglBrdf& b, Vec3 wo, int64_t samples, uint64_t seed, const Chi2Config& config);

}  // namespace facet
