// tools/gen_energy_tables.cpp — generates the directional-albedo tables of
// facet/bsdf/energy_tables.h by deterministic quadrature, and writes them as C++ source.
//
//   gen_energy_tables OUTPUT.cpp
//
// Quadrature: specular and clearcoat lobes are integrated over the half vector h (where even
// α = 0.001 is a smooth peak), with θh graded exponentially towards the pole and each θh line
// split where wi = reflect(wo, h) crosses the horizon (found by bisection), so that Simpson's rule
// never straddles the jump; diffuse-side lobes are integrated over wi directly. Every table is
// computed at two resolutions and the largest difference is written as kQuadratureError.
// It uses only facet's header-only BRDF primitives, the same ones the library evaluates.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "facet/math/quadrature.h"
#include "facet/bsdf/brdf.h"
#include "facet/bsdf/conversions.h"
#include "facet/bsdf/dielectric.h"
#include "facet/bsdf/diffuse.h"
#include "facet/bsdf/energy.h"
#include "facet/bsdf/fresnel.h"
#include "facet/bsdf/gtr.h"
#include "facet/bsdf/sheen.h"
#include "facet/bsdf/smith.h"
#include "facet/bsdf/vndf.h"

using namespace facet;
using energy::kEnergyMu;
using energy::kEnergyRows;
using energy::kAnisoRows;
using energy::kAnisoT;

namespace {

double simpson(const std::function<double(double)>& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4 : 2);
  return s * h / 3;
}

// Adaptive Simpson (Lyness 1969): recursive halving where the two-panel estimate disagrees with
// the one-panel estimate by more than 15·tol, with Richardson's correction.
double adaptive(const std::function<double(double)>& f, double a, double b, double fa, double fm, double fb,
                double whole, double tol, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || std::abs(delta) <= 15 * tol) return left + right + delta / 15;
  return adaptive(f, a, m, fa, flm, fm, left, tol / 2, depth - 1) + adaptive(f, m, b, fm, frm, fb, right, tol / 2, depth - 1);
}

// Starts from n uniform panels so that narrow features are seen before the error test.
double adaptive_simpson(const std::function<double(double)>& f, double a, double b, double tol, int n = 16) {
  double sum = 0;
  const double h = (b - a) / n;
  for (int i = 0; i < n; ++i) {
    const double x0 = a + i * h, x1 = x0 + h, xm = 0.5 * (x0 + x1);
    const double f0 = f(x0), fm = f(xm), f1 = f(x1);
    sum += adaptive(f, x0, x1, f0, fm, f1, h / 6 * (f0 + 4 * fm + f1), tol / n, 24);
  }
  return sum;
}

Vec3 dir(double theta, double phi) {
  return {float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)), float(std::cos(theta))};
}

// μ of table node k: x = √μ uniform; node 0 sits at μ = 1e-4 (wo exactly on the horizon has no
// defined albedo, only a limit, which this approaches to better than the table's resolution).
double node_mu(int k) {
  const double x = double(k) / (kEnergyMu - 1);
  return std::max(1e-4, x * x);
}

// ∫ f(wo, wi) cosθi dωi over wi = reflect(wo, h), h over the hemisphere. g(wo, wi, h) returns
// f·cosθi; the Jacobian dωi/dωh = 4 wo·h is applied here.
double integrate_h(double mu, const std::function<double(Vec3, Vec3, Vec3)>& g, double tol) {
  const Vec3 wo = dir(std::acos(mu), 0.0);
  constexpr double k = 9.0;
  const double scale = 0.5 * M_PI / std::expm1(k);
  auto integrand = [&](double u, double phi, bool* valid) {
    const double theta = scale * std::expm1(k * u);
    const Vec3 h = dir(theta, phi);
    const double wo_h = dot(wo, h);
    const Vec3 wi = reflect(wo, h);
    *valid = wo_h > 0 && wi.z > 0;
    if (!*valid) return 0.0;
    const double jac = std::sin(theta) * scale * k * std::exp(k * u) * 4.0 * wo_h;
    return g(wo, wi, h) * jac;
  };
  auto line = [&](double phi) {
    // Valid for u in [0, u*): find u* by bisection when the far end is invalid.
    bool v;
    double hi = 1.0;
    integrand(1.0, phi, &v);
    if (!v) {
      double lo = 0.0;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        integrand(mid, phi, &v);
        (v ? lo : hi) = mid;
      }
      hi = lo;
    }
    return adaptive_simpson([&](double u) { bool ok; return integrand(u, phi, &ok); }, 0.0, hi, tol);
  };
  return 2.0 * adaptive_simpson(line, 0.0, M_PI, tol);  // symmetric in φ about the plane of wo
}

