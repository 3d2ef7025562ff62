// facet/analysis/checks.h — the physical-plausibility checks of one BRDF, on any BRDF given as
// three functions, so that the checks themselves can be tested on BRDFs that are known to be
// wrong. `facet verify` runs them over a sweep of materials (verify.h).
//
//   BrdfFunctions                eval / sample / pdf, as DisneyBrdf has them
//   functions_of(brdf)           wraps an AnyBrdf (bsdf.h): Disney, Lambert, measured or a `.brdf`
//                                file (whose eval_batch is its GLSL: the checks see the exact
//                                function, its sampler is the table's)
//   check_pairs(...)             positivity and Helmholtz reciprocity over random direction pairs
//                                (for a BSDF: over the sphere, the generalised reciprocity)
//   directional_albedo(...)      E(wo) = ∫ f(wo, wi) cosθi dωi, estimated with the BRDF's own
//                                importance sampling mixed with cosine sampling (defensive),
//                                with its standard error
//   chi2_brdf(...)               χ² of sample() against pdf() for one wo, in the half-vector
//                                domain (chi2.h), for a BSDF over the sphere; also yields
//                                ∫pdf + P(failed sample); chi2_brdf_wi in cells uniform in cos θi
#pragma once

#include <atomic>

#include <cstdint>
#include <functional>
#include <span>

#include "facet/analysis/chi2.h"
#include "facet/bsdf/bsdf.h"

namespace facet {

struct BrdfFunctions {
  std::function<Rgb(Vec3, Vec3)> eval;
  std::function<BrdfSample(Vec3, Vec2, float)> sample;
  std::function<float(Vec3, Vec3)> pdf;
  // A BSDF that transmits: directions over the whole sphere, and (η_i/η_o)², which turns f into
  // the flux a pair carries — the generalised reciprocity f(wo, wi)·(η_i/η_o)² = f(wi, wo) and
  // the albedo ∫ f |cos θi| (η_i/η_o)² dωi use it (dielectric.h). Null: a BRDF, the hemisphere.
  std::function<float(Vec3, Vec3)> flux_scale = nullptr;
  // Optional: f for many pairs at once (a `.brdf` file's GLSL, one dispatch per batch). When set,
  // check_pairs and directional_albedo draw the same directions and samples as without it, then
  // evaluate f through it — the exact function, not eval's table — in one batch.
  std::function<void(std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f)> eval_batch = nullptr;
  float eta = 1;      // the index below relative to above (wo's side), for χ²'s refraction cells
  bool thin = false;  // a sheet: its transmission mirrors its reflection
  bool sphere() const { return bool(flux_scale); }
};

// The functions refer to `brdf`, which must outlive them.
BrdfFunctions functions_of(const AnyBrdf& brdf);
BrdfFunctions functions_of(const DisneyBrdf& brdf);

struct PairCheck {
  int64_t pairs = 0;
  int64_t negative = 0;    // f < 0 in some channel
  int64_t non_finite = 0;  // f NaN or infinite
  double worst_reciprocity = 0;  // max over pairs and channels of |f(wo,wi) − f(wi,wo)| / max|f|
  Vec3 worst_wo, worst_wi;
  // The typical figure: the median over the pairs with both directions above 10° elevation (of
  // the same error, worst channel): what a measurement's noise gives, where the worst pair is
  // always one that grazes.
  double median_reciprocity = 0;
};

// Directions: cosθ uniform on the upper hemisphere, plus a share at grazing angles
// (cosθ < 0.01) and at exact normal incidence, where formulas tend to break.
PairCheck check_pairs(const BrdfFunctions& brdf, int64_t pairs, uint64_t seed);

struct AlbedoEstimate {
  Rgb mean;                // per channel
  Rgb std_error;           // per channel, of the mean
  double failed_fraction;  // samples that returned no direction
  bool finite = true;      // every sample weight was finite
};

// `cancel`: polled every 4096 samples (Cancelled, progress.h).
AlbedoEstimate directional_albedo(const BrdfFunctions& brdf, Vec3 wo, int64_t samples, uint64_t seed,
                                  const std::atomic<bool>* cancel = nullptr);

Chi2Result chi2_brdf(const BrdfFunctions& brdf, Vec3 wo, int64_t samples, uint64_t seed,
                     const Chi2Config& config);
// The same for a BRDF in cells uniform in cos θi and φi (not in the half vector): they resolve a
// lobe along the horizon, and one whose pdf has kinks at a table's nodes, that half-vector cells
// do not.
Chi2Result chi2_brdf_wi(const BrdfFunctions& brdf, Vec3 wo, int64_t samples, uint64_t seed, const Chi2Config& config);

}  // namespace facet
