// facet/bsdf/merl.h — measured isotropic BRDFs in the MERL format (Matusik et al. 2003, "A
// Data-Driven Reflectance Model"; ../shared/REFERENCES.md): load, evaluate, importance-sample,
// and write any analytic BRDF in the same layout.
//
// The file: three int32 dimensions (90, 90, 180), then 3 × 1,458,000 float64 values (all red, then
// green, then blue), 34,992,012 bytes. A sample is indexed by the half/difference angles
// (Rusinkiewicz 1998): θh non-linearly (index = ⌊90 √(θh / (π/2))⌋, dense near the specular peak),
// θd and φd linearly, φd folded into [0, π) by reciprocity. Values are scaled by (1/1500,
// 1.15/1500, 1.66/1500); negative values mark samples that were not measured (below the horizon).
//
//   MerlBrdf::load(path)            reads and validates a file (InputError naming it otherwise)
//   MerlBrdf::tabulate(f)           the table of any BRDF f(wo, wi) at the bins' centres
//   save(path)                      writes it (atomically)
//   eval(wo, wi)                    nearest bin (the reference reader) or trilinear
//   sample(wo, u, u_lobe), pdf      tabulated importance sampling: per θo bin (32) a 2D piecewise-
//                                   constant distribution of f·cos over the half vector (θh
//                                   non-linear like MERL's, φh − φo), mixed with 10 % cosine
//                                   sampling so that the density is never 0 where f is not; the
//                                   pdf is that mixture's, exactly
//   bin_centre(ih, id, ip)          the direction pair at a bin's centre (tests, tabulate)
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "facet/bsdf/brdf.h"
#include "facet/math/color.h"
#include "facet/sampling/distribution.h"

namespace facet {

enum class MerlLookup { nearest, trilinear };
// tabulated: the tables below (the default); cosine: cosine-weighted directions only (to measure
// what the tables gain).
enum class MerlSampling { tabulated, cosine };

class MerlBrdf {
 public:
  static constexpr int kThetaH = 90, kThetaD = 90, kPhiD = 180;
  static constexpr size_t kSamples = size_t(kThetaH) * kThetaD * kPhiD;
  static constexpr size_t kFileBytes = 3 * sizeof(int32_t) + 3 * kSamples * sizeof(double);
  static constexpr std::array<double, 3> kScale = {1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0};

  static MerlBrdf load(const std::string& path);
  static MerlBrdf tabulate(const std::function<Rgb(Vec3 wo, Vec3 wi)>& f);
  // The same from a batch evaluator: f(wo, wi, out) fills out[k] = f(wo[k], wi[k]) for all the
  // valid bins' centres at once (a GL dispatch, bsdf/glsl_brdf.h). Negative and non-finite values
  // are stored as 0 (their count in clamped()).
  using BatchEval = std::function<void(std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> out)>;
  static MerlBrdf tabulate_batch(const BatchEval& f);
  size_t clamped() const { return clamped_; }
  void save(const std::string& path) const;

  Rgb eval(Vec3 wo, Vec3 wi) const;
  BrdfSample sample(Vec3 wo, Vec2 u, float u_lobe) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  EvalPdf eval_pdf(Vec3 wo, Vec3 wi) const { return {eval(wo, wi), pdf(wo, wi)}; }

  void set_lookup(MerlLookup l) { lookup_ = l; }
  void set_sampling(MerlSampling s) { sampling_ = s; }
  MerlLookup lookup() const { return lookup_; }
  size_t invalid_samples() const { return invalid_; }
  // The stored (unscaled-back) value of one bin, channel c; negative: not measured.
  double raw(int ih, int id, int ip, int c) const { return values_[size_t(c) * kSamples + index(ih, id, ip)]; }
  static size_t index(int ih, int id, int ip) { return size_t(ip) + size_t(kPhiD) * (size_t(id) + size_t(kThetaD) * size_t(ih)); }
  // wo, wi of the bin's centre, with wi at φ = 0... (both in the upper hemisphere or not: `valid`).
  static bool bin_centre(int ih, int id, int ip, Vec3* wo, Vec3* wi);

  // Builds the sampling tables (load and tabulate do; needed after set_lookup for best results).
  void build_sampler();

  // The sampling grid, for exact tests of the sampler in its own cells: per θo bin, rings of θh
  // (edges (π/2)(y/kSampleTheta)²) × sectors of φh − φo.
  static constexpr int kSampleThetaO = 32, kSampleTheta = 64, kSamplePhi = 128;
  static constexpr float kCosineFraction = 0.1f;
  // The cell (ring y, sector x) of the half vector of (wo, wi); false if wo·h ≤ 0.
  static bool sampling_cell(Vec3 wo, Vec3 wi, int* y, int* x);
  // The probability that the tabulated branch (1 − kCosineFraction of the samples) picks cell
  // (y, x) for this wo; the cell's solid angle in h.
  double tabulated_cell_probability(Vec3 wo, int y, int x) const;
  // The share of cosine-weighted samples for this wo: kCosineFraction, or 1 where the bin's table is
  // empty (f = 0 for that θo) or sampling is cosine only.
  double cosine_fraction(Vec3 wo) const;
  static double cell_solid_angle(int y);
  static Vec3 cell_half_vector(int y, int x, double fy, double fx);  // in wo's frame (φo = 0)

 private:
  MerlBrdf() = default;
  Rgb lookup_nearest(double th, double td, double pd) const;
  Rgb lookup_trilinear(double th, double td, double pd) const;
  Rgb at(size_t i) const {
    return {float(values_[i] * kScale[0]), float(values_[kSamples + i] * kScale[1]), float(values_[2 * kSamples + i] * kScale[2])};
  }
  bool valid(size_t i) const { return values_[i] >= 0 && values_[kSamples + i] >= 0 && values_[2 * kSamples + i] >= 0; }

  std::vector<double> values_;  // 3 × kSamples, as stored in the file (before the channel scale)
  size_t invalid_ = 0;
  size_t clamped_ = 0;
  MerlLookup lookup_ = MerlLookup::nearest;
  MerlSampling sampling_ = MerlSampling::tabulated;
  std::shared_ptr<const std::vector<Distribution2D>> sampler_;
};

}  // namespace facet