double integrate_wi(double mu, const std::function<double(Vec3, Vec3)>& g, double tol) {
  const Vec3 wo = dir(std::acos(mu), 0.0);
  return 2.0 * adaptive_simpson([&](double phi) {
    return adaptive_simpson([&](double theta) {
      const Vec3 wi = dir(theta, phi);
      return g(wo, wi) * std::sin(theta);
    }, 0.0, 0.5 * M_PI, tol);
  }, 0.0, M_PI, tol);
}

double average(const double* e) { return exact_average(e); }

struct Tables {
  double spec[kEnergyRows][kEnergyMu][2];
  double diff[kEnergyRows][kEnergyMu];
  double diff_norm[kEnergyRows];
  double diffw[kEnergyRows][kEnergyMu][3];
  double ss[kEnergyRows][kEnergyMu];
  double ss_norm[kEnergyRows];
  double ssw[kEnergyRows][kEnergyMu][3];
  double coat[kEnergyRows][kEnergyMu];
  double sheen[kEnergyMu];
  double sheenw[kEnergyRows][kEnergyMu][2];
  double diffsh[kEnergyRows][kEnergyMu][3];
  double sssh[kEnergyRows][kEnergyMu][3];
  double charlie_area[kEnergyRows][kEnergyMu];
  double charlie_e[kEnergyRows][kEnergyMu];
};

// A diffuse shape g(wo, wi) (without ρ/π): its albedo at each node, normalised so that the
// largest is 1 (the factor goes to *norm), and the normalised lobe's albedo weighted by E_S(μi),
// (E − E_S)(μi) and 1 − E(μi).
void diffuse_tables(const std::function<double(Vec3, Vec3)>& g, const AlbedoCurve& ce, const AlbedoCurve& ces,
                    const AlbedoCurve& csh, double tol, double* e, double* norm, double (*w)[3], double (*wsh)[3]) {
  double emax = 0;
  for (int k = 0; k < kEnergyMu; ++k) {
    e[k] = integrate_wi(node_mu(k), [&](Vec3 wo, Vec3 wi) { return g(wo, wi) * kInvPi * wi.z; }, tol);
    emax = std::max(emax, e[k]);
  }
  *norm = 1.0 / emax;
  for (int k = 0; k < kEnergyMu; ++k) {
    e[k] /= emax;
    auto weighted = [&](const std::function<double(float)>& f) {
      return integrate_wi(node_mu(k), [&](Vec3 wo, Vec3 wi) { return *norm * g(wo, wi) * kInvPi * wi.z * f(wi.z); }, tol);
    };
    w[k][0] = weighted([&](float m) { return double(ces.at(m)); });
    w[k][1] = weighted([&](float m) { return double(ce.at(m)) - ces.at(m); });
    w[k][2] = weighted([&](float m) { return 1.0 - ce.at(m); });
    // The same weighted by the sheen layer's albedo E_sh(μi) above the lobe (facet/bsdf/energy_tables.h).
    wsh[k][0] = weighted([&](float m) { return double(csh.at(m)); });
    wsh[k][1] = weighted([&](float m) { return double(csh.at(m)) * ces.at(m); });
    wsh[k][2] = weighted([&](float m) { return double(csh.at(m)) * (double(ce.at(m)) - ces.at(m)); });
  }
}

// KHR_materials_sheen's fibre lobe (sheen.h): P(μ) exactly, then its albedo E(μ) with P read
// from the float nodes as the library reads them.
void compute_charlie(Tables& t, double tol) {
  const auto rule = [&](const std::function<double(double)>& f, double a, double b) { return adaptive_simpson(f, a, b, tol, 64); };
  for (int r = 0; r < kEnergyRows; ++r) {
    const float alpha = charlie_alpha(float(energy::roughness_of_row(r)));
    float p[kEnergyMu];
    for (int k = 0; k < kEnergyMu; ++k) {
      t.charlie_area[r][k] = charlie_projected_area(node_mu(k), alpha, rule);
      p[k] = float(t.charlie_area[r][k]);
    }
    const AlbedoCurve area = AlbedoCurve::from_nodes(p, 0);
    for (int k = 0; k < kEnergyMu; ++k)
      t.charlie_e[r][k] = integrate_wi(node_mu(k), [&](Vec3 wo, Vec3 wi) {
        return double(charlie_lobe(wo, wi, alpha, area.at(wo.z), area.at(wi.z))) * wi.z;
      }, tol);
  }
}

