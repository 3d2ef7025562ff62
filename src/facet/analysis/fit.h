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
// The same error and stages fit a BRDF Explorer `.brdf` file's parameters (fit_brdf_file): its
// float parameters in [MIN, MAX] and its colours' channels in [0, 1] (its bools held), its GLSL
// evaluated on every bin in one batch per residual evaluation (GlslBrdf). And the target need not
// be measured: fit_bins(BatchEval) takes another BRDF's values at the same bin centres — a `.brdf`
// file's GLSL, or a facet material.
//
//   FitOptions                   model, fixed parameters, bins used, starts, iterations
//   fit_bins(measured | f, ...)  the K bins and the target's f at their centres
//   fit_measured(m, opts)        FitResult: the material, the residual, cost, time, starts tried
//   fit_disney(bins, opts)       the same for any target's bins
//   fit_brdf_file(glsl, bins, o) FileFitResult: the file's fitted parameters and the residual
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "facet/bsdf/brdf_file.h"
#include "facet/bsdf/disney.h"
#include "facet/bsdf/merl.h"

namespace facet {

class GlslBrdf;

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
  const std::atomic<bool>* cancel = nullptr;           // polled there: Cancelled (progress.h)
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
  // Free parameters the data do not determine: the residual does not change with them (their
  // Jacobian column below 10⁻³ of the largest), so their values say nothing (a pure metal's
  // sheen, subsurface and specularTint).
  std::vector<MaterialParam> undetermined;
};

// One bin of the error: a direction pair at a MERL bin's centre and the target's f there.
struct FitBin {
  Vec3 wo, wi;
  Rgb f;
};

// `count` bins drawn without replacement (a fixed seed) from every other φd bin of MERL's
// parametrisation: of a measured file, those with data; of any other target, all of them, with
// the target evaluated at their centres (turned about the normal: rotate_about_normal) in one
// batch. Non-finite target values are an InputError; negative ones count as 0.
std::vector<FitBin> fit_bins(const MerlBrdf& measured, int count, uint64_t seed);
std::vector<FitBin> fit_bins(const MerlBrdf::BatchEval& target, int count, uint64_t seed);
// Each bin's pair turned about the normal by its own random angle (a fixed seed). A bin centre's
// half vector lies in the xz-plane, where an anisotropic model's y roughness has no effect; turned,
// the bins see every azimuth. fit_bins(target) does this; for isotropic (measured) data f is
// unchanged, and fitting a .brdf file to it needs it.
void rotate_about_normal(std::vector<FitBin>& bins, uint64_t seed);

FitResult fit_measured(const MerlBrdf& measured, const FitOptions& options);
FitResult fit_disney(const std::vector<FitBin>& bins, const FitOptions& options);

// A `.brdf` file's fit: the same error, survey, refine and polish as the Disney fit (the variable
// of a parameter in [lo, hi] is p = lo + (hi − lo)(1 + sin u)/2 while unbounded). The GL context
// is one per process, so the starts run one after another; each residual evaluation is one batch.
struct FileFitOptions {
  std::vector<std::string> fixed;  // parameter names held at the file's (or the caller's) values
  int bins = 1500;
  int max_iterations = 100;
  int starts = 12;                 // the file's current values, then random ones
  int survey_bins = 300;
  int survey_iterations = 20;
  int refine = 2;
  uint64_t seed = 1;
  std::atomic<int64_t>* progress = nullptr;  // per start surveyed, 4 per start refined
  const std::atomic<bool>* cancel = nullptr; // polled there: Cancelled (progress.h)
};

int64_t fit_work(const FileFitOptions& options);

struct FileFitResult {
  std::vector<BrdfParam> params;  // the file's parameters with the fitted values
  std::vector<std::string> fitted;  // the names of those that were free
  double rms_log_error = 0;         // √(E / (3K))
  double start_rms_log_error = 0;   // at the file's current values, for comparison
  int non_finite = 0;               // bins where the fitted GLSL is not finite (counted as f = 0)
  double seconds = 0;
  int starts = 0;
  int iterations = 0;
  int evaluations = 0;              // GLSL batches run
};

// Fits `model`'s free parameters to the bins; leaves `model` at the fitted values. InputError when
// a fixed name is not a parameter of the file, or when nothing is left to fit.
FileFitResult fit_brdf_file(GlslBrdf& model, const std::vector<FitBin>& bins, const FileFitOptions& options);

}  // namespace facet
