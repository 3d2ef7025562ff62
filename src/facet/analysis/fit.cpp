// facet/analysis/fit.cpp — see fit.h.
#include "facet/analysis/fit.h"

#include "facet/progress.h"

#include "facet/bsdf/bsdf.h"
#include "facet/bsdf/glsl_brdf.h"
#include "facet/error.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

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

// Draws `count` of the candidates without replacement (a fixed seed), which keeps MERL's own
// density (θh dense near the specular peak).
std::vector<FitBin> draw(std::vector<FitBin> all, int count, uint64_t seed) {
  Pcg32 rng(seed, 0x666974ULL);
  const size_t k = std::min(all.size(), size_t(std::max(1, count)));
  for (size_t i = 0; i < k; ++i) std::swap(all[i], all[i + rng.next_u32() % uint32_t(all.size() - i)]);
  all.resize(k);
  return all;
}

// Every other φd bin (φd is smooth) of MERL's parametrisation, at its centre.
template <class F>
void for_each_bin_centre(F&& f) {
  for (int ih = 0; ih < MerlBrdf::kThetaH; ++ih)
    for (int id = 0; id < MerlBrdf::kThetaD; ++id)
      for (int ip = 0; ip < MerlBrdf::kPhiD; ip += 2) {
        FitBin b;
        if (MerlBrdf::bin_centre(ih, id, ip, &b.wo, &b.wi)) f(ih, id, ip, b);
      }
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
  const std::vector<FitBin>* bins;
  BrdfOptions options;
  Mapping mapping;
  bool operator()(const double* u, double* r) const {
    const AnyBrdf brdf(DisneyBrdf(to_material(mapping.to_params(u)), options));
    for (size_t i = 0; i < bins->size(); ++i) {
      const FitBin& b = (*bins)[i];
      const Rgb f = brdf.eval(b.wo, b.wi);
      for (int c = 0; c < 3; ++c) r[3 * i + size_t(c)] = std::log1p(double(b.wi.z) * f[c]) - std::log1p(double(b.wi.z) * b.f[c]);
    }
    return true;
  }
};

// Levenberg–Marquardt on `problem`, one thread, to tight tolerances; returns Ceres' cost, ½ Σ r²,
// and adds the iterations taken to *iterations. Both fits solve through it.
double run_solver(ceres::Problem& problem, int max_iterations, int* iterations) {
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
  return summary.final_cost;
}

// One Levenberg–Marquardt solve from `p` (updated in place); returns Ceres' cost, ½ Σ r².
// The derivatives are central differences with a relative step of 10⁻³: the BRDF is evaluated in
// float, so Ceres' default step (10⁻⁶) leaves ~10 % rounding noise in the Jacobian and the solver
// stalls early; at 10⁻³ the rounding error is ~10⁻⁴ and the truncation error ~10⁻⁶.
double solve(Params& p, const std::vector<FitBin>& bins, const BrdfOptions& options, const Mapping& mapping,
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
  const double final_cost = run_solver(problem, max_iterations, iterations);
  p = mapping.to_params(u.data());
  return final_cost;
}

}  // namespace

std::vector<FitBin> fit_bins(const MerlBrdf& m, int count, uint64_t seed) {
  std::vector<FitBin> all;
  for_each_bin_centre([&](int ih, int id, int ip, FitBin& b) {
    if (m.raw(ih, id, ip, 0) < 0 || m.raw(ih, id, ip, 1) < 0 || m.raw(ih, id, ip, 2) < 0) return;
    b.f = m.eval(b.wo, b.wi);
    all.push_back(b);
  });
  return draw(std::move(all), count, seed);
}

void rotate_about_normal(std::vector<FitBin>& bins, uint64_t seed) {
  Pcg32 rng(seed, 0x726f74ULL);
  for (FitBin& b : bins) {
    const float phi = 2 * kPi * rng.next_float(), c = std::cos(phi), s = std::sin(phi);
    const auto rot = [c, s](Vec3 v) { return Vec3{c * v.x - s * v.y, s * v.x + c * v.y, v.z}; };
    b.wo = rot(b.wo), b.wi = rot(b.wi);
  }
}