void compute(Tables& t, double tol) {
  compute_charlie(t, tol);
  // The sheen albedo first: the diffuse shapes' tables are weighted by it.
  for (int k = 0; k < kEnergyMu; ++k)
    t.sheen[k] = integrate_wi(node_mu(k), [&](Vec3 wo, Vec3 wi) {
      return double(schlick_weight(half_vector(wo, wi).cos_d)) * wi.z;
    }, tol);
  float sh_node[kEnergyMu];
  for (int k = 0; k < kEnergyMu; ++k) sh_node[k] = float(t.sheen[k]);
  const AlbedoCurve csh = AlbedoCurve::from_nodes(sh_node, 0);
  for (int r = 0; r < kEnergyRows; ++r) {
    const double rough = energy::roughness_of_row(r);
    const float alpha = alpha_from_roughness(float(rough));
    const float gloss = float(r) / (kEnergyRows - 1);
    const float a_cc = clearcoat_alpha(gloss);
    for (int k = 0; k < kEnergyMu; ++k) {
      const double mu = node_mu(k);
      double e_s = 0;
      t.spec[r][k][0] = integrate_h(mu, [&](Vec3 wo, Vec3 wi, Vec3 h) {
        return double(D_gtr2(h, alpha)) * V_correlated(wo, wi, alpha, alpha) * wi.z;
      }, tol);
      e_s = integrate_h(mu, [&](Vec3 wo, Vec3 wi, Vec3 h) {
        return double(D_gtr2(h, alpha)) * V_correlated(wo, wi, alpha, alpha) * wi.z * schlick_weight(dot(wi, h));
      }, tol);
      t.spec[r][k][1] = e_s;
      t.coat[r][k] = integrate_h(mu, [&](Vec3 wo, Vec3 wi, Vec3 h) {
        return double(D_gtr1(h, a_cc)) * V_correlated(wo, wi, 0.25f, 0.25f) * wi.z * F_schlick(0.04f, dot(wi, h));
      }, tol);
    }
    // The two diffuse shapes, each normalised to a largest albedo of 1, and their albedos weighted
    // by the specular tables' functions of μi (as the library interpolates them).
    float e_node[kEnergyMu], es_node[kEnergyMu];
    for (int k = 0; k < kEnergyMu; ++k) e_node[k] = float(t.spec[r][k][0]), es_node[k] = float(t.spec[r][k][1]);
    const AlbedoCurve ce = AlbedoCurve::from_nodes(e_node, 0), ces = AlbedoCurve::from_nodes(es_node, 0);
    const auto oren_nayar = [&](Vec3 wo, Vec3 wi) { return double(fon_factor(wo, wi, float(rough))); };
    const auto subsurface = [&](Vec3 wo, Vec3 wi) {
      return double(hk_subsurface_factor(wi.z, wo.z, half_vector(wo, wi).cos_d, float(rough)));
    };
    diffuse_tables(oren_nayar, ce, ces, csh, tol, t.diff[r], &t.diff_norm[r], t.diffw[r], t.diffsh[r]);
    diffuse_tables(subsurface, ce, ces, csh, tol, t.ss[r], &t.ss_norm[r], t.ssw[r], t.sssh[r]);
    // The sheen lobe weighted by the specular tables' E(μi) and E_S(μi) at this roughness.
    for (int k = 0; k < kEnergyMu; ++k)
      for (int c = 0; c < 2; ++c)
        t.sheenw[r][k][c] = integrate_wi(node_mu(k), [&](Vec3 wo, Vec3 wi) {
          return double(schlick_weight(half_vector(wo, wi).cos_d)) * wi.z * (c == 0 ? ce.at(wi.z) : ces.at(wi.z));
        }, tol);
  }
}

