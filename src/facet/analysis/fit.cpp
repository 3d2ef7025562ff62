// facet/analysis/fit.cpp — see fit.h.
#include "facet/analysis/fit.h"

#include <chrono>
#include <cmath>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <ceres/ceres.h>
#pragma GCC diagnostic pop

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

DisneyMaterial from_params(const double* p) {
  DisneyMaterial m;
  for (MaterialParam q : all_params()) set_param(m, q, float(std::clamp(p[int(q)], 0.0, 1.0)));
  return m;
}

struct LogCosineResiduals {
  const std::vector<Bin>* bins;
  BrdfOptions options;
  bool operator()(const double* p, double* r) const {
    const DisneyBrdf brdf(from_params(p), options);
    for (size_t i = 0; i < bins->size(); ++i) {
      const Bin& b = (*bins)[i];
      const Rgb f = brdf.eval(b.wo, b.wi);
      for (int c = 0; c < 3; ++c) r[3 * i + size_t(c)] = std::log1p(double(b.wi.z) * f[c]) - std::log1p(double(b.wi.z) * b.f[c]);
    }
    return true;
  }
};

}  // namespace

FitResult fit_measured(const MerlBrdf& measured, const FitOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Bin> bins = choose_bins(measured, opt.bins, opt.seed);
  FitResult best;
  double best_cost = std::numeric_limits<double>::infinity();

  // A first guess of the base colour: the measured reflectance far from the specular peak
  // (θh > 40°), f·π, clamped to [0, 1].
  Rgb diffuse_guess(0.0f);
  int n_diffuse = 0;
  for (const Bin& b : bins) {
    const Vec3 h = normalize(b.wo + b.wi);
    if (h.z < std::cos(40.0f * 3.14159265f / 180.0f)) diffuse_guess += b.f * 3.14159265f, ++n_diffuse;
  }
  if (n_diffuse > 0) diffuse_guess = diffuse_guess / float(n_diffuse);

  struct Start {
    float metallic, roughness;
  };
  const Start starts[] = {{0.1f, 0.25f}, {0.1f, 0.65f}, {0.9f, 0.25f}, {0.9f, 0.65f}, {0.5f, 0.45f}};
  std::vector<int> constant = {int(MaterialParam::anisotropic)};
  for (const auto& [p, v] : opt.fixed)
    if (p != MaterialParam::anisotropic) constant.push_back(int(p));
  for (const Start& s : starts) {
    std::array<double, kMaterialParamCount> p{};
    // Interior starting values: a parameter that starts on its bound can stall there.
    DisneyMaterial init;
    init.subsurface = init.specular = init.specular_tint = init.sheen = init.sheen_tint = 0.5f;
    init.clearcoat = init.clearcoat_gloss = 0.5f;
    init.metallic = s.metallic, init.roughness = s.roughness;
    init.base_color = {std::clamp(diffuse_guess.r, 0.05f, 1.0f), std::clamp(diffuse_guess.g, 0.05f, 1.0f), std::clamp(diffuse_guess.b, 0.05f, 1.0f)};
    init.anisotropic = 0;
    for (MaterialParam q : all_params()) p[size_t(q)] = get_param(init, q);
    for (const auto& [q, v] : opt.fixed) p[size_t(q)] = v;
    p[size_t(MaterialParam::anisotropic)] = 0;

    ceres::Problem problem;
    auto* cost = new ceres::NumericDiffCostFunction<LogCosineResiduals, ceres::CENTRAL, ceres::DYNAMIC, kMaterialParamCount>(
        new LogCosineResiduals{&bins, opt.options}, ceres::TAKE_OWNERSHIP, int(3 * bins.size()));
    problem.AddResidualBlock(cost, nullptr, p.data());
    for (int i = 0; i < kMaterialParamCount; ++i) {
      problem.SetParameterLowerBound(p.data(), i, 0.0);
      problem.SetParameterUpperBound(p.data(), i, 1.0);
    }
    problem.SetManifold(p.data(), new ceres::SubsetManifold(kMaterialParamCount, constant));
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = opt.max_iterations;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.num_threads = 1;
    so.function_tolerance = 1e-12;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-10;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    ++best.starts;
    if (summary.final_cost < best_cost) {
      best_cost = summary.final_cost;
      best.material = from_params(p.data());
      best.iterations = int(summary.iterations.size());
    }
  }
  best.rms_log_error = std::sqrt(2 * best_cost / (3.0 * double(bins.size())));  // Ceres' cost is ½ Σ r²
  best.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace facet
