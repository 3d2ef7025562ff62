// facet/plot/views.h — the pictures graphics people use to understand a BRDF, as files.
//
// Each view has a *_data function that computes the numbers behind the picture (a Table, which
// `--csv` writes and tests compare with `facet brdf eval`) and a plot_* function that draws them.
//
//   polar    f in the plane of incidence for a fixed wi, lobes of several materials overlaid
//            (the whole circle when one transmits)
//   slice    the θh × θd image for a fixed φd, false colour with a colour bar in f
//   lobe     the 3D lobe f(wo)·wo for a fixed wi, a shaded surface (or wireframe) with axes
//   albedo   directional albedo against θo, with y = 1 marked; for a transmissive material its
//            reflectance and transmittance (flux) beside their sum
//   terms    the seed's terms one by one: D (eq. 3), F (eq. 4), G1 and G (eqs. 5–6), Fd (eqs. 8–9)
//   sphere   a lit sphere per material, side by side, under a light and a uniform environment or
//            an environment map, tone mapped as the renderer's PNGs are
// Angles in options are in degrees; the local frame is the library's (normal +z, tangent +x).
#pragma once

#include <atomic>

#include <string>
#include <utility>
#include <vector>

#include "facet/render/environment_sampler.h"
#include "facet/scene/material_spec.h"
#include "facet/scene/scene.h"

