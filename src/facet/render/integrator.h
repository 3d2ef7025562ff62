// facet/render/integrator.h — unidirectional path tracing of the rendering equation (seed eq. 1)
// with next-event estimation of every light (environment, emissive triangles, point, spot and
// directional lights) — through smooth glass spheres too, by manifold next-event estimation
// (mnee.h) —, multiple importance sampling (power heuristic) between light and BRDF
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
#include <functional>
#include <memory>
#include <optional>
#include <string>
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
// Shadow caustics (render/mnee.h): which lights are joined to surfaces through smooth glass
// spheres by manifold next-event estimation. delta: point, spot and directional lights, which no
// BSDF-sampled path reaches (without it their caustics are rare enormous samples); all (the
// default): area lights too, weighted against their BSDF-sampled caustic paths by MIS; off: none.
enum class ShadowCaustics { off, delta, all };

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
  // Needs light sampling (mis or light); docs/renderer.md measures where `all` wins.
  ShadowCaustics shadow_caustics = ShadowCaustics::all;
  const std::atomic<bool>* cancel = nullptr;   // set it to stop after the current pass
  double time_limit_s = 0;  // > 0: stop after the pass that ends past this many seconds (a budget)
  std::atomic<int64_t>* progress = nullptr;    // camera samples done, for progress displays
};

// "off", "delta", "all", and back (nullopt for any other name).
const char* shadow_caustics_name(ShadowCaustics s);
std::optional<ShadowCaustics> shadow_caustics_from_name(const std::string& name);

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

// ---- the pieces render() is made of, for renders that stop and resume or span processes --------
//
// A unit of work: rows [y0, y1), samples [s0, s1) of every pixel in them. Its result depends on
// nothing else (a pixel's samples are keyed by the pixel and the sample index), so units rendered
// anywhere — other threads, other processes, another run — add up to the same image, provided
// the film adds each pixel's passes in order (Film::add, as render() does).
struct RenderUnit {
  int y0 = 0, y1 = 0, s0 = 0, s1 = 0;
};

inline constexpr size_t kAovChannels = 8;  // albedo 3, normal 3, depth, hits

// The scene made ready to render (materials, BVH, light sampler): the set-up render() does once.
class Renderer {
 public:
  Renderer(const Scene& scene, const RenderSettings& settings);  // keeps a reference to scene
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  const RenderSettings& settings() const;
  int pass_spp() const;  // samples per pixel in one pass: at least 2^18 camera samples a pass
  double setup_seconds() const;
  // One unit, in parallel over 16 × 16 tiles: per pixel of its rows the sum of its samples (3
  // floats, row-major from row y0) and, when `aov` is not null, kAovChannels floats. `cancel`
  // set: tiles not yet begun are skipped and *aborted is set (the unit is then incomplete).
  int64_t render(const RenderUnit& unit, float* beauty, float* aov, const std::atomic<bool>* cancel = nullptr, bool* aborted = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The accumulated passes: per pixel the sum of its samples in double, passes added in order.
struct Film {
  Film() = default;
  Film(int width, int height, bool with_aovs);
  int width = 0, height = 0;
  int spp = 0, passes = 0;    // samples per pixel accumulated, in `passes` passes
  std::vector<double> beauty;  // 3 per pixel
  std::vector<double> aov;     // kAovChannels per pixel; empty without AOVs
  void add(const RenderUnit& unit, const float* beauty_sums, const float* aov_sums);
  Image image() const;  // the mean
  void fill_aovs(RenderAovs* aovs) const;
};

// Passes from film.spp on — a resumed render continues where its film stopped — until the
// settings' spp, time budget or cancel flag; `after_pass` after each complete one (checkpoints).
void render_passes(const Renderer& renderer, Film& film, RenderStats* stats, const std::function<void(const Film&)>& after_pass);

}  // namespace facet
