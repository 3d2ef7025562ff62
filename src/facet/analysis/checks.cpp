// facet/analysis/checks.cpp — see checks.h.
#include "facet/analysis/checks.h"

#include "facet/progress.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "facet/bsdf/dielectric.h"
#include "facet/sampling/warp.h"

namespace facet {

BrdfFunctions functions_of(const AnyBrdf& brdf) {
  BrdfFunctions f{
      [&brdf](Vec3 wo, Vec3 wi) { return brdf.eval(wo, wi); },
      [&brdf](Vec3 wo, Vec2 u, float ul) { return brdf.sample(wo, u, ul); },
      [&brdf](Vec3 wo, Vec3 wi) { return brdf.pdf(wo, wi); },
      {},
  };
  if (const TransmissiveBsdf* t = brdf.transmissive()) {
    f.flux_scale = [&brdf](Vec3 wo, Vec3 wi) { return brdf.flux_scale(wo, wi); };
    // (η_i/η_o)² of a pair from above to below is the relative index squared.
    f.eta = std::sqrt(brdf.flux_scale({0, 0, 1}, {0, 0, -1}));
    f.thin = t->thin();
  }
  if (const FileBrdf* file = brdf.file())
    f.eval_batch = [file](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> out) { file->eval_exact(wo, wi, out); };
  return f;
}

BrdfFunctions functions_of(const DisneyBrdf& brdf) {
  return {
      [&brdf](Vec3 wo, Vec3 wi) { return brdf.eval(wo, wi); },
      [&brdf](Vec3 wo, Vec2 u, float ul) { return brdf.sample(wo, u, ul); },
      [&brdf](Vec3 wo, Vec3 wi) { return brdf.pdf(wo, wi); },
      {},
  };
}

namespace {

Vec3 test_direction(Pcg32& rng) {
  const float kind = rng.next_float();
  const Vec2 u{rng.next_float(), rng.next_float()};
  if (kind < 0.02f) return {0, 0, 1};  // normal incidence
  Vec3 w = square_to_uniform_hemisphere(u);
  if (kind < 0.12f) {  // grazing: cosθ in (0, 0.01)
    const float z = 0.01f * std::max(u.x, 1e-6f);
    const float r = std::sqrt(1.0f - z * z), phi = kTwoPi * u.y;
    w = {r * std::cos(phi), r * std::sin(phi), z};
  }
  return w;
}

}  // namespace

PairCheck check_pairs(const BrdfFunctions& brdf, int64_t pairs, uint64_t seed) {
  PairCheck out;
  out.pairs = pairs;
  Pcg32 rng(seed, 0xbb67ae8584caa73bULL);
  const auto draw = [&]() {
    Vec3 wo = test_direction(rng), wi = test_direction(rng);
    if (brdf.sphere()) {  // either side, independently
      if (rng.next_float() < 0.5f) wo.z = -wo.z;
      if (rng.next_float() < 0.5f) wi.z = -wi.z;
    }
    return std::pair{wo, wi};
  };
  std::vector<double> typical;
  const auto tally = [&](Vec3 wo, Vec3 wi, Rgb a, Rgb b) {
    if (!is_finite(a) || !is_finite(b)) {
      ++out.non_finite;
      return;
    }
    if (min_component(a) < 0 || min_component(b) < 0) ++out.negative;
    double pair = -1;
    for (int c = 0; c < 3; ++c) {
      const double scale = std::max(std::abs(a[c]), std::abs(b[c]));
      if (scale == 0) continue;
      const double err = std::abs(double(a[c]) - double(b[c])) / scale;
      pair = std::max(pair, err);
      if (err > out.worst_reciprocity) {
        out.worst_reciprocity = err;
        out.worst_wo = wo, out.worst_wi = wi;
      }
    }
    constexpr float kCos80 = 0.17364818f;
    if (pair >= 0 && std::abs(wo.z) >= kCos80 && std::abs(wi.z) >= kCos80) typical.push_back(pair);
  };
  const auto finish = [&]() {
    if (typical.empty()) return;
    const auto mid = typical.begin() + std::ptrdiff_t(typical.size() / 2);
    std::nth_element(typical.begin(), mid, typical.end());
    out.median_reciprocity = *mid;
  };
  if (brdf.eval_batch) {
    // The same pairs; f(wo, wi) and f(wi, wo) in one batch of 2·pairs.
    const size_t n = size_t(std::max<int64_t>(pairs, 0));
    std::vector<Vec3> a(2 * n), b(2 * n);
    for (size_t i = 0; i < n; ++i) {
      const auto [wo, wi] = draw();
      a[i] = wo, b[i] = wi, a[n + i] = wi, b[n + i] = wo;
    }
    std::vector<Rgb> f(2 * n);
    brdf.eval_batch(a, b, f);
    for (size_t i = 0; i < n; ++i)
      tally(a[i], b[i], brdf.sphere() ? f[i] * brdf.flux_scale(a[i], b[i]) : f[i], f[n + i]);
    finish();
    return out;
  }
  for (int64_t i = 0; i < pairs; ++i) {
    const auto [wo, wi] = draw();
    const Rgb a = brdf.sphere() ? brdf.eval(wo, wi) * brdf.flux_scale(wo, wi) : brdf.eval(wo, wi);
    const Rgb b = brdf.eval(wi, wo);
    tally(wo, wi, a, b);
  }
  finish();
  return out;
}

// Defensive importance sampling (Hesterberg 1995): half the samples from the BRDF's own sampler,
// half cosine-weighted, each weighted by the mixture density (one-sample balance heuristic). The
// estimate is unbiased whatever the sampler does, and its weight f cos/p̄ ≤ 2π f stays bounded
// where the sampler's pdf is small, so the standard error is trustworthy at 10⁵ samples even for
// layered materials whose sampler neglects a faint lobe.
namespace {

// The defensive half's density (directional_albedo), and the running sums of an albedo
// estimate's weights with the estimate they give: shared by the one-by-one and the batched paths.
float defensive_pdf(bool sphere, Vec3 w) { return sphere ? 0.5f * std::abs(w.z) * kInvPi : pdf_cosine_hemisphere(w); }

struct AlbedoSums {
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  bool finite = true;
  void add(Rgb weight) {
    if (!is_finite(weight)) finite = false;
    for (int c = 0; c < 3; ++c) {
      sum[c] += weight[c];
      sum2[c] += double(weight[c]) * weight[c];
    }
  }
  AlbedoEstimate estimate(int64_t samples, int64_t failed) const {
    AlbedoEstimate out;
    const double n = double(samples);
    float mean[3], se[3];
    for (int c = 0; c < 3; ++c) {
      const double m = sum[c] / n;
      const double var = std::max(0.0, sum2[c] / n - m * m);
      mean[c] = static_cast<float>(m);
      se[c] = static_cast<float>(std::sqrt(var / n));
    }
    out.mean = {mean[0], mean[1], mean[2]};
    out.std_error = {se[0], se[1], se[2]};
    out.failed_fraction = double(failed) / std::max(1.0, std::ceil(n / 2));
    out.finite = finite;
    return out;
  }
};

// directional_albedo with f from eval_batch: the same samples (the same random numbers in the same
// order), the same mixture weights, f evaluated for all of them at once.
AlbedoEstimate directional_albedo_batched(const BrdfFunctions& brdf, Vec3 wo, int64_t samples, uint64_t seed,
                                          const std::atomic<bool>* cancel) {
  Pcg32 rng(seed, 0x3c6ef372fe94f82bULL);
  const bool sphere = brdf.sphere();
  std::vector<Vec3> wis;
  std::vector<float> scale;  // |cos θi| / mixture (· flux scale)
  wis.reserve(size_t(samples)), scale.reserve(size_t(samples));
  int64_t failed = 0;
  for (int64_t i = 0; i < samples; ++i) {
    if ((i & 4095) == 0) throw_if_cancelled(cancel);
    const Vec2 u{rng.next_float(), rng.next_float()};
    const float u_lobe = rng.next_float();
    Vec3 wi;
    float mixture = 0;
    if (i % 2 == 0) {
      const BrdfSample s = brdf.sample(wo, u, u_lobe);
      if (!s.valid()) {
        ++failed;
        continue;
      }
      wi = s.wi, mixture = 0.5f * s.pdf + 0.5f * defensive_pdf(sphere, s.wi);
    } else {
      wi = square_to_cosine_hemisphere(u);
      if (sphere && u_lobe < 0.5f) wi.z = -wi.z;
      mixture = 0.5f * brdf.pdf(wo, wi) + 0.5f * defensive_pdf(sphere, wi);
      if (!(mixture > 0)) continue;
    }
    wis.push_back(wi);
    scale.push_back(std::abs(wi.z) / mixture * (sphere ? brdf.flux_scale(wo, wi) : 1.0f));
  }
  const std::vector<Vec3> wos(wis.size(), wo);
  std::vector<Rgb> f(wis.size());
  brdf.eval_batch(wos, wis, f);
  AlbedoSums sums;
  for (size_t k = 0; k < f.size(); ++k) sums.add(f[k] * scale[k]);
  return sums.estimate(samples, failed);
}

}  // namespace

AlbedoEstimate directional_albedo(const BrdfFunctions& brdf, Vec3 wo, int64_t samples, uint64_t seed, const std::atomic<bool>* cancel) {
  if (brdf.eval_batch) return directional_albedo_batched(brdf, wo, samples, seed, cancel);
  Pcg32 rng(seed, 0x3c6ef372fe94f82bULL);
  // A BSDF's defensive half is cosine-weighted on a side chosen with probability ½ each, and its
  // albedo is of flux: f |cos θi| (η_i/η_o)².
  const bool sphere = brdf.sphere();
  AlbedoSums sums;
  int64_t failed = 0;
  for (int64_t i = 0; i < samples; ++i) {
    if ((i & 4095) == 0) throw_if_cancelled(cancel);
    const Vec2 u{rng.next_float(), rng.next_float()};
    const float u_lobe = rng.next_float();
    Rgb weight;
    if (i % 2 == 0) {
      const BrdfSample s = brdf.sample(wo, u, u_lobe);
      if (!s.valid()) {
        ++failed;
        continue;
      }
      const float mixture = 0.5f * s.pdf + 0.5f * defensive_pdf(sphere, s.wi);
      weight = s.f * (std::abs(s.wi.z) / mixture);
      if (sphere) weight = weight * brdf.flux_scale(wo, s.wi);
    } else {
      Vec3 wi = square_to_cosine_hemisphere(u);
      if (sphere && u_lobe < 0.5f) wi.z = -wi.z;
      const float mixture = 0.5f * brdf.pdf(wo, wi) + 0.5f * defensive_pdf(sphere, wi);
      if (!(mixture > 0)) continue;
      weight = brdf.eval(wo, wi) * (std::abs(wi.z) / mixture);
      if (sphere) weight = weight * brdf.flux_scale(wo, wi);
    }
    sums.add(weight);
  }
  return sums.estimate(samples, failed);
}

Chi2Result chi2_brdf_wi(const BrdfFunctions& brdf, Vec3 wo, int64_t samples, uint64_t seed, const Chi2Config& config) {
  return chi2_test(
      Chi2Domain(Chi2Param::cos_theta_hemisphere, std::nullopt),
      [&](Pcg32& rng) -> std::optional<Vec3> {
        const BrdfSample s = brdf.sample(wo, {rng.next_float(), rng.next_float()}, rng.next_float());
        return s.valid() ? std::optional<Vec3>(s.wi) : std::nullopt;
      },
      [&](Vec3 wi) { return double(brdf.pdf(wo, wi)); }, samples, seed, config);
}

Chi2Result chi2_brdf(const BrdfFunctions& brdf, Vec3 wo, int64_t samples, uint64_t seed,
                     const Chi2Config& config) {
  auto pdf = [&](Vec3 wi) { return double(brdf.pdf(wo, wi)); };
  if (!brdf.sphere()) {
    auto sampler = [&](Pcg32& rng) -> std::optional<Vec3> {
      const Vec2 u{rng.next_float(), rng.next_float()};
      const BrdfSample s = brdf.sample(wo, u, rng.next_float());
      if (!s.valid()) return std::nullopt;
      return s.wi;
    };
    return chi2_test({Chi2Param::log_theta_hemisphere, wo}, sampler, pdf, samples, seed, config);
  }
  // A BSDF: two tests, the reflected half in half-vector cells and the transmitted half in cells
  // dense about the smooth refraction direction (mirrored half vectors, for a sheet), which
  // resolve even the narrow refracted lobe of an index near 1. A sample on the other side counts as failed in
  // each, so P(failed) = failed_above + failed_below − 1.
  const auto side = [&](bool below) {
    return [&, below](Pcg32& rng) -> std::optional<Vec3> {
      const Vec2 u{rng.next_float(), rng.next_float()};
      const BrdfSample s = brdf.sample(wo, u, rng.next_float());
      if (!s.valid() || (s.wi.z < 0) != below) return std::nullopt;
      return s.wi;
    };
  };
  Chi2Domain lower{Chi2Param::log_theta_hemisphere, wo};
  if (brdf.thin) {
    lower.mirror = true;
  } else {
    // About the smooth interface's refraction of wo; past the critical angle, what rough facets
    // transmit leaves near the horizon, forwards: the pole goes there.
    Vec3 t;
    if (!refract(wo, {0, 0, 1}, brdf.eta, &t)) t = normalize(Vec3{-wo.x, -wo.y, -0.05f});
    lower = {Chi2Param::log_theta_sphere, std::nullopt};
    lower.pole = t;
  }
  const Chi2Result a = chi2_test({Chi2Param::log_theta_hemisphere, wo}, side(false), pdf, samples, seed, config);
  // The same seed: both tests see the same samples, split by side, so the two counted fractions
  // and the failures add up to 1 exactly and the normalisation check has only its own noise.
  const Chi2Result b = chi2_test(lower, side(true), pdf, samples, seed, config);
  Chi2Result r = a.p_value <= b.p_value ? a : b;
  r.passed = a.passed && b.passed;
  if (!a.passed) r.message = "above: " + a.message;
  else if (!b.passed) r.message = "below: " + b.message;
  r.pdf_integral = a.pdf_integral + b.pdf_integral;
  r.failed_fraction = std::max(0.0, a.failed_fraction + b.failed_fraction - 1.0);
  return r;
}

}  // namespace facet
