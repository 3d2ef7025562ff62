// facet/render/integrator.h — unidirectional path tracing of the rendering equation (seed eq. 1)
// with next-event estimation of every light (environment, emissive triangles, point, spot and
// directional lights), multiple importance sampling (power heuristic) between light and BRDF
// sampling, Russian roulette after a few bounces, and no clamping.
//
//   RenderSettings     size, samples per pixel, depth, seed, threads, model override, pixel
//                      filter, light strategy, environment sampling, cancel flag, progress counter
//   render(scene, s)   the image (linear radiance) and statistics
//
// Samples: sample i of pixel (x, y) takes its random numbers from Owen-scrambled Sobol points
// (sampling/sobol.h) keyed by (seed, y·width + x) and indexed by i, one dimension per decision:
// pixel position, then per bounce the light choice, the light point, the BRDF lobe, direction and
// Russian roulette. Stratification lowers the error at equal samples well below independent
// random numbers. Determinism: every pixel sums its samples in order i = 0, 1, ... The image is bit-identical for any
// thread count. Rendering proceeds in passes of whole samples per pixel; a cancelled render stops
// at the end of the last complete pass and reports it in RenderStats::spp.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "facet/bsdf/disney.h"
#include "facet/image/image.h"
#include "facet/scene/scene.h"

namespace facet {

enum class PixelFilter { box, gaussian };
// mis: light and BRDF sampling combined with the power heuristic (the default); light: next-event
// estimation only (BRDF-sampled rays that hit a light count nothing); brdf: BRDF sampling only
// (delta lights then contribute nothing). All three converge to the same image.
enum class LightStrategy { mis, light, brdf };

struct RenderSettings {
  int width = 800, height = 450;
  int spp = 64;
  int max_depth = 16;
  int rr_depth = 8;  // Russian roulette from this bounce on
  uint64_t seed = 1;
  int threads = 0;   // 0: all cores
  std::optional<Model> model;  // overrides every Disney material's model
  PixelFilter filter = PixelFilter::box;
  // Gaussian: σ = 0.5 px, truncated at 1.5 px, sampled exactly (filter importance sampling).
  LightStrategy strategy = LightStrategy::mis;
  bool env_importance = true;  // false: uniform directions for the environment
  // Reference images of rough glass: every transmissive material (each must be clear solid glass,
  // specTrans 1) is sampled by the microfacet random walk (bsdf/random_walk.h) instead of the
  // energy-compensated model; needs strategy brdf (the walk is sample-only).
  bool glass_walk = false;
  const std::atomic<bool>* cancel = nullptr;   // set it to stop after the current pass
  double time_limit_s = 0;  // > 0: stop after the pass that ends past this many seconds (a budget)
  std::atomic<int64_t>* progress = nullptr;    // camera samples done, for progress displays
};

struct RenderStats {
  double seconds = 0;
  int spp = 0;                 // samples per pixel actually rendered
  int64_t camera_samples = 0;
  int64_t rays = 0;            // intersection and shadow rays
  bool cancelled = false;      // stopped by `cancel` before spp
  bool time_limited = false;   // stopped by time_limit_s before spp
  int passes = 0;
  double setup_seconds = 0;    // the acceleration structure and the light sampler, before pass 1
};

// Film memory: the bytes render() holds per pixel (accumulator, pass buffer, output).
inline constexpr double kFilmBytesPerPixel = 3 * sizeof(double) + 3 * sizeof(float) + sizeof(Rgb);
// ... and with AOVs: 8 accumulators and 8 pass values, then albedo, normal and depth.
inline constexpr double kAovBytesPerPixel = 8 * sizeof(double) + 8 * sizeof(float) + 2 * sizeof(Rgb) + sizeof(float);

// The camera rays' first hits, per pixel, for denoisers: the base colour (albedo), the shading
// normal (world space, unit; 0 where nothing was hit) and the distance (the mean over the samples
// that hit, 0 where none did). Computed when render() is given somewhere to put them.
struct RenderAovs {
  Image albedo, normal;
  std::vector<float> depth;
};

Image render(const Scene& scene, const RenderSettings& settings, RenderStats* stats = nullptr, RenderAovs* aovs = nullptr);

}  // namespace facet
