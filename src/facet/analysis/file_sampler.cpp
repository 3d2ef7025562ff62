// facet/analysis/file_sampler.cpp — see file_sampler.h.
#include "facet/analysis/file_sampler.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "facet/bsdf/file_brdf.h"
#include "facet/math/numeric.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {

namespace {

constexpr int kBands = 8, kPhis = 16, kCells = kBands * kPhis;

// The cell of a direction in the upper hemisphere: cosθ in kBands equal bands (equal solid angle),
// φ in kPhis equal sectors.
int cell_of(Vec3 w) {
  const int band = std::min(kBands - 1, int(w.z * kBands));
  float phi = std::atan2(w.y, w.x);
  if (phi < 0) phi += kTwoPi;
  const int sector = std::min(kPhis - 1, int(phi / kTwoPi * kPhis));
  return band * kPhis + sector;
}

// Per cell (and the whole hemisphere, index kCells) the sums of x and x² of one estimator.
struct Sums {
  std::vector<double> s = std::vector<double>(kCells + 1, 0.0), s2 = std::vector<double>(kCells + 1, 0.0);
  void add(int cell, double x) {
    s[size_t(cell)] += x, s2[size_t(cell)] += x * x;
    s[kCells] += x, s2[kCells] += x * x;
  }
  double mean(int c, double n) const { return s[size_t(c)] / n; }
  double variance_of_mean(int c, double n) const {
    const double m = mean(c, n);
    return std::max(0.0, s2[size_t(c)] / n - m * m) / n;
  }
};

// The two-sided normal threshold z with P(|Z| > z) = p.
double normal_threshold(double p) {
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double mean3(Rgb c) { return (double(c.r) + double(c.g) + double(c.b)) / 3.0; }

}  // namespace

FileSamplerCheck check_file_sampler(const FileBrdf& file, int64_t samples, uint64_t seed, const std::vector<float>& cos_theta,
                                    double significance) {
  FileSamplerCheck r;
  r.tests = int(cos_theta.size()) * (kCells + 1);
  r.threshold = normal_threshold(1.0 - std::pow(1.0 - significance, 1.0 / r.tests));
  const size_t n = size_t(std::max<int64_t>(1000, samples));
  int64_t invalid = 0;
  for (size_t view = 0; view < cos_theta.size(); ++view) {
    const float ct = cos_theta[view], st = std::sqrt(std::max(0.0f, 1 - ct * ct)), phi_o = 30.0f * kPi / 180.0f;
    const Vec3 wo{st * std::cos(phi_o), st * std::sin(phi_o), ct};
    Pcg32 rng(seed, 2 * view + 1);

    // The file's own sampler: wi, its pdf and f in one batch.
    std::vector<Vec3> wos(n, wo);
    std::vector<Vec2> u(n);
    for (Vec2& x : u) x = {rng.next_float(), rng.next_float()};
    std::vector<FileSample> own(n);
    file.glsl().sample(wos, u, own);
    Sums a;
    for (const FileSample& s : own) {
      const bool ok = std::isfinite(s.pdf) && s.pdf > 0 && s.wi.z > 0 && std::isfinite(s.wi.x) && std::isfinite(s.wi.y) &&
                      std::isfinite(s.f.r) && std::isfinite(s.f.g) && std::isfinite(s.f.b);
      if (!ok) {
        ++invalid;
        continue;
      }
      const Vec3 wi = normalize(s.wi);
      a.add(cell_of(wi), mean3(s.f) * double(wi.z) / double(s.pdf));
    }

    // facet's: cosine-weighted directions (every direction is reached, the pdf is exact), f from
    // the GLSL in one batch.
    std::vector<Vec3> wis(n);
    std::vector<double> q(n);
    for (size_t i = 0; i < n; ++i) {
      wis[i] = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
      q[i] = double(std::max(0.0f, wis[i].z)) * kInvPi;
    }
    std::vector<Rgb> f(n);
    file.eval_exact(wos, wis, f);
    Sums b;
    for (size_t i = 0; i < n; ++i) {
      if (!(wis[i].z > 0) || !(q[i] > 0)) continue;
      const double x = mean3(f[i]) * double(wis[i].z) / q[i];
      if (std::isfinite(x)) b.add(cell_of(wis[i]), x);
    }

    const double dn = double(n);
    for (int c = 0; c <= kCells; ++c) {
      // The GLSL is float: differences within its rounding (10⁻⁶ of the values) are none, which
      // matters where an estimate has no variance (a sampler proportional to f cos).
      const double ma = a.mean(c, dn), mb = b.mean(c, dn), diff = ma - mb;
      const double rounding = 1e-6 * (std::abs(ma) + std::abs(mb));
      const double var = a.variance_of_mean(c, dn) + b.variance_of_mean(c, dn) + rounding * rounding;
      if (var <= 0) continue;  // neither estimate reaches the cell, and f cos is 0 there for both
      const double z = std::abs(diff) / std::sqrt(var);
      if (z > r.worst_z) {
        r.worst_z = z;
        r.worst_where = c == kCells ? fmt::format("cos(theta_o) {:g}, the whole hemisphere", ct)
                                    : fmt::format("cos(theta_o) {:g}, cell cos(theta_i) {:.3g}..{:.3g}, phi_i {:g}..{:g} deg", ct,
                                                  double(c / kPhis) / kBands, double(c / kPhis + 1) / kBands,
                                                  360.0 * (c % kPhis) / kPhis, 360.0 * (c % kPhis + 1) / kPhis);
        r.own_albedo = a.mean(kCells, dn), r.own_albedo_se = std::sqrt(a.variance_of_mean(kCells, dn));
        r.facet_albedo = b.mean(kCells, dn), r.facet_albedo_se = std::sqrt(b.variance_of_mean(kCells, dn));
      }
    }
  }
  r.invalid_fraction = double(invalid) / (double(n) * double(cos_theta.size()));
  r.passed = r.worst_z <= r.threshold;
  return r;
}

}  // namespace facet
