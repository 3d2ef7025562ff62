// facet/analysis/fit.h — `facet fit`: the Disney parameters that best reproduce a measured BRDF,
// by nonlinear least squares with Ceres Solver.
//
// The error (docs/measured.md): over K measured bins (a fixed random subset of the valid
// MERL bins; every bin is one (wo, wi) pair at its centre) and the three channels,
//   E = Σ [ log(1 + cosθi · f_model) − log(1 + cosθi · f_measured) ]²
// — cosine-weighted, because that is what a renderer integrates, and compressed by the log so that
// the specular peak (f up to 10³) does not drown the diffuse part (f ≈ 0.1). The residual reported
// is √(E / (3K)), the RMS of the log difference.
//
// The solver (Levenberg–Marquardt, central-difference Jacobians with a relative step of 10⁻³
// because the BRDF is evaluated in float) runs in three stages:
//   survey   `starts` starting points (five structured, the rest random), `survey_iterations`
//            each on the first `survey_bins` bins, each parameter p = (1 + sin u)/2 of an
//            unbounded u — Ceres' bounds would pin a weak parameter on 0 or 1 in the first
//            steps, where it stays while the others compensate;
//   refine   the `refine` best, to convergence on every bin, still unbounded;
//   polish   each of those again with p itself bounded to [0, 1], which converges where the sine
//            mapping is slow (a true value within a few hundredths of a bound).
// The best polished result is kept. `anisotropic` is fixed at 0 (MERL data is isotropic); any
// other parameter may be fixed by name.
//
//   FitOptions              model, fixed parameters, bins used, starts, iterations
//   fit_measured(m, opts)   FitResult: the material, the residual, cost, time, starts tried
#pragma once

#include <atomic>
#include <cstdint>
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
  int max_iterations = 100;                            // per refine and per polish
  int starts = 24;                                     // starting points surveyed
  int survey_bins = 300;                               // bins used by the survey
  int survey_iterations = 25;                          // per surveyed start
  int refine = 3;                                      // the best surveyed starts refined
  uint64_t seed = 1;                                   // which bins, which random starts
  int threads = 0;                                     // 0: all hardware threads
  std::atomic<int64_t>* progress = nullptr;            // advanced per start surveyed and per
                                                       // start refined: to fit_work(options)
};

// The work fit_measured does in `progress` units: the starts, then the refined ones counted 4
// each (a refine and a polish to convergence on every bin cost about four surveys).
int64_t fit_work(const FitOptions& options);

struct FitResult {
  DisneyMaterial material;
  double rms_log_error = 0;  // √(E / (3K))
  double seconds = 0;
  int starts = 0;
  int iterations = 0;        // refine + polish of the best start
};

FitResult fit_measured(const MerlBrdf& measured, const FitOptions& options);

}  // namespace facet