std::vector<FitBin> fit_bins(const MerlBrdf::BatchEval& target, int count, uint64_t seed) {
  std::vector<FitBin> all;
  for_each_bin_centre([&](int, int, int, FitBin& b) { all.push_back(b); });
  all = draw(std::move(all), count, seed);
  rotate_about_normal(all, seed);
  std::vector<Vec3> wo(all.size()), wi(all.size());
  std::vector<Rgb> f(all.size());
  for (size_t i = 0; i < all.size(); ++i) wo[i] = all[i].wo, wi[i] = all[i].wi;
  target(wo, wi, f);
  for (size_t i = 0; i < all.size(); ++i) {
    if (!std::isfinite(f[i].r) || !std::isfinite(f[i].g) || !std::isfinite(f[i].b))
      throw InputError(fmt::format("fit: the target BRDF is not finite at wo = ({:.4f}, {:.4f}, {:.4f}), wi = ({:.4f}, {:.4f}, {:.4f})",
                                   wo[i].x, wo[i].y, wo[i].z, wi[i].x, wi[i].y, wi[i].z));
    // A BRDF is not negative; where a target's formula is, the error sees 0 (`facet verify` reports it).
    all[i].f = Rgb(std::max(0.0f, f[i].r), std::max(0.0f, f[i].g), std::max(0.0f, f[i].b));
  }
  return all;
}

int64_t fit_work(const FitOptions& opt) {
  return int64_t(std::max(1, opt.starts)) + 4 * int64_t(std::min(std::max(1, opt.starts), std::max(1, opt.refine)));
}