// ---- anisotropic GGX -----------------------------------------------------------------------------
// E(wo) and E_S(wo) for αx, αy = anisotropic_alphas(r, anisotropic), by the visible-normal form
//   E(wo) = ∫ G2(wo, wi)/G1(wo) dD_wo(m),   wi = reflect(wo, m),
// whose integrand is bounded by 1 and continuous (G2 → 0 as wi reaches the horizon), integrated
// with a product Gauss–Legendre rule on the unit square of sample_vndf_ggx's inputs.

void aniso_albedo(Vec3 wo, AlphaXY a, const GaussLegendre& q, double* e, double* es) {
  const float lo = lambda_ggx(wo, a.x, a.y);
  double s0 = 0, s1 = 0;
  const int n = int(q.x.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3 m = sample_vndf_ggx(wo, a.x, a.y, {float(q.x[i]), float(q.x[j])});
      const Vec3 wi = reflect(wo, m);
      if (wi.z <= 0) continue;
      const double g = q.w[i] * q.w[j] * (1.0 + lo) / (1.0 + lo + lambda_ggx(wi, a.x, a.y));
      s0 += g;
      s1 += g * schlick_weight(dot(wo, m));
    }
  *e = s0, *es = s1;
}

// Column j of a row sits at q_j = j/(kAnisoT − 1), q = ln(α(φ)/αy) / ln(αx/αy) where the projected
// roughness α(φ) = √(αx² cos²φ + αy² sin²φ) lies between αy and αx on a log scale, which is what
// the albedo depends on most smoothly: in φ it changes within a few degrees of φ = 90° at a 10:1
// aspect. With ρ = αy/αx and A = α(φ)/αx = ρ^(1 − q): cos²φ = (A² − ρ²)/(1 − ρ²).
double aniso_cos2(double q, double rho) {
  if (rho >= 1) return q;
  const double a = std::pow(rho, 1 - q);
  return std::clamp((a * a - rho * rho) / (1 - rho * rho), 0.0, 1.0);
}
double aniso_q(double c2, double rho) {
  if (rho >= 1) return c2;
  return std::clamp(std::log(std::sqrt(c2 + rho * rho * (1 - c2)) / rho) / std::log(1 / rho), 0.0, 1.0);
}
Vec3 aniso_dir(int k, int j, double rho) {
  const double mu = node_mu(k), s = std::sqrt(1 - mu * mu), t = aniso_cos2(double(j) / (kAnisoT - 1), rho);
  return {float(s * std::sqrt(t)), float(s * std::sqrt(1 - t)), float(mu)};
}

// The φ-average weights of the columns, w_j = (2/π)∫₀^{π/2} hat_j(q(φ)) dφ, by Simpson's rule.
void aniso_column_weights(double rho, double* w) {
  for (int j = 0; j < kAnisoT; ++j) w[j] = 0;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    const double phi = 0.5 * M_PI * i / n, c2 = std::cos(phi) * std::cos(phi);
    const double y = aniso_q(c2, rho) * (kAnisoT - 1);
    const int j = std::min(int(y), kAnisoT - 2);
    const double f = y - j, sw = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    w[j] += sw * (1 - f), w[j + 1] += sw * f;
  }
  for (int j = 0; j < kAnisoT; ++j) w[j] *= 1.0 / (3.0 * n);  // (2/π)·(h/3), h = (π/2)/n
}

// The aspect ratio αy/αx of an anisotropic row (Burley: aspect² = 1 − 0.9 anisotropic).
double aniso_rho(int an) { return 1.0 - 0.9 * energy::anisotropic_of_row(an); }

struct AnisoTables {
  std::vector<float> e;     // [an][r][k][j][2]
  std::vector<double> avg;  // [an][r][j][2]: each column's average over μ
  double error = 0;         // largest change against a rule of twice the order, on a subset
};

size_t aniso_index(int an, int r, int k, int j) {
  return ((size_t(an) * kEnergyRows + r) * kEnergyMu + k) * kAnisoT + j;
}

