// facet/analysis/fit.h — `facet fit`: the Disney parameters that best reproduce a measured BRDF,
// by nonlinear least squares with Ceres Solver.
//
// The error (docs/measured.md): over K measured bins (a fixed, stratified subset of the valid
// MERL bins; every bin is one (wo, wi) pair at its centre) and the three channels,
//   E = Σ [ log(1 + cosθi · f_model) − log(1 + cosθi · f_measured) ]²
// — cosine-weighted, because that is what a renderer integrates, and compressed by the log so that
// the specular peak (f up to 10³) does not drown the diffuse part (f ≈ 0.1). The residual reported
// is √(E / (3K)), the RMS of the log difference.
//
// Parameters live in [0, 1] (Ceres bounds); `anisotropic` is fixed at 0 (MERL data is
// isotropic); any other may be fixed by name. Several starting points (dielectric and metal, smooth
// and rough) are solved and the best is kept.
//
//   FitOptions              model, fixed parameters, bins used, starts, iterations
//   fit_measured(m, opts)   FitResult: the material, the residual, cost, time, starts tried
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "facet/bsdf/disney.h"
#include "facet/bsdf/merl.h"

namespace facet {

struct FitOptions {
  BrdfOptions options;                                 // the model to fit
  std::vector<std::pair<MaterialParam, float>> fixed;  // held at these values
  int bins = 6000;                                     // measured bins in the error
  int max_iterations = 100;
  uint64_t seed = 1;                                   // which bins
};

struct FitResult {
  DisneyMaterial material;
  double rms_log_error = 0;  // √(E / (3K))
  double seconds = 0;
  int starts = 0;
  int iterations = 0;        // of the best start
};

FitResult fit_measured(const MerlBrdf& measured, const FitOptions& options);

}  // namespace facet