FitResult fit_measured(const MerlBrdf& measured, const FitOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult r = fit_disney(fit_bins(measured, opt.bins, opt.seed), opt);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

FitResult fit_disney(const std::vector<FitBin>& bins, const FitOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (bins.empty()) throw InputError("fit: no bins to fit");
  // The survey uses the first few hundred of the (already shuffled) bins.
  const std::vector<FitBin> survey_bins(bins.begin(), bins.begin() + std::ptrdiff_t(std::min(bins.size(), size_t(std::max(1, opt.survey_bins)))));

  // A first guess of the base colour: the measured reflectance far from the specular peak
  // (θh > 40°), f·π, clamped to [0.05, 0.95] — a start on a bound is a stationary point of the
  // sine mapping, and would never move.
  Rgb diffuse_guess(0.5f);
  Rgb sum(0.0f);
  int n_diffuse = 0;
  const float cos_40 = std::cos(40.0f * kPi / 180.0f);
  for (const FitBin& b : bins) {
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
    throw_if_cancelled(opt.cancel);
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
    throw_if_cancelled(opt.cancel);
  });
  for (size_t j = 0; j < n_refine; ++j) {
    if (costs[j] < best_cost) {
      best_cost = costs[j];
      best.material = to_material(refined[j]);
      best.iterations = iterations[j];
    }
  }
  best.rms_log_error = std::sqrt(2 * best_cost / (3.0 * double(bins.size())));  // Ceres' cost is ½ Σ r²
  // What the data do not determine: a free parameter whose Jacobian column — the residuals'
  // change per unit of it, central differences of ±0.01 at the fit (one-sided at a bound) — is
  // below 10⁻³ of the largest column's. Its value is then wherever the solver left it.
  {
    Params p{};
    for (MaterialParam q : all_params()) p[size_t(q)] = get_param(best.material, q);
    Mapping plain = mapping;
    plain.form = Mapping::Bounded;  // p = u
    const LogCosineResiduals res{&bins, opt.options, plain};
    std::vector<double> r_plus(3 * bins.size()), r_minus(3 * bins.size());
    std::array<double, kMaterialParamCount> norm{};
    double largest = 0;
    for (MaterialParam q : all_params()) {
      const size_t i = size_t(q);
      if (!mapping.free[i]) continue;
      Params a = p, b = p;
      a[i] = std::min(1.0, p[i] + 0.01), b[i] = std::max(0.0, p[i] - 0.01);
      res(a.data(), r_plus.data());
      res(b.data(), r_minus.data());
      double n2 = 0;
      for (size_t k = 0; k < r_plus.size(); ++k) n2 += (r_plus[k] - r_minus[k]) * (r_plus[k] - r_minus[k]);
      norm[i] = std::sqrt(n2) / (a[i] - b[i]);
      largest = std::max(largest, norm[i]);
    }
    for (MaterialParam q : all_params())
      if (mapping.free[size_t(q)] && !(norm[size_t(q)] >= 1e-3 * largest)) best.undetermined.push_back(q);
  }
  best.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

// ---- a .brdf file's parameters --------------------------------------------------------------------

namespace {

// One unknown: a float parameter, or one channel of a colour, in [lo, hi].
struct FileVar {
  size_t param;
  int channel;
  double lo, hi;
};

struct FileMapping {
  std::vector<FileVar> vars;
  bool bounded = false;
  double value(size_t k, double u) const {
    const FileVar& v = vars[k];
    return bounded ? std::clamp(u, v.lo, v.hi) : v.lo + (v.hi - v.lo) * (0.5 + 0.5 * std::sin(u));
  }
  double variable(size_t k, double p) const {
    const FileVar& v = vars[k];
    return bounded ? p : std::asin(std::clamp(2 * (p - v.lo) / (v.hi - v.lo) - 1, -1.0, 1.0));
  }
};

// The GL state a solve shares: the program, the values of the held parameters, the bins' directions.
struct FileProblem {
  GlslBrdf* glsl;
  std::vector<Rgb> values;  // every parameter; the free ones overwritten per evaluation
  int evaluations = 0;
};

struct FileResiduals {
  FileProblem* problem;
  FileMapping mapping;
  const std::vector<FitBin>* bins;
  std::vector<Vec3> wo, wi;
  mutable std::vector<Rgb> f;
  mutable int non_finite = 0;

  void set(const double* u) const {
    std::vector<Rgb> values = problem->values;
    for (size_t k = 0; k < mapping.vars.size(); ++k)
      values[mapping.vars[k].param][mapping.vars[k].channel] = float(mapping.value(k, u[k]));
    problem->glsl->set_values(values);
  }
  bool operator()(double const* const* u, double* r) const {
    set(u[0]);
    f.resize(bins->size());
    problem->glsl->eval(wo, wi, f);
    ++problem->evaluations;
    non_finite = 0;
    for (size_t i = 0; i < bins->size(); ++i) {
      const FitBin& b = (*bins)[i];
      bool finite = true;
      for (int c = 0; c < 3; ++c) finite = finite && std::isfinite(f[i][c]);
      non_finite += !finite;
      for (int c = 0; c < 3; ++c) {
        // Not finite counts as 0, and so does a negative value (the log needs 1 + cos θi f > 0).
        const double m = finite ? std::max(0.0, double(b.wi.z) * f[i][c]) : 0.0;
        r[3 * i + size_t(c)] = std::log1p(m) - std::log1p(double(b.wi.z) * b.f[c]);
      }
    }
    return true;
  }
};

FileResiduals file_residuals(FileProblem& problem, const FileMapping& mapping, const std::vector<FitBin>& bins) {
  FileResiduals res{&problem, mapping, &bins, {}, {}, {}, 0};
  for (const FitBin& b : bins) res.wo.push_back(b.wo), res.wi.push_back(b.wi);
  return res;
}

// One Levenberg–Marquardt solve from `p` (the free values, updated in place); returns ½ Σ r².
double solve_file(std::vector<double>& p, FileProblem& problem, const FileMapping& mapping, const std::vector<FitBin>& bins,
                  int max_iterations, int* iterations) {
  const size_t n = mapping.vars.size();
  std::vector<double> u(n);
  for (size_t k = 0; k < n; ++k) u[k] = mapping.variable(k, p[k]);
  ceres::NumericDiffOptions diff;
  diff.relative_step_size = 1e-3;  // the GLSL is float, as the Disney fit's BRDF (see solve above)
  auto* cost = new ceres::DynamicNumericDiffCostFunction<FileResiduals, ceres::CENTRAL>(
      new FileResiduals(file_residuals(problem, mapping, bins)), ceres::TAKE_OWNERSHIP, diff);
  cost->AddParameterBlock(int(n));
  cost->SetNumResiduals(int(3 * bins.size()));
  ceres::Problem prob;
  prob.AddResidualBlock(cost, nullptr, u.data());
  if (mapping.bounded)
    for (size_t k = 0; k < n; ++k) {
      prob.SetParameterLowerBound(u.data(), int(k), mapping.vars[k].lo);
      prob.SetParameterUpperBound(u.data(), int(k), mapping.vars[k].hi);
    }
  const double final_cost = run_solver(prob, max_iterations, iterations);
  for (size_t k = 0; k < n; ++k) p[k] = mapping.value(k, u[k]);
  return final_cost;
}

// ½ Σ r² and the non-finite count at the free values p.
double file_cost(const std::vector<double>& p, FileProblem& problem, const FileMapping& mapping, const std::vector<FitBin>& bins,
                 int* non_finite) {
  FileMapping direct = mapping;
  direct.bounded = true;  // p as values
  const FileResiduals res = file_residuals(problem, direct, bins);
  std::vector<double> r(3 * bins.size());
  const double* u = p.data();
  res(&u, r.data());
  if (non_finite) *non_finite = res.non_finite;
  double sum = 0;
  for (double x : r) sum += x * x;
  return 0.5 * sum;
}

}  // namespace

int64_t fit_work(const FileFitOptions& opt) {
  return int64_t(std::max(1, opt.starts)) + 4 * int64_t(std::min(std::max(1, opt.starts), std::max(1, opt.refine)));
}

FileFitResult fit_brdf_file(GlslBrdf& model, const std::vector<FitBin>& bins, const FileFitOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const BrdfFile& file = model.file();
  if (bins.empty()) throw InputError("fit: no bins to fit");
  for (const std::string& name : opt.fixed)
    if (!file.find(name)) throw InputError(fmt::format("{}: --fix {}: the file has no such parameter", file.path, name));
  FileProblem problem{&model, {}, 0};
  FileMapping mapping;
  FileFitResult result;
  for (size_t i = 0; i < file.params.size(); ++i) {
    const BrdfParam& q = file.params[i];
    problem.values.push_back(q.value);
    const bool held = q.type == BrdfParam::Type::boolean || q.min == q.max ||
                      std::find(opt.fixed.begin(), opt.fixed.end(), q.name) != opt.fixed.end();
    if (held) continue;
    result.fitted.push_back(q.name);
    if (q.type == BrdfParam::Type::scalar) mapping.vars.push_back({i, 0, q.min, q.max});
    else
      for (int c = 0; c < 3; ++c) mapping.vars.push_back({i, c, 0.0, 1.0});
  }
  if (mapping.vars.empty())
    throw InputError(fmt::format("{}: nothing to fit: every parameter is a bool, a fixed range or held by --fix", file.path));
  const size_t n = mapping.vars.size();

  // The starts: the file's current values (moved off the bounds, where the sine mapping is
  // stationary), then random ones — log-uniform over a range of two decades or more (an exponent
  // in [1, 1000]), uniform otherwise.
  Pcg32 rng(opt.seed, 0x66696c65ULL);
  std::vector<std::vector<double>> starts;
  for (int k = 0; k < std::max(1, opt.starts); ++k) {
    std::vector<double> p(n);
    for (size_t j = 0; j < n; ++j) {
      const FileVar& v = mapping.vars[j];
      const double margin = 0.02 * (v.hi - v.lo);
      if (k == 0) {
        p[j] = std::clamp(double(problem.values[v.param][v.channel]), v.lo + margin, v.hi - margin);
      } else if (v.lo > 0 && v.hi / v.lo >= 100) {
        p[j] = v.lo * std::pow(v.hi / v.lo, 0.05 + 0.9 * double(rng.next_float()));
      } else {
        p[j] = v.lo + (v.hi - v.lo) * (0.05 + 0.9 * double(rng.next_float()));
      }
    }
    starts.push_back(p);
  }
  result.start_rms_log_error = std::sqrt(2 * file_cost(starts[0], problem, mapping, bins, nullptr) / (3.0 * double(bins.size())));

  const std::vector<FitBin> survey_bins(bins.begin(), bins.begin() + std::ptrdiff_t(std::min(bins.size(), size_t(std::max(1, opt.survey_bins)))));
  std::vector<std::pair<double, size_t>> ranked;
  for (size_t k = 0; k < starts.size(); ++k) {
    ranked.push_back({solve_file(starts[k], problem, mapping, survey_bins, opt.survey_iterations, nullptr), k});
    if (opt.progress) ++*opt.progress;
    throw_if_cancelled(opt.cancel);
  }
  std::sort(ranked.begin(), ranked.end());
  FileMapping bounded = mapping;
  bounded.bounded = true;
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> best;
  for (size_t j = 0; j < std::min(ranked.size(), size_t(std::max(1, opt.refine))); ++j) {
    std::vector<double> p = starts[ranked[j].second];
    int iterations = 0;
    solve_file(p, problem, mapping, bins, opt.max_iterations, &iterations);
    const double cost = solve_file(p, problem, bounded, bins, opt.max_iterations, &iterations);
    if (cost < best_cost) best_cost = cost, best = p, result.iterations = iterations;
    if (opt.progress) *opt.progress += 4;
    throw_if_cancelled(opt.cancel);
  }
  const double cost = file_cost(best, problem, mapping, bins, &result.non_finite);  // leaves the model at the fit
  result.rms_log_error = std::sqrt(2 * cost / (3.0 * double(bins.size())));
  result.params = model.file().params;
  result.starts = int(starts.size());
  result.evaluations = problem.evaluations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace facet
