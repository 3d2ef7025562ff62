// Tests of facet/bsdf/random_walk.h, and DielectricBsdf measured against it: the walk's first
// scattering order is the single-scattering lobe (an independent check of the transmission
// masking B(1 + Λo, 1 + Λi) and of the energy tables E(μ, α, η)), all orders conserve energy,
// and what the walk scatters twice or more is compared with DielectricBsdf's compensation lobes
// (their reflected/transmitted split, and the angular distance of the whole BSDF).
#include "facet/bsdf/random_walk.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "facet/bsdf/dielectric.h"
#include "facet/bsdf/vndf.h"

namespace facet {
namespace {

Vec3 dir(float mu, float phi = 0.4f) {
  const float s = std::sqrt(std::max(0.0f, 1 - mu * mu));
  return {s * std::cos(phi), s * std::sin(phi), mu};
}

// Equal-solid-angle cells over the sphere: kMu bands of cos θ per hemisphere × kPhi in φ.
constexpr int kMu = 10, kPhi = 12, kCells = 2 * kMu * kPhi;
int cell(Vec3 w) {
  const float az = std::min(std::abs(w.z), 0x1.fffffep-1f);
  const int band = int(az * kMu);
  float phi = std::atan2(w.y, w.x);
  if (phi < 0) phi += kTwoPi;
  const int sector = std::min(int(phi / kTwoPi * kPhi), kPhi - 1);
  return ((w.z < 0 ? kMu : 0) + band) * kPhi + sector;
}

// A weighted histogram: mass per cell (divided by the number of trials) and its variance.
struct Histogram {
  std::vector<double> sum = std::vector<double>(kCells, 0.0), sum2 = std::vector<double>(kCells, 0.0);
  double n = 0;
  void add(Vec3 w, double weight) {
    const int k = cell(w);
    sum[size_t(k)] += weight, sum2[size_t(k)] += weight * weight;
  }
  double mass(int k) const { return sum[size_t(k)] / n; }
  double var(int k) const { return std::max(0.0, sum2[size_t(k)] / n - mass(k) * mass(k)) / n; }
  double total(bool below) const {
    double t = 0;
    for (int k = below ? kMu * kPhi : 0; k < (below ? kCells : kMu * kPhi); ++k) t += mass(k);
    return t;
  }
};

struct Config {
  float roughness, eta, mu;  // eta < 1: the particle starts inside glass of index 1/eta
};

// The configurations measured: the compare_glass spheres' roughness and ior, both sides.
const Config kConfigs[] = {{0.3f, 1.5f, 0.8f},      {0.6f, 1.5f, 0.5f},      {1.0f, 1.5f, 0.2f},
                           {0.6f, 2.4f, 0.9f},      {0.6f, 1 / 2.4f, 0.9f},  {0.3f, 1 / 1.5f, 0.5f},
                           {0.6f, 1 / 1.5f, 0.95f}, {0.6f, 1 / 2.4f, 0.35f}, {1.0f, 1 / 2.4f, 0.7f},
                           {0.6f, 1.1f, 0.9f},      {0.6f, 1.1f, 0.5f},      {0.6f, 1.1f, 0.15f},
                           {0.6f, 1 / 1.1f, 0.9f},  {0.6f, 1 / 1.1f, 0.5f},  {0.6f, 1 / 1.1f, 0.15f}};

// The interface as DielectricBsdf holds it, and wo in its frame (−z: inside).
struct Interface {
  DielectricBsdf bsdf;
  Vec3 wo;
};
Interface interface_of(const Config& c) {
  const bool inside = c.eta < 1;
  const DielectricBsdf outside(c.roughness, inside ? 1 / c.eta : c.eta, false, Rgb(1.0f));
  Vec3 wo = dir(c.mu);
  if (inside) wo.z = -wo.z;
  return {outside, wo};
}
Vec3 to_canonical(Vec3 w, bool inside) { return inside ? Vec3{w.x, w.y, -w.z} : w; }

#ifdef FACET_SANITIZED_TESTS
constexpr int kWalks = 40000;
#else
constexpr int kWalks = 400000;
#endif
// An albedo estimated from kWalks trials: quadrature of the tables (0.002) and four standard errors.
const double kAlbedoTolerance = 0.002 + 4 * std::sqrt(0.25 / kWalks);

TEST(RandomWalk, FirstOrderIsTheSingleScatteringLobeAndAllOrdersConserveEnergy) {
  Pcg32 rng(2016, 3);
  for (const Config& c : kConfigs) {
    const Interface it = interface_of(c);
    const float alpha = it.bsdf.alpha();
    Histogram walk1, ref;
    walk1.n = ref.n = kWalks;
    int escaped = 0;
    double higher = 0;
    for (int i = 0; i < kWalks; ++i) {
      const DielectricWalk w = dielectric_walk(dir(c.mu), alpha, c.eta, rng);
      if (!w.valid) continue;
      ++escaped;
      if (w.order == 1) walk1.add(w.wi, 1); else higher += 1;
    }
    // The single-scattering lobe by its own construction: a visible normal, reflection with
    // probability F, the height-correlated masking of the exit over G1 of the entry.
    const Vec3 wo = dir(c.mu);
    const float lo = lambda_ggx(wo, alpha, alpha);
    for (int i = 0; i < kWalks; ++i) {
      const Vec3 m = sample_vndf_ggx(wo, alpha, alpha, {rng.next_float(), rng.next_float()});
      const float F = F_dielectric(dot(wo, m), c.eta);
      Vec3 wi = reflect(wo, m);
      if (rng.next_float() < F) {
        if (wi.z > 0) ref.add(wi, (1 + lo) / (1 + lo + lambda_ggx(wi, alpha, alpha)));
      } else if (refract(wo, m, c.eta, &wi) && wi.z < 0) {
        ref.add(wi, (1 + lo) * G2_transmission(lo, lambda_ggx(wi, alpha, alpha)));
      }
    }
    double worst = 0;
    for (int k = 0; k < kCells; ++k) {
      const double z = std::abs(walk1.mass(k) - ref.mass(k)) / std::sqrt(walk1.var(k) + ref.var(k) + 1e-12);
      worst = std::max(worst, z);
      EXPECT_LT(std::abs(walk1.mass(k) - ref.mass(k)), 4.5 * std::sqrt(walk1.var(k) + ref.var(k)) + 2e-4)
          << "cell " << k << " roughness " << c.roughness << " eta " << c.eta << " mu " << c.mu;
    }
    const double e1 = walk1.total(false) + walk1.total(true);
    const float e_table = it.bsdf.single_albedo(it.wo);
    std::printf("r %.2f eta %.3f mu %.2f: single scattering walk %.4f, table %.4f; all orders %.5f; worst cell %.1f sigma\n",
                c.roughness, c.eta, c.mu, e1, e_table, double(escaped) / kWalks, worst);
    EXPECT_NEAR(e1, e_table, kAlbedoTolerance) << "roughness " << c.roughness << " eta " << c.eta << " mu " << c.mu;
    EXPECT_NEAR(double(escaped) / kWalks, 1.0, 1e-4);  // a white microsurface loses nothing
    EXPECT_NEAR(higher / kWalks, 1 - e_table, kAlbedoTolerance);
  }
}

// What the walk scatters twice or more against DielectricBsdf's compensation: the reflected total,
// and the angular distance of the whole BSDF, Σ|facet − walk| over the cells (twice the total
// variation), beside the single-scattering lobe alone (the walk's first order, uncompensated).
// Both carry all the flux and their first orders are the same (above), so the distance is how
// well the compensation lobes place what single scattering loses. From ior 1.5 on they place it
// better than leaving it out (the walk's multiply scattered light is spread wide); at ior 1.1 they
// do not: there the walk's lost light goes on nearly undeviated, in a narrow forward lobe, and
// the compensation's diffuse shape puts it far from there (measured, docs/brdf.md).
TEST(RandomWalk, CompensationAgainstTheWalksMultipleScattering) {
  Pcg32 rng(2017, 5);
  for (const Config& c : kConfigs) {
    const Interface it = interface_of(c);
    const bool inside = c.eta < 1;
    Histogram walk, walk1, facet;
    walk.n = walk1.n = facet.n = kWalks;
    double walk_ms_r = 0, walk_ms = 0;
    for (int i = 0; i < kWalks; ++i) {
      const DielectricWalk w = dielectric_walk(dir(c.mu), it.bsdf.alpha(), c.eta, rng);
      if (!w.valid) continue;
      walk.add(w.wi, 1);
      if (w.order == 1) walk1.add(w.wi, 1);
      else walk_ms += 1, walk_ms_r += w.wi.z > 0;
    }
    for (int i = 0; i < kWalks; ++i) {
      const BrdfSample s = it.bsdf.sample(it.wo, {rng.next_float(), rng.next_float()}, rng.next_float());
      if (!s.valid()) continue;
      facet.add(to_canonical(s.wi, inside), double(s.weight.r) * it.bsdf.flux_scale(it.wo, s.wi));
    }
    double d_full = 0, d_single = 0, noise = 0;
    for (int k = 0; k < kCells; ++k) {
      d_full += std::abs(facet.mass(k) - walk.mass(k));
      d_single += std::abs(walk1.mass(k) - walk.mass(k));
      noise += std::sqrt(facet.var(k) + walk.var(k));  // Σ σ: the expected Σ|noise| is 0.8 of it
    }
    std::printf("r %.2f eta %.3f mu %.2f: reflected walk %.4f facet %.4f; multiple scattering %.4f, %.1f %% of it reflected; "
                "distance full %.4f, single only %.4f, noise %.4f\n",
                c.roughness, c.eta, c.mu, walk.total(false), facet.total(false), walk_ms / kWalks,
                walk_ms > 0 ? 100 * walk_ms_r / walk_ms : 0.0, d_full, d_single, noise);
    double var_total = 0;  // Σ of the cells' variances bounds the total's (one cell per sample)
    for (int k = 0; k < kCells; ++k) var_total += facet.var(k);
    EXPECT_NEAR(facet.total(false) + facet.total(true), 1.0, 0.002 + 4 * std::sqrt(var_total));
    const bool low_ior = std::abs(c.eta - 1.1f) < 1e-3f || std::abs(c.eta - 1 / 1.1f) < 1e-3f;
    if (!low_ior) {
      EXPECT_LT(d_full, d_single + 2.5 * noise) << "roughness " << c.roughness << " eta " << c.eta << " mu " << c.mu;
    }
  }
}

}  // namespace
}  // namespace facet