namespace facet::plot {

struct Table {
  std::vector<std::string> columns;  // the first column is "material" when labels are used
  std::vector<std::string> labels;   // one per row, or empty
  std::vector<std::vector<double>> rows;
  std::string to_csv() const;
};

struct Output {
  std::string path;  // .png, .svg or .pdf
  int width = 900, height = 640;
  std::string csv_path;  // optional
};

enum class Channels { luminance, rgb };

struct PolarOptions {
  float theta_i = 45, phi_i = 0;
  bool log = false;
  bool times_cos = false;
  Channels channels = Channels::luminance;
  float step = 0.25f;  // angular resolution of the curve
};
Table polar_data(const std::vector<MaterialSpec>& materials, const PolarOptions& o);
// 90: the upper half of the plane of incidence; 180 when a material transmits (the whole circle).
double polar_span(const std::vector<MaterialSpec>& materials);
void plot_polar(const std::vector<MaterialSpec>& materials, const PolarOptions& o, const Output& out);

struct SliceOptions {
  float phi_d = 90, phi_h = 0;
  bool log = false;
  float exposure = 0, gamma = 2.2f;  // the linear display, as BRDF Explorer's: (f·2^exposure)^(1/gamma)
  int resolution = 180;  // samples per axis (θh and θd each over [0°, 90°])
  int channel = -1;      // -1 luminance, 0/1/2 r/g/b
};
Table slice_data(const MaterialSpec& material, const SliceOptions& o);
// A value's place on the colour scale, 0…1: linear (f·2^exposure)^(1/gamma), or log over the four
// decades below log_top (plot_slice uses the 99th percentile of the values drawn).
double slice_display(double v, const SliceOptions& o, double log_top);
// The slice's title; "grey: below the horizon" only when a pixel is (`grey`).
std::string slice_title(const SliceOptions& o, bool grey, double log_top);
// The colour bar's labels: (f, its place t ∈ [0, 1] on the bar) — on a log scale every decade and
// the top; on the linear one 0 and the round values 1, 2, 5 × 10^k below saturation at least
// `min_gap` of the bar apart. Used by plot_slice and the explorer's bar.
std::vector<std::pair<double, double>> slice_colorbar_ticks(const SliceOptions& o, double log_top, double min_gap);
// The log scale's top: the 99th percentile of the positive finite values (1 when there are none).
double slice_log_top(std::vector<double> values);
void plot_slice(const std::vector<MaterialSpec>& materials, const SliceOptions& o, const Output& out);

struct LobeOptions {
  float theta_i = 45, phi_i = 0;
  float elevation = 25, azimuth = -60;  // camera
  bool times_cos = false;
  bool wireframe = false;
  bool shared_scale = true;  // one scale for every panel (false: each to its own largest value)
  int resolution = 48;  // θ steps; φ uses 2× as many
};
Table lobe_data(const MaterialSpec& material, const LobeOptions& o);
void plot_lobe(const std::vector<MaterialSpec>& materials, const LobeOptions& o, const Output& out);

struct AlbedoOptions {
  bool white = false;  // replace each baseColor by white (the furnace picture)
  Channels channels = Channels::luminance;
  int samples = 20000;  // per angle
  float step = 2.0f;    // θo step in degrees
  uint64_t seed = 1;
};
Table albedo_data(const std::vector<MaterialSpec>& materials, const AlbedoOptions& o);
void plot_albedo(const std::vector<MaterialSpec>& materials, const AlbedoOptions& o, const Output& out);

struct TermsOptions {
  float roughness = 0.5f;
  float f0 = 0.04f;
  float theta_v = 45;  // the fixed direction of the G and Fd panels
  float clearcoat_gloss = 1.0f;
};
Table terms_data(const TermsOptions& o);
void plot_terms(const TermsOptions& o, const Output& out);

struct SphereOptions {
  float light_theta = 45, light_phi = 135;  // directional light, in the sphere's view frame
  float light_intensity = 3.0f;             // irradiance at normal incidence
  float ambient = 0.15f;                    // radiance of a uniform environment
  // An environment map instead of the uniform ambient (not owned), in the renderer's world frame
  // with the viewer on +z: x right, y up, as the default camera sees it.
  const Environment* environment = nullptr;
  int ambient_samples = 16;                 // per rendered pixel (2 × 2 per drawn pixel), stratified;
                                            // with a map, each is a BRDF and a map sample (MIS)
  float exposure = 0.0f;                    // stops
  int resolution = 0;                       // rendered pixels per sphere; 0: twice the drawn size
  int passes = 1;                           // sample sets of ambient_samples each, averaged: pass k is the
                                            // explorer's k-th progressive pass (SphereTracer::pixel)
  int threads = 0;                          // rows in parallel (0: all cores); the image does not depend on it
  std::atomic<int64_t>* progress = nullptr; // advanced by 1000 per material drawn
};
Table sphere_data(const MaterialSpec& material, const SphereOptions& o, int resolution);

// The sphere's estimator one pixel and one pass at a time: sphere_data averages its passes, and
// the explorer's Web Worker (web/) adds one pass after another to a running mean, so that the
// browser's picture after k passes is the native one with passes = k (the same arithmetic on the
// same random numbers; only the last bits of libm's transcendentals differ between the builds).
struct SpherePixel {
  Vec3 wo, wl;  // the view and the light in the local frame
  Rgb f;        // f(wo, wl)
  Rgb L;        // the radiance estimate of this pass
};
class SphereTracer {
 public:
  // `o.environment`, when set, must outlive the tracer.
  SphereTracer(const MaterialSpec& material, const SphereOptions& o, int resolution);
  int resolution() const { return res_; }
  // False where pixel (px, py) (row 0 at the top) is off the sphere. Pass k's random numbers are
  // seeded by the pixel and k alone: any order of pixels and passes gives the same picture.
  bool pixel(int px, int py, int pass, SpherePixel* out) const;
  // Whether pixel (px, py) of a resolution² picture is on the sphere (pixel() computes it there).
  static bool on_sphere(int px, int py, int resolution);

 private:
  AnyBrdf brdf_;
  SphereOptions o_;
  Vec3 light_;
  int strata_ = 1, res_ = 0;
  EnvironmentSampler env_sampler_;
};
void plot_sphere(const std::vector<MaterialSpec>& materials, const SphereOptions& o, const Output& out);
// The picture's size when none is asked for: up to four spheres a row, each drawn 440 pixels
// across for one material, 380 for two, 300 for more (a material ball to look at, not a thumbnail),
// under the title and above its name.
std::pair<int, int> sphere_default_size(size_t materials);

}  // namespace facet::plot