AnisoTables compute_aniso(int order) {
  AnisoTables t;
  t.e.resize(aniso_index(kAnisoRows, 0, 0, 0) * 2);
  t.avg.resize(size_t(kAnisoRows) * kEnergyRows * kAnisoT * 2);
  const GaussLegendre q(order), q2(2 * order);
  const unsigned nthreads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<double> errors(nthreads, 0.0);
  std::vector<std::thread> pool;
  for (unsigned tid = 0; tid < nthreads; ++tid)
    pool.emplace_back([&, tid] {
      for (int row = int(tid); row < kAnisoRows * kEnergyRows; row += int(nthreads)) {
        const int an = row / kEnergyRows, r = row % kEnergyRows;
        const AlphaXY a = anisotropic_alphas(float(energy::roughness_of_row(r)), float(energy::anisotropic_of_row(an)));
        const double rho = double(a.y) / a.x;
        for (int k = 0; k < kEnergyMu; ++k)
          for (int j = 0; j < kAnisoT; ++j) {
            double e, es;
            // At the pole, and for an isotropic row, every column is the same direction's value.
            if ((k == kEnergyMu - 1 || an == 0) && j > 0) {
              e = t.e[aniso_index(an, r, k, 0) * 2], es = t.e[aniso_index(an, r, k, 0) * 2 + 1];
            } else {
              aniso_albedo(aniso_dir(k, j, rho), a, q, &e, &es);
              if (k % 5 == 2 && j % 4 == 1 && r % 3 == 0) {
                double e2, es2;
                aniso_albedo(aniso_dir(k, j, rho), a, q2, &e2, &es2);
                errors[tid] = std::max({errors[tid], std::abs(e2 - e), std::abs(es2 - es)});
              }
            }
            t.e[aniso_index(an, r, k, j) * 2] = float(e), t.e[aniso_index(an, r, k, j) * 2 + 1] = float(es);
          }
        for (int j = 0; j < kAnisoT; ++j)
          for (int c = 0; c < 2; ++c) {
            double col[kEnergyMu];
            for (int k = 0; k < kEnergyMu; ++k) col[k] = t.e[aniso_index(an, r, k, j) * 2 + c];
            t.avg[((size_t(an) * kEnergyRows + r) * kAnisoT + j) * 2 + c] = exact_average(col);
          }
      }
    });
  for (auto& th : pool) th.join();
  t.error = *std::max_element(errors.begin(), errors.end());
  return t;
}

// The rough dielectric's single-scattering flux albedo at wo (dielectric.h): Gauss–Legendre over
// the visible-normal sampler's unit square, where the integrand is bounded (it is the sample's
// flux weight) and smooth but for the kinks of total internal reflection and the horizon.
double dielectric_albedo(Vec3 wo, float alpha, float eta, const GaussLegendre& q) {
  double sum = 0;
  const int n = int(q.x.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3 m = sample_vndf_ggx(wo, alpha, alpha, {float(q.x[i]), float(q.x[j])});
      sum += q.w[i] * q.w[j] * dielectric_albedo_sample(wo, m, alpha, eta, false);
    }
  return sum;
}

struct DielectricTables {
  std::vector<double> e;    // [r][ior][side][k]
  std::vector<double> avg;  // [r][ior][side]
  double error = 0;
};

DielectricTables compute_dielectric(int order) {
  using energy::kDielEta;
  DielectricTables t;
  t.e.resize(size_t(kEnergyRows) * kDielEta * 2 * kEnergyMu);
  t.avg.resize(size_t(kEnergyRows) * kDielEta * 2);
  const GaussLegendre q(order), q2(2 * order);
  const unsigned nthreads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<double> errors(nthreads, 0.0);
  std::vector<std::thread> pool;
  for (unsigned tid = 0; tid < nthreads; ++tid)
    pool.emplace_back([&, tid] {
      for (int row = int(tid); row < kEnergyRows * kDielEta * 2; row += int(nthreads)) {
        const int r = row / (kDielEta * 2), ei = (row / 2) % kDielEta, side = row % 2;
        const float alpha = alpha_from_roughness(float(energy::roughness_of_row(r)));
        const float ior = float(energy::ior_of_row(ei)), eta = side ? 1 / ior : ior;
        double* e = &t.e[size_t(row) * kEnergyMu];
        for (int k = 0; k < kEnergyMu; ++k) {
          const double mu = node_mu(k);
          const Vec3 wo{float(std::sqrt(1 - mu * mu)), 0.0f, float(mu)};
          e[k] = dielectric_albedo(wo, alpha, eta, q);
          if (k % 6 == 3 && ei % 5 == 1 && r % 4 == 0)
            errors[tid] = std::max(errors[tid], std::abs(dielectric_albedo(wo, alpha, eta, q2) - e[k]));
        }
        t.avg[size_t(row)] = exact_average(e);
      }
    });
  for (auto& th : pool) th.join();
  t.error = *std::max_element(errors.begin(), errors.end());
  return t;
}

