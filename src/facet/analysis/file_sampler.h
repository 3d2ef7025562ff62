// facet/analysis/file_sampler.h — the check of a `.brdf` file's own importance sampler (its isFunc
// section): is the estimator a renderer builds from it unbiased?
//
// A renderer uses a sampler through one estimator, f cosθi / pdf at the sampled wi. That estimator
// is unbiased for ∫ g f cosθi dωi, for every g, exactly when the pdf it claims is the density of
// its samples wherever f > 0 — a pdf off by a factor somewhere, a region the sampler never reaches
// while f is not 0 there, or a mixture whose lobe weights are not in its pdf all bias it. So, at
// each view, the hemisphere is cut into equal-solid-angle cells (8 bands of cosθi × 16 of φi) and
// in each cell, and over the whole hemisphere, two independent estimates of ∫_cell f cosθi dωi
// are compared: the file's sampler's (f and pdf from its GLSL, `samples` samples) and facet's
// (the file's GLSL f at as many cosine-weighted directions: every direction is reached and the pdf
// is exact — a tabulated sampler's pdf would carry its own small bias into the reference; a sharp
// lobe costs this estimate variance, which its standard error says). Each difference is divided by its standard error; the check fails
// where one exceeds the two-sided normal threshold of a Šidák-corrected α over all the tests.
// A sample with pdf ≤ 0, a non-finite value or wi below the horizon counts 0, as a renderer
// absorbs it; their fraction is reported.
//
//   check_file_sampler(file, samples, seed)   FileSamplerCheck at cosθo ∈ {1, 0.5, 0.2}, φo = 30°
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facet/math/vec.h"

namespace facet {

class FileBrdf;

struct FileSamplerCheck {
  bool passed = true;
  int tests = 0;            // cells × views, and one whole-hemisphere test per view
  double threshold = 0;     // |z| above this fails (Šidák-corrected α = 0.01)
  double worst_z = 0;       // the largest |own − facet| / σ
  std::string worst_where;  // the view and the cell of worst_z
  double own_albedo = 0, own_albedo_se = 0;      // ∫ f cosθi over the hemisphere at the worst view,
  double facet_albedo = 0, facet_albedo_se = 0;  // by each estimate (mean of the channels)
  double invalid_fraction = 0;                   // of the file's samples, over every view
};

FileSamplerCheck check_file_sampler(const FileBrdf& file, int64_t samples, uint64_t seed,
                                    const std::vector<float>& cos_theta = {1.0f, 0.5f, 0.2f}, double significance = 0.01);

}  // namespace facet
