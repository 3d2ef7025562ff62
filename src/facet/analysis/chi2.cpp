// facet/analysis/chi2.cpp — see chi2.h.
#include "facet/analysis/chi2.h"

#include "facet/math/frame.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "facet/math/numeric.h"

namespace facet {

namespace {

constexpr double kPiD = 3.14159265358979323846;
constexpr double kLogK = 9.0;  // θ(u) = (π/2)(e^{ku} − 1)/(e^k − 1): the first of 32 cells ends at 6e-5 rad

struct Param {
  Vec3 w;
  double jacobian;
};

Param param_to_direction(Chi2Param p, double u, double v) {
  const double phi = 2.0 * kPiD * v;
  double cos_t, sin_t, jac;
  switch (p) {
    case Chi2Param::cos_theta_hemisphere:
      cos_t = 1.0 - u, jac = 2.0 * kPiD;
      sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
      break;
    case Chi2Param::cos_theta_sphere:
      cos_t = 1.0 - 2.0 * u, jac = 4.0 * kPiD;
      sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
      break;
    case Chi2Param::log_theta_sphere: {
      const double scale = kPiD / std::expm1(kLogK);
      const double theta = scale * std::expm1(kLogK * u);
      const double dtheta_du = scale * kLogK * std::exp(kLogK * u);
      cos_t = std::cos(theta), sin_t = std::sin(theta);
      jac = sin_t * dtheta_du * 2.0 * kPiD;
      break;
    }
    case Chi2Param::log_theta_hemisphere:
    default: {
      const double scale = 0.5 * kPiD / std::expm1(kLogK);
      const double theta = scale * std::expm1(kLogK * u);
      const double dtheta_du = scale * kLogK * std::exp(kLogK * u);
      cos_t = std::cos(theta), sin_t = std::sin(theta);
      jac = sin_t * dtheta_du * 2.0 * kPiD;
      break;
    }
  }
  return {{static_cast<float>(sin_t * std::cos(phi)), static_cast<float>(sin_t * std::sin(phi)),
           static_cast<float>(cos_t)},
          jac};
}

std::optional<Vec2> param_from_direction(Chi2Param p, Vec3 w) {
  const double len = std::sqrt(double(w.x) * w.x + double(w.y) * w.y + double(w.z) * w.z);
  if (!(len > 0)) return std::nullopt;
  const double z = std::clamp(w.z / len, -1.0, 1.0);
  double phi = std::atan2(double(w.y), double(w.x));
  if (phi < 0) phi += 2.0 * kPiD;
  const double v = std::min(phi / (2.0 * kPiD), std::nextafter(1.0, 0.0));
  switch (p) {
    case Chi2Param::cos_theta_hemisphere:
      if (z < 0) return std::nullopt;
      return Vec2{static_cast<float>(1.0 - z), static_cast<float>(v)};
    case Chi2Param::cos_theta_sphere:
      return Vec2{static_cast<float>(0.5 * (1.0 - z)), static_cast<float>(v)};
    case Chi2Param::log_theta_sphere: {
      const double theta = std::acos(z);
      const double u = std::log1p(theta * std::expm1(kLogK) / kPiD) / kLogK;
      return Vec2{static_cast<float>(u), static_cast<float>(v)};
    }
    case Chi2Param::log_theta_hemisphere:
    default: {
      if (z < 0) return std::nullopt;
      const double theta = std::acos(z);
      const double u = std::log1p(theta * std::expm1(kLogK) / (0.5 * kPiD)) / kLogK;
      return Vec2{static_cast<float>(u), static_cast<float>(v)};
    }
  }
}

// ln Γ(a)·… : P(a, x) by its power series (converges fast for x < a + 1).
double gamma_p_series(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 100000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Q(a, x) by its continued fraction, evaluated with the modified Lentz method (x ≥ a + 1).
double gamma_q_fraction(double a, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double gamma_q(double a, double x) {
  if (x <= 0) return 1.0;
  if (x < a + 1.0) return std::clamp(1.0 - gamma_p_series(a, x), 0.0, 1.0);
  return std::clamp(gamma_q_fraction(a, x), 0.0, 1.0);
}

double chi2_sidak_threshold(double significance, int num_tests) {
  return 1.0 - std::pow(1.0 - significance, 1.0 / std::max(1, num_tests));
}

Vec3 chi2_domain_to_direction(const Chi2Domain& d, double u, double v, double* jacobian) {
  const Param p = param_to_direction(d.param, u, v);
  if (d.pole) {
    const Vec3 w = Frame::from_normal(*d.pole).to_world(p.w);
    *jacobian = w.z < 0 ? p.jacobian : 0.0;
    return w;
  }
  if (!d.reflect_wo) {
    *jacobian = p.jacobian;
    return p.w;
  }
  const Vec3 wo = *d.reflect_wo;
  const Vec3 h = p.w;
  const double wo_h = double(wo.x) * h.x + double(wo.y) * h.y + double(wo.z) * h.z;
  Vec3 wi = {static_cast<float>(2.0 * wo_h * h.x - wo.x),
             static_cast<float>(2.0 * wo_h * h.y - wo.y),
             static_cast<float>(2.0 * wo_h * h.z - wo.z)};
  *jacobian = (wo_h > 0 && wi.z > 0) ? p.jacobian * 4.0 * wo_h : 0.0;
  if (d.mirror) wi.z = -wi.z;
  return wi;
}

std::optional<Vec2> chi2_direction_to_domain(const Chi2Domain& d, Vec3 w) {
  if (d.pole) {
    if (!(w.z < 0)) return std::nullopt;
    return param_from_direction(d.param, Frame::from_normal(*d.pole).to_local(w));
  }
  if (!d.reflect_wo) return param_from_direction(d.param, w);
  const Vec3 wo = *d.reflect_wo;
  if (d.mirror) w.z = -w.z;
  if (!(w.z > 0)) return std::nullopt;
  return param_from_direction(d.param, wo + w);  // h ∝ wo + wi; normalised inside
}

Chi2Result chi2_test(const Chi2Domain& domain, const DirectionSampler& sampler,
                     const DirectionPdf& pdf, int64_t n, uint64_t seed, const Chi2Config& cfg) {
  const int nu = cfg.u_cells, nv = cfg.v_cells, steps = cfg.simpson_steps;
  const size_t cells = size_t(nu) * nv;
  Chi2Result result;
  result.threshold = chi2_sidak_threshold(cfg.significance, cfg.num_tests);

  // 1. Observed counts.
  std::vector<double> observed(cells, 0.0);
  int64_t failed = 0, outside = 0;
  Pcg32 rng(seed, 0x6a09e667f3bcc909ULL);
  for (int64_t i = 0; i < n; ++i) {
    const std::optional<Vec3> w = sampler(rng);
    if (!w) {
      ++failed;
      continue;
    }
    const std::optional<Vec2> uv = is_finite(*w) ? chi2_direction_to_domain(domain, *w) : std::nullopt;
    if (!uv) {
      ++outside;
      continue;
    }
    const int iu = std::min(nu - 1, std::max(0, static_cast<int>(uv->x * float(nu))));
    const int iv = std::min(nv - 1, std::max(0, static_cast<int>(uv->y * float(nv))));
    observed[size_t(iu) * nv + iv] += 1.0;
  }
  result.failed_fraction = double(failed) / double(n);
  if (outside > 0) {
    result.message = fmt::format("{} samples fell outside the domain (below the horizon or not finite)", outside);
    return result;
  }

  // 2. Expected counts: per cell, Simpson over v of an inner integral over u. The integrand jumps
  //    to zero where (u, v) has no direction (wi below the horizon in the half-vector domain),
  //    and a jump inside a Simpson panel costs accuracy of the order of the panel; so the inner
  //    rule finds each such crossing along u by bisection and integrates the pieces on either
  //    side separately. That leaves only kinks in the outer integral, where Simpson is fine.
  bool pdf_ok = true;
  std::string pdf_error;
  auto integrand = [&](double u, double v, bool* valid) {
    double jac = 0;
    const Vec3 w = chi2_domain_to_direction(domain, u, v, &jac);
    *valid = jac > 0;
    if (!*valid) return 0.0;
    const double value = pdf(w) * jac;
    if (!std::isfinite(value) || value < 0) {
      if (pdf_ok) pdf_error = fmt::format("pdf is {} at ({}, {}, {})", pdf(w), w.x, w.y, w.z);
      pdf_ok = false;
      return 0.0;
    }
    return value;
  };
  auto simpson_u = [&](double a, double b, double v, int panels) {
    const double h = (b - a) / panels;
    double sum = 0;
    bool valid;
    for (int k = 0; k <= panels; ++k) {
      const double wk = (k == 0 || k == panels) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      sum += wk * integrand(a + k * h, v, &valid);
    }
    return sum * h / 3.0;
  };
  auto inner = [&](double u0, double u1, double v) {
    const double h = (u1 - u0) / steps;
    std::vector<char> valid(steps + 1);
    for (int k = 0; k <= steps; ++k) {
      bool ok;
      integrand(u0 + k * h, v, &ok);
      valid[k] = ok;
    }
    bool all_same = true;
    for (int k = 1; k <= steps; ++k) all_same = all_same && valid[k] == valid[0];
    if (all_same) return valid[0] ? simpson_u(u0, u1, v, steps) : 0.0;
    // Piecewise: boundaries between the nodes, each found to 1e-12 of the cell.
    double total = 0, piece_start = u0;
    bool piece_valid = valid[0];
    for (int k = 1; k <= steps; ++k) {
      if (valid[k] == piece_valid) continue;
      double lo = u0 + (k - 1) * h, hi = u0 + k * h;  // validity flips inside (lo, hi)
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        bool ok;
        integrand(mid, v, &ok);
        (ok == piece_valid ? lo : hi) = mid;
      }
      if (piece_valid) total += simpson_u(piece_start, lo, v, steps);
      piece_start = hi;
      piece_valid = valid[k];
    }
    if (piece_valid) total += simpson_u(piece_start, u1, v, steps);
    return total;
  };
  const double du = 1.0 / nu, dv = 1.0 / nv;
  std::vector<double> expected(cells, 0.0);
  double integral = 0;
  for (int cu = 0; cu < nu; ++cu) {
    for (int cv = 0; cv < nv; ++cv) {
      double sum = 0;
      for (int b = 0; b <= steps; ++b) {
        const double wb = (b == 0 || b == steps) ? 1.0 : (b % 2 ? 4.0 : 2.0);
        sum += wb * inner(cu * du, (cu + 1) * du, (cv + double(b) / steps) * dv);
      }
      const double cell = sum * (dv / steps) / 3.0;
      integral += cell;
      expected[size_t(cu) * nv + cv] = cell * double(n);
    }
  }
  if (!pdf_ok) {
    result.message = pdf_error;
    return result;
  }
  result.pdf_integral = integral;

  // 3. The failed samples form one more cell, expecting what the pdf leaves unaccounted for.
  observed.push_back(double(failed));
  expected.push_back(std::max(0.0, 1.0 - integral) * double(n));

  // 4. Pool cells expecting fewer than min_expected samples (smallest first), then the statistic.
  std::vector<size_t> order(expected.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
  double pooled_obs = 0, pooled_exp = 0, stat = 0;
  int bins = 0;
  for (size_t idx : order) {
    const double o = observed[idx], e = expected[idx];
    if (e == 0) {
      if (o > double(n) * 1e-5) {
        result.message = fmt::format("{} samples in a cell where the pdf integrates to 0", o);
        return result;
      }
      pooled_obs += o;
    } else if (e < cfg.min_expected || (pooled_exp > 0 && pooled_exp < cfg.min_expected)) {
      pooled_obs += o, pooled_exp += e;
    } else {
      stat += sqr(o - e) / e;
      ++bins;
    }
  }
  if (pooled_exp > 0) {
    stat += sqr(pooled_obs - pooled_exp) / pooled_exp;
    ++bins;
  } else if (pooled_obs > 0) {
    result.message = fmt::format("{} samples where the pdf integrates to 0", pooled_obs);
    return result;
  }
  result.statistic = stat;
  result.dof = bins - 1;
  if (result.dof < 1) {
    result.p_value = 1.0;
    result.passed = true;
    result.message = "all samples in one cell";
    return result;
  }
  result.p_value = gamma_q(0.5 * result.dof, 0.5 * stat);
  result.passed = result.p_value >= result.threshold;
  result.message = fmt::format("chi2 = {:.1f}, dof = {}, p = {:.4g} (threshold {:.3g})", stat,
                               result.dof, result.p_value, result.threshold);
  return result;
}

}  // namespace facet