void print_row(std::FILE* f, const double* v, int n) {
  for (int i = 0; i < n; ++i) std::fprintf(f, "%s%#.9gf", i ? ", " : "", v[i]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gen_energy_tables OUTPUT.cpp\n");
    return 2;
  }
  static Tables fine, coarse;
  // The two resolutions run in parallel.
  std::thread other([] { compute(coarse, 1e-5); });
  compute(fine, 1e-6);
  other.join();
  double err = 0;
  for (int r = 0; r < kEnergyRows; ++r)
    for (int k = 0; k < kEnergyMu; ++k) {
      const double e[4] = {std::abs(fine.spec[r][k][0] - coarse.spec[r][k][0]), std::abs(fine.spec[r][k][1] - coarse.spec[r][k][1]),
                           std::abs(fine.coat[r][k] - coarse.coat[r][k]), std::abs(fine.diff[r][k] - coarse.diff[r][k])};
      for (int i = 0; i < 4; ++i)
        if (e[i] > 1e-4 && std::getenv("FACET_GEN_VERBOSE"))
          std::fprintf(stderr, "table %d row %d mu node %d: %.3g vs %.3g\n", i, r, k,
                       i == 0 ? fine.spec[r][k][0] : i == 1 ? fine.spec[r][k][1] : i == 2 ? fine.coat[r][k] : fine.diff[r][k],
                       i == 0 ? coarse.spec[r][k][0] : i == 1 ? coarse.spec[r][k][1] : i == 2 ? coarse.coat[r][k] : coarse.diff[r][k]);
      err = std::max({err, e[0], e[1], e[2], e[3]});
    }
  for (int k = 0; k < kEnergyMu; ++k) err = std::max(err, std::abs(fine.sheen[k] - coarse.sheen[k]));
  for (int r = 0; r < kEnergyRows; ++r)
    for (int k = 0; k < kEnergyMu; ++k)
      for (int i = 0; i < 3; ++i)
        err = std::max({err, std::abs(fine.diffw[r][k][i] - coarse.diffw[r][k][i]), std::abs(fine.ssw[r][k][i] - coarse.ssw[r][k][i]),
                        std::abs(fine.ss[r][k] - coarse.ss[r][k])});
  for (int r = 0; r < kEnergyRows; ++r)
    for (int k = 0; k < kEnergyMu; ++k) {
      for (int i = 0; i < 3; ++i)
        err = std::max({err, std::abs(fine.diffsh[r][k][i] - coarse.diffsh[r][k][i]), std::abs(fine.sssh[r][k][i] - coarse.sssh[r][k][i])});
      for (int i = 0; i < 2; ++i) err = std::max(err, std::abs(fine.sheenw[r][k][i] - coarse.sheenw[r][k][i]));
    }
  for (int r = 0; r < kEnergyRows; ++r)
    for (int k = 0; k < kEnergyMu; ++k)
      err = std::max({err, std::abs(fine.charlie_area[r][k] - coarse.charlie_area[r][k]), std::abs(fine.charlie_e[r][k] - coarse.charlie_e[r][k])});
  const AnisoTables aniso = compute_aniso(64);
  const DielectricTables diel = compute_dielectric(64);

  const std::string tmp = std::string(argv[1]) + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "gen_energy_tables: cannot write %s\n", tmp.c_str());
    return 1;
  }
  std::fprintf(f, "// Generated by tools/gen_energy_tables.cpp — do not edit.\n");
  std::fprintf(f, "// Largest difference between quadrature at two resolutions: %.3g.\n", err);
  std::fprintf(f, "#include \"facet/bsdf/energy_tables.h\"\n\nnamespace facet::energy {\n\n");
  std::fprintf(f, "const double kQuadratureError = %.3g;\n", err);
  std::fprintf(f, "const double kAnisoQuadratureError = %.3g;\n", aniso.error);
  std::fprintf(f, "const double kDielectricQuadratureError = %.3g;\n\n", diel.error);
  std::fprintf(f, "const float kSpec[kEnergyRows][kEnergyMu][2] = {\n");
  for (int r = 0; r < kEnergyRows; ++r) {
    std::fprintf(f, "  {");
    for (int k = 0; k < kEnergyMu; ++k) std::fprintf(f, "%s{%#.9gf, %#.9gf}", k ? ", " : "", fine.spec[r][k][0], fine.spec[r][k][1]);
    std::fprintf(f, "},\n");
  }
  std::fprintf(f, "};\n\nconst float kSpecAvg[kEnergyRows][2] = {\n");
  for (int r = 0; r < kEnergyRows; ++r) {
    double e0[kEnergyMu], e1[kEnergyMu];
    for (int k = 0; k < kEnergyMu; ++k) e0[k] = fine.spec[r][k][0], e1[k] = fine.spec[r][k][1];
    std::fprintf(f, "  {%#.9gf, %#.9gf},\n", average(e0), average(e1));
  }
  auto table2 = [&](const char* name, double (&t)[kEnergyRows][kEnergyMu]) {
    std::fprintf(f, "};\n\nconst float %s[kEnergyRows][kEnergyMu] = {\n", name);
    for (int r = 0; r < kEnergyRows; ++r) {
      std::fprintf(f, "  {");
      print_row(f, t[r], kEnergyMu);
      std::fprintf(f, "},\n");
    }
  };
  auto averages = [&](const char* name, double (&t)[kEnergyRows][kEnergyMu]) {
    std::fprintf(f, "};\n\nconst float %s[kEnergyRows] = {\n", name);
    for (int r = 0; r < kEnergyRows; ++r) std::fprintf(f, "  %#.9gf,\n", average(t[r]));
  };
  table2("kDiff", fine.diff);
  averages("kDiffAvg", fine.diff);
  std::fprintf(f, "};\n\nconst float kDiffNorm[kEnergyRows] = {\n");
  for (int r = 0; r < kEnergyRows; ++r) std::fprintf(f, "  %#.9gf,\n", fine.diff_norm[r]);
  table2("kCharlieArea", fine.charlie_area);
  averages("kCharlieAreaAvg", fine.charlie_area);
  table2("kCharlieE", fine.charlie_e);
  averages("kCharlieEAvg", fine.charlie_e);
  table2("kCoat", fine.coat);
  averages("kCoatAvg", fine.coat);
  std::fprintf(f, "};\n\nconst float kDiffW[kEnergyRows][kEnergyMu][3] = {\n");
  for (int r = 0; r < kEnergyRows; ++r) {
    std::fprintf(f, "  {");
    for (int k = 0; k < kEnergyMu; ++k)
      std::fprintf(f, "%s{%#.9gf, %#.9gf, %#.9gf}", k ? ", " : "", fine.diffw[r][k][0], fine.diffw[r][k][1], fine.diffw[r][k][2]);
    std::fprintf(f, "},\n");
  }
  std::fprintf(f, "};\n\nconst float kSSW[kEnergyRows][kEnergyMu][3] = {\n");
  for (int r = 0; r < kEnergyRows; ++r) {
    std::fprintf(f, "  {");
    for (int k = 0; k < kEnergyMu; ++k)
      std::fprintf(f, "%s{%#.9gf, %#.9gf, %#.9gf}", k ? ", " : "", fine.ssw[r][k][0], fine.ssw[r][k][1], fine.ssw[r][k][2]);
    std::fprintf(f, "},\n");
  }
  table2("kSS", fine.ss);
  averages("kSSAvg", fine.ss);
  std::fprintf(f, "};\n\nconst float kSSNorm[kEnergyRows] = {\n");
  for (int r = 0; r < kEnergyRows; ++r) std::fprintf(f, "  %#.9gf,\n", fine.ss_norm[r]);
  std::fprintf(f, "};\n\nconst float kSheen[kEnergyMu] = {");
  print_row(f, fine.sheen, kEnergyMu);
  std::fprintf(f, "};\n\nconst float kSheenAvg = %#.9gf;\n\n", average(fine.sheen));
  std::fprintf(f, "const float kCoatMax[kEnergyRows] = {\n");
  for (int r = 0; r < kEnergyRows; ++r) std::fprintf(f, "  %#.9gf,\n", *std::max_element(fine.coat[r], fine.coat[r] + kEnergyMu));
  auto channels = [&](const char* name, const auto& t, int n) {
    std::fprintf(f, "};\n\nconst float %s[kEnergyRows][kEnergyMu][%d] = {\n", name, n);
    for (int r = 0; r < kEnergyRows; ++r) {
      std::fprintf(f, "  {");
      for (int k = 0; k < kEnergyMu; ++k) {
        std::fprintf(f, "%s{", k ? ", " : "");
        print_row(f, t[r][k], n);
        std::fprintf(f, "}");
      }
      std::fprintf(f, "},\n");
    }
  };
  channels("kSheenW", fine.sheenw, 2);
  channels("kDiffWSh", fine.diffsh, 3);
  channels("kSSWSh", fine.sssh, 3);
  std::fprintf(f, "};\n\nconst float kAnisoColumnWeight[kAnisoRows][kAnisoT] = {\n");
  for (int an = 0; an < kAnisoRows; ++an) {
    double colw[kAnisoT];
    aniso_column_weights(aniso_rho(an), colw);
    std::fprintf(f, "  {");
    print_row(f, colw, kAnisoT);
    std::fprintf(f, "},\n");
  }
  std::fprintf(f, "};\n\nconst float kSpecAniso[kAnisoRows][kEnergyRows][kEnergyMu][kAnisoT][2] = {\n");
  for (int an = 0; an < kAnisoRows; ++an) {
    std::fprintf(f, " {\n");
    for (int r = 0; r < kEnergyRows; ++r) {
      std::fprintf(f, "  {");
      for (int k = 0; k < kEnergyMu; ++k) {
        std::fprintf(f, "%s{", k ? ",\n   " : "");
        for (int j = 0; j < kAnisoT; ++j) {
          const size_t i = aniso_index(an, r, k, j) * 2;
          std::fprintf(f, "%s{%#.7gf, %#.7gf}", j ? ", " : "", aniso.e[i], aniso.e[i + 1]);
        }
        std::fprintf(f, "}");
      }
      std::fprintf(f, "},\n");
    }
    std::fprintf(f, " },\n");
  }
  std::fprintf(f, "};\n\nconst float kSpecAnisoColumnAvg[kAnisoRows][kEnergyRows][kAnisoT][2] = {\n");
  for (int an = 0; an < kAnisoRows; ++an) {
    std::fprintf(f, " {\n");
    for (int r = 0; r < kEnergyRows; ++r) {
      std::fprintf(f, "  {");
      for (int j = 0; j < kAnisoT; ++j) {
        const size_t i = ((size_t(an) * kEnergyRows + r) * kAnisoT + j) * 2;
        std::fprintf(f, "%s{%#.9gf, %#.9gf}", j ? ", " : "", aniso.avg[i], aniso.avg[i + 1]);
      }
      std::fprintf(f, "},\n");
    }
    std::fprintf(f, " },\n");
  }
  std::fprintf(f, "};\n\nconst float kDielectric[kEnergyRows][kDielEta][2][kEnergyMu] = {\n");
  for (int r = 0; r < kEnergyRows; ++r) {
    std::fprintf(f, " {");
    for (int ei = 0; ei < energy::kDielEta; ++ei) {
      std::fprintf(f, "%s{", ei ? ",\n  " : "");
      for (int side = 0; side < 2; ++side) {
        std::fprintf(f, "%s{", side ? ", " : "");
        print_row(f, &diel.e[((size_t(r) * energy::kDielEta + ei) * 2 + side) * kEnergyMu], kEnergyMu);
        std::fprintf(f, "}");
      }
      std::fprintf(f, "}");
    }
    std::fprintf(f, "},\n");
  }
  std::fprintf(f, "};\n\nconst float kDielectricAvg[kEnergyRows][kDielEta][2] = {\n");
  for (int r = 0; r < kEnergyRows; ++r) {
    std::fprintf(f, "  {");
    for (int ei = 0; ei < energy::kDielEta; ++ei) {
      const size_t i = (size_t(r) * energy::kDielEta + ei) * 2;
      std::fprintf(f, "%s{%#.9gf, %#.9gf}", ei ? ", " : "", diel.avg[i], diel.avg[i + 1]);
    }
    std::fprintf(f, "},\n");
  }
  std::fprintf(f, "};\n\n}  // namespace facet::energy\n");
  if (std::fclose(f) != 0 || std::rename(tmp.c_str(), argv[1]) != 0) {
    std::fprintf(stderr, "gen_energy_tables: cannot write %s\n", argv[1]);
    return 1;
  }
  std::fprintf(stderr, "gen_energy_tables: %s (quadrature error %.3g, anisotropic %.3g, dielectric %.3g)\n", argv[1], err, aniso.error,
               diel.error);
  return 0;
}
