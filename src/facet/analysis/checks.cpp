// facet/analysis/checks.cpp — see checks.h.
#include "facet/analysis/checks.h"

#include <algorithm>
#include <cmath>

#include "facet/sampling/warp.h"

namespace facet {

BrdfFunctions functions_of(const AnyBrdf& brdf) {
  return {
      [&brdf](Vec3 wo, Vec3 wi) { return brdf.eval(wo, wi); },
      [&brdf](Vec3 wo, Vec2 u, float ul) { return brdf.sample(wo, u, ul); },
      [&brdf](Vec3 wo, Vec3 wi) { return brdf.pdf(wo, wi); },
  };
}

BrdfFunctions functions_of(const DisneyBrdf& brdf) {
  return {
      [&brdf](Vec3 wo, Vec3 wi) { return brdf.eval(wo, wi); },
      [&brdf](Vec3 wo, Vec2 u, float ul) { return brdf.sample(wo, u, ul); },
      [&brdf](Vec3 wo, Vec3 wi) { return brdf.pdf(wo, wi); },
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
  for (int64_t i = 0; i < pairs; ++i) {
    const Vec3 wo = test_direction(rng), wi = test_direction(rng);
    const Rgb a = brdf.eval(wo, wi), b = brdf.eval(wi, wo);
    if (!is_finite(a) || !is_finite(b)) {
      ++out.non_finite;
      continue;
    }
    if (min_component(a) < 0 || min_component(b) < 0) ++out.negative;
    for (int c = 0; c < 3; ++c) {
      const double scale = std::max(std::abs(a[c]), std::abs(b[c]));
      if (scale == 0) continue;
      const double err = std::abs(double(a[c]) - double(b[c])) / scale;
      if (err > out.worst_reciprocity) {
        out.worst_reciprocity = err;
        out.worst_wo = wo, out.worst_wi = wi;
      }
    }
  }
  return out;
}

// Defensive importance sampling (Hesterberg 1995): half the samples from the BRDF's own sampler,
// half cosine-weighted, each weighted by the mixture density (one-sample balance heuristic). The
// estimate is unbiased whatever the sampler does, and its weight f cos/p̄ ≤ 2π f stays bounded
// where the sampler's pdf is small, so the standard error is trustworthy at 10⁵ samples even for
// layered materials whose sampler neglects a faint lobe.
AlbedoEstimate directional_albedo(const BrdfFunctions& brdf, Vec3 wo, int64_t samples, uint64_t seed) {
  Pcg32 rng(seed, 0x3c6ef372fe94f82bULL);
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  int64_t failed = 0;
  AlbedoEstimate out;
  for (int64_t i = 0; i < samples; ++i) {
    const Vec2 u{rng.next_float(), rng.next_float()};
    const float u_lobe = rng.next_float();
    Rgb weight;
    if (i % 2 == 0) {
      const BrdfSample s = brdf.sample(wo, u, u_lobe);
      if (!s.valid()) {
        ++failed;
        continue;
      }
      const float mixture = 0.5f * s.pdf + 0.5f * pdf_cosine_hemisphere(s.wi);
      weight = s.f * (std::abs(s.wi.z) / mixture);
    } else {
      const Vec3 wi = square_to_cosine_hemisphere(u);
      const float mixture = 0.5f * brdf.pdf(wo, wi) + 0.5f * pdf_cosine_hemisphere(wi);
      if (!(mixture > 0)) continue;
      weight = brdf.eval(wo, wi) * (wi.z / mixture);
    }
    if (!is_finite(weight)) out.finite = false;
    for (int c = 0; c < 3; ++c) {
      sum[c] += weight[c];
      sum2[c] += double(weight[c]) * weight[c];
    }
  }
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
  return out;
}

Chi2Result chi2_brdf(const BrdfFunctions& brdf, Vec3 wo, int64_t samples, uint64_t seed,
                     const Chi2Config& config) {
  const Chi2Domain domain{Chi2Param::log_theta_hemisphere, wo};
  auto sampler = [&](Pcg32& rng) -> std::optional<Vec3> {
    const Vec2 u{rng.next_float(), rng.next_float()};
    const BrdfSample s = brdf.sample(wo, u, rng.next_float());
    if (!s.valid()) return std::nullopt;
    return s.wi;
  };
  auto pdf = [&](Vec3 wi) { return double(brdf.pdf(wo, wi)); };
  return chi2_test(domain, sampler, pdf, samples, seed, config);
}

}  // namespace facet
