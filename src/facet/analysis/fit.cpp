// facet/analysis/fit.cpp — see fit.h.
#include "facet/analysis/fit.h"

#include "facet/bsdf/bsdf.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <ceres/ceres.h>
#pragma GCC diagnostic pop

#include "facet/math/numeric.h"
#include "facet/parallel.h"
#include "facet/sampling/pcg32.h"

namespace facet {

namespace {

struct Bin {
  Vec3 wo, wi;
  Rgb f;  // measured
};

// The bins: every valid MERL bin is a candidate; K of them are drawn without replacement (a fixed
// seed), which keeps MERL's own density (θh dense near the specular peak).
std::vector<Bin> choose_bins(const MerlBrdf& m, int count, uint64_t seed) {
  std::vector<Bin> all;
  for (int ih = 0; ih < MerlBrdf::kThetaH; ++ih)
    for (int id = 0; id < MerlBrdf::kThetaD; ++id)
      for (int ip = 0; ip < MerlBrdf::kPhiD; ip += 2) {  // φd is smooth: every other bin
        Bin b;
        if (!MerlBrdf::bin_centre(ih, id, ip, &b.wo, &b.wi)) continue;
        if (m.raw(ih, id, ip, 0) < 0 || m.raw(ih, id, ip, 1) < 0 || m.raw(ih, id, ip, 2) < 0) continue;
        b.f = m.eval(b.wo, b.wi);
        all.push_back(b);
      }
  Pcg32 rng(seed, 0x666974ULL);
  const size_t k = std::min(all.size(), size_t(std::max(1, count)));
  for (size_t i = 0; i < k; ++i) std::swap(all[i], all[i + rng.next_u32() % uint32_t(all.size() - i)]);
  all.resize(k);
  return all;
}

using Params = std::array<double, kMaterialParamCount>;

DisneyMaterial to_material(const Params& p) {
  DisneyMaterial m;
  for (MaterialParam q : all_params()) set_param(m, q, float(std::clamp(p[size_t(q)], 0.0, 1.0)));
  return m;
}

// Which parameters move, and how the solver's variables u map to them. In the `Unbounded` form a
// free parameter is p = (1 + sin u) / 2 and the solver needs no bounds; in the `Bounded` form
// p = u with Ceres' bounds [0, 1]. A fixed parameter is p = u, held constant, in both.
struct Mapping {
  enum Form { Unbounded, Bounded };
  std::array<bool, kMaterialParamCount> free{};
  Form form = Unbounded;
  Params to_params(const double* u) const {
    Params p;
    for (size_t i = 0; i < p.size(); ++i) p[i] = free[i] && form == Unbounded ? 0.5 + 0.5 * std::sin(u[i]) : u[i];
    return p;
  }
  Params to_variables(const Params& p) const {
    Params u;
    for (size_t i = 0; i < p.size(); ++i)
      u[i] = free[i] && form == Unbounded ? std::asin(std::clamp(2 * p[i] - 1, -1.0, 1.0)) : p[i];
    return u;
  }
};

struct LogCosineResiduals {
  const std::vector<Bin>* bins;
  BrdfOptions options;
  Mapping mapping;
  bool operator()(const double* u, double* r) const {
    const AnyBrdf brdf(DisneyBrdf(to_material(mapping.to_params(u)), options));
    for (size_t i = 0; i < bins->size(); ++i) {
      const Bin& b = (*bins)[i];
      const Rgb f = brdf.eval(b.wo, b.wi);
      for (int c = 0; c < 3; ++c) r[3 * i + size_t(c)] = std::log1p(double(b.wi.z) * f[c]) - std::log1p(double(b.wi.z) * b.f[c]);
    }
    return true;
  }
};

// One Levenberg–Marquardt solve from `p` (updated in place); returns Ceres' cost, ½ Σ r².
// The derivatives are central differences with a relative step of 10⁻³: the BRDF is evaluated in
// float, so Ceres' default step (10⁻⁶) leaves ~10 % rounding noise in the Jacobian and the solver
// stalls early; at 10⁻³ the rounding error is ~10⁻⁴ and the truncation error ~10⁻⁶.
double solve(Params& p, const std::vector<Bin>& bins, const BrdfOptions& options, const Mapping& mapping,
             int max_iterations, int* iterations) {
  ceres::NumericDiffOptions diff;
  diff.relative_step_size = 1e-3;
  Params u = mapping.to_variables(p);
  ceres::Problem problem;
  auto* cost = new ceres::NumericDiffCostFunction<LogCosineResiduals, ceres::CENTRAL, ceres::DYNAMIC, kMaterialParamCount>(
      new LogCosineResiduals{&bins, options, mapping}, ceres::TAKE_OWNERSHIP, int(3 * bins.size()), diff);
  problem.AddResidualBlock(cost, nullptr, u.data());
  std::vector<int> constant;
  for (int i = 0; i < kMaterialParamCount; ++i) {
    if (!mapping.free[size_t(i)]) {
      constant.push_back(i);
    } else if (mapping.form == Mapping::Bounded) {
      problem.SetParameterLowerBound(u.data(), i, 0.0);
      problem.SetParameterUpperBound(u.data(), i, 1.0);
    }
  }
  if (!constant.empty()) problem.SetManifold(u.data(), new ceres::SubsetManifold(kMaterialParamCount, constant));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (iterations) *iterations += int(summary.iterations.size());
  p = mapping.to_params(u.data());
  return summary.final_cost;
}

}  // namespace

int64_t fit_work(const FitOptions& opt) {
  return int64_t(std::max(1, opt.starts)) + 4 * int64_t(std::min(std::max(1, opt.starts), std::max(1, opt.refine)));
}

FitResult fit_measured(const MerlBrdf& measured, const FitOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Bin> bins = choose_bins(measured, opt.bins, opt.seed);
  // The survey uses the first few hundred of the (already shuffled) bins.
  const std::vector<Bin> survey_bins(bins.begin(), bins.begin() + std::ptrdiff_t(std::min(bins.size(), size_t(std::max(1, opt.survey_bins)))));

  // A first guess of the base colour: the measured reflectance far from the specular peak
  // (θh > 40°), f·π, clamped to [0.05, 0.95] — a start on a bound is a stationary point of the
  // sine mapping, and would never move.
  Rgb diffuse_guess(0.5f);
  Rgb sum(0.0f);
  int n_diffuse = 0;
  const float cos_40 = std::cos(40.0f * kPi / 180.0f);
  for (const Bin& b : bins) {
    if (normalize(b.wo + b.wi).z < cos_40) sum += b.f * kPi, ++n_diffuse;
  }
  if (n_diffuse > 0) diffuse_guess = sum / float(n_diffuse);

  Mapping mapping;
  mapping.free.fill(true);
  mapping.free[size_t(MaterialParam::anisotropic)] = false;  // MERL data is isotropic
  for (const auto& [q, v] : opt.fixed) mapping.free[size_t(q)] = false;

  // The starting points. The first five are structured (dielectric / metal × smooth / rough, and a
  // middle one; every other parameter at 0.5); the rest draw every free parameter but the base
  // colour uniformly in [0.05, 0.95]. The base colour always starts at the guess.
  Pcg32 rng(opt.seed, 0x7374617274ULL);
  const double structured[][2] = {{0.1, 0.25}, {0.1, 0.65}, {0.9, 0.25}, {0.9, 0.65}, {0.5, 0.45}};
  std::vector<Params> starts;
  for (int k = 0; k < std::max(1, opt.starts); ++k) {
    Params p;
    p.fill(0.5);
    if (k < 5) {
      p[size_t(MaterialParam::metallic)] = structured[k][0];
      p[size_t(MaterialParam::roughness)] = structured[k][1];
    } else {
      for (double& v : p) v = 0.05 + 0.9 * double(rng.next_float());
    }
    for (int c = 0; c < 3; ++c) p[size_t(MaterialParam::base_color_r) + size_t(c)] = std::clamp(diffuse_guess[c], 0.05f, 0.95f);
    for (const auto& [q, v] : opt.fixed) p[size_t(q)] = v;
    p[size_t(MaterialParam::anisotropic)] = 0;
    starts.push_back(p);
  }

  // Survey: every start, a few iterations on the survey bins, unbounded. Refine: the best few, to
  // convergence on every bin, unbounded, then polished with bounds (see fit.h).
  // The starts are independent, so they run in parallel; each is solved on one thread, and the
  // result does not depend on the thread count.
  std::vector<std::pair<double, size_t>> ranked(starts.size());
  parallel_indices(starts.size(), opt.threads, [&](size_t k) {
    ranked[k] = {solve(starts[k], survey_bins, opt.options, mapping, opt.survey_iterations, nullptr), k};
    if (opt.progress) ++*opt.progress;
  });
  std::sort(ranked.begin(), ranked.end());

  Mapping bounded = mapping;
  bounded.form = Mapping::Bounded;
  FitResult best;
  best.starts = int(starts.size());
  double best_cost = std::numeric_limits<double>::infinity();
  const size_t n_refine = std::min(ranked.size(), size_t(std::max(1, opt.refine)));
  std::vector<Params> refined(n_refine);
  std::vector<double> costs(n_refine);
  std::vector<int> iterations(n_refine, 0);
  parallel_indices(n_refine, opt.threads, [&](size_t j) {
    refined[j] = starts[ranked[j].second];
    solve(refined[j], bins, opt.options, mapping, opt.max_iterations, &iterations[j]);
    costs[j] = solve(refined[j], bins, opt.options, bounded, opt.max_iterations, &iterations[j]);
    if (opt.progress) *opt.progress += 4;
  });
  for (size_t j = 0; j < n_refine; ++j) {
    if (costs[j] < best_cost) {
      best_cost = costs[j];
      best.material = to_material(refined[j]);
      best.iterations = iterations[j];
    }
  }
  best.rms_log_error = std::sqrt(2 * best_cost / (3.0 * double(bins.size())));  // Ceres' cost is ½ Σ r²
  best.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace facet
