// facet/plot/data.cpp — the numbers behind each view (views.h, the *_data functions), apart from
// the drawing: no Cairo here, so the WebAssembly explorer (web/) computes every view from this
// same file (docs/explorer.md).
#include <algorithm>
#include <cmath>
#include <vector>

#include "facet/analysis/checks.h"
#include "facet/bsdf/conversions.h"
#include "facet/bsdf/diffuse.h"
#include "facet/bsdf/fresnel.h"
#include "facet/bsdf/gtr.h"
#include "facet/bsdf/rusinkiewicz.h"
#include "facet/bsdf/smith.h"
#include "facet/plot/common.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet::plot {

double polar_span(const std::vector<MaterialSpec>& materials) {
  for (const MaterialSpec& m : materials)
    if (!is_measured(m) && is_transmissive(m.material)) return 180.0;
  return 90.0;
}

Table polar_data(const std::vector<MaterialSpec>& materials, const PolarOptions& o) {
  Table t;
  t.columns = {"material", "theta_deg", "wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z",
               "f_r", "f_g", "f_b", "value_r", "value_g", "value_b", "value_lum"};
  const Vec3 wi = dir_deg(-o.theta_i, o.phi_i);
  const double span = polar_span(materials);
  const int n = static_cast<int>(std::lround(2 * span / o.step));
  for (const MaterialSpec& m : materials) {
    const AnyBrdf brdf = brdf_of(m);
    std::vector<Vec3> wos(size_t(n) + 1), wis(size_t(n) + 1, wi);
    std::vector<Rgb> fs(wos.size());
    for (int k = 0; k <= n; ++k) wos[size_t(k)] = dir_deg(-span + 2 * span * k / n, o.phi_i);
    brdf.eval_exact(wos, wis, fs);
    for (int k = 0; k <= n; ++k) {
      const double theta = -span + 2 * span * k / n;
      const Vec3 wo = wos[size_t(k)];
      const Rgb f = fs[size_t(k)];
      const Rgb v = o.times_cos ? f * std::abs(wo.z) : f;
      t.labels.push_back(m.name);
      t.rows.push_back({theta, wo.x, wo.y, wo.z, wi.x, wi.y, wi.z, f.r, f.g, f.b, v.r, v.g, v.b,
                        double(disney_luminance(v))});
    }
  }
  return t;
}

Table slice_data(const MaterialSpec& m, const SliceOptions& o) {
  Table t;
  t.columns = {"theta_h_deg", "theta_d_deg", "phi_d_deg", "wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z",
               "f_r", "f_g", "f_b", "value"};
  const AnyBrdf brdf = brdf_of(m);
  const int n = o.resolution;
  const auto pair = [&](int i, int j) {
    HalfDiff hd;
    hd.theta_h = static_cast<float>(deg(90.0 * (i + 0.5) / n));
    hd.theta_d = static_cast<float>(deg(90.0 * (j + 0.5) / n));
    hd.phi_h = static_cast<float>(deg(o.phi_h));
    hd.phi_d = static_cast<float>(deg(o.phi_d));
    return directions_from_half_diff(hd);
  };
  std::vector<Vec3> wos, wis;  // the valid pairs, in row order, evaluated in one batch
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (const DirectionPair p = pair(i, j); p.wi.z > 0 && p.wo.z > 0) wos.push_back(p.wo), wis.push_back(p.wi);
  std::vector<Rgb> fs(wos.size());
  brdf.eval_exact(wos, wis, fs);
  size_t next = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double th = 90.0 * (i + 0.5) / n, td = 90.0 * (j + 0.5) / n;
      const DirectionPair p = pair(i, j);
      const bool valid = p.wi.z > 0 && p.wo.z > 0;
      const Rgb f = valid ? fs[next++] : Rgb();
      t.rows.push_back({th, td, o.phi_d, p.wo.x, p.wo.y, p.wo.z, p.wi.x, p.wi.y, p.wi.z, f.r, f.g, f.b,
                        valid ? channel_value(f, o.channel) : NAN});
    }
  }
  return t;
}

double slice_display(double v, const SliceOptions& o, double log_top) {
  if (!(v > 0)) return 0.0;
  // Linear (the default) is BRDF Explorer's display: (f·2^exposure)^(1/gamma), clipped at 1, so
  // the diffuse level (≈ 1/π) sits mid-scale and the grazing peaks saturate instead of
  // darkening everything else. Log: four decades below log_top.
  if (!o.log) return std::min(1.0, std::pow(v * std::pow(2.0, double(o.exposure)), 1.0 / double(o.gamma)));
  return std::clamp(std::log10(v / log_top) / kLogDecades + 1.0, 0.0, 1.0);
}

std::vector<std::pair<double, double>> slice_colorbar_ticks(const SliceOptions& o, double log_top, double min_gap) {
  std::vector<double> ticks;
  if (o.log) {
    const double vmin = log_top * std::pow(10.0, -kLogDecades);
    for (int e = static_cast<int>(std::ceil(std::log10(vmin) - 1e-9)); e <= std::floor(std::log10(log_top) + 1e-9); ++e)
      ticks.push_back(std::pow(10.0, e));
    ticks.push_back(log_top);
  } else {
    // Round values of f, as many as fit without crowding (the scale is a power law, dense at 0).
    const double vsat = 1.0 / std::pow(2.0, double(o.exposure));  // the top of the linear scale
    ticks.push_back(0);
    double last = 0;
    for (int e = -4; e <= 8; ++e)
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = m * std::pow(10.0, e);
        if (v > vsat * (1 + 1e-9)) continue;
        const double t = slice_display(v, o, log_top);
        if (t - last < min_gap) continue;
        ticks.push_back(v), last = t;
      }
  }
  std::vector<std::pair<double, double>> out;
  for (double v : ticks) {
    const double t = v > 0 ? slice_display(v, o, log_top) : 0.0;
    if (t >= -1e-9 && t <= 1 + 1e-9) out.push_back({v, t});
  }
  return out;
}

double slice_log_top(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !(std::isfinite(v) && v > 0); }), values.end());
  if (values.empty()) return 1;
  const size_t at = std::min(values.size() - 1, static_cast<size_t>(0.99 * double(values.size())));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(at), values.end());
  return values[at];
}

namespace {

// A `.brdf` file's directional albedo from its GLSL (AnyBrdf::eval_exact), every angle's samples in
// one batch: the cosine-weighted estimate mean(π f(wo, wi)) over wi ~ cos/π, stratified in a
// √n × √n grid, its standard error from the samples' spread. Its own table's sampler would need the
// table rebuilt for every new parameter value (1.46 M GLSL evaluations); this needs n per angle.
std::vector<AlbedoEstimate> file_albedo(const AnyBrdf& brdf, const std::vector<double>& thetas, int samples, uint64_t seed) {
  const int side = std::max(1, int(std::lround(std::sqrt(double(samples)))));
  const size_t n = size_t(side) * size_t(side);
  std::vector<Vec3> wo, wi;
  wo.reserve(n * thetas.size()), wi.reserve(n * thetas.size());
  for (size_t k = 0; k < thetas.size(); ++k) {
    Pcg32 rng(seed + 7919 * k, 0xa1bed0);
    const Vec3 o = dir_deg(thetas[k], 0);
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b) {
        wo.push_back(o);
        wi.push_back(square_to_cosine_hemisphere({(float(a) + rng.next_float()) / float(side), (float(b) + rng.next_float()) / float(side)}));
      }
  }
  std::vector<Rgb> f(wo.size());
  brdf.eval_exact(wo, wi, f);
  std::vector<AlbedoEstimate> out(thetas.size());
  for (size_t k = 0; k < thetas.size(); ++k) {
    double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
    bool finite = true;
    for (size_t i = 0; i < n; ++i) {
      const Rgb w = f[k * n + i] * kPi;
      finite &= is_finite(w);
      for (int c = 0; c < 3; ++c) sum[c] += w[c], sq[c] += double(w[c]) * w[c];
    }
    AlbedoEstimate& e = out[k];
    for (int c = 0; c < 3; ++c) {
      const double mean = sum[c] / double(n), var = std::max(0.0, sq[c] / double(n) - mean * mean);
      e.mean[c] = float(mean), e.std_error[c] = float(std::sqrt(var / double(n)));
    }
    e.failed_fraction = 0, e.finite = finite;
  }
  return out;
}

}  // namespace

Table albedo_data(const std::vector<MaterialSpec>& materials, const AlbedoOptions& o) {
  Table t;
  t.columns = {"material", "theta_o_deg", "albedo_r", "albedo_g", "albedo_b", "se_r", "se_g", "se_b", "value",
               "reflectance", "transmittance"};
  const int n = static_cast<int>(std::floor(88.0 / o.step + 1e-6));
  for (size_t mi = 0; mi < materials.size(); ++mi) {
    MaterialSpec spec = materials[mi];
    if (o.white) spec.material.base_color = Rgb(1.0f);  // a measured BRDF is plotted as measured
    const AnyBrdf brdf = brdf_of(spec);
    const BrdfFunctions fn = functions_of(brdf);
    std::vector<double> thetas;
    for (int k = 0; k <= n + 1; ++k) thetas.push_back(k <= n ? k * o.step : 89.0);  // the last point close to grazing
    std::vector<AlbedoEstimate> from_file;
    if (brdf.file()) from_file = file_albedo(brdf, thetas, o.samples, o.seed);
    for (int k = 0; k <= n + 1; ++k) {
      const double theta = thetas[size_t(k)];
      const AlbedoEstimate e = brdf.file() ? from_file[size_t(k)] : directional_albedo(fn, dir_deg(theta, 0), o.samples, o.seed + 7919 * k);
      const auto value = [&](Rgb a) { return o.channels == Channels::rgb ? double(max_component(a)) : double(disney_luminance(a)); };
      const double v = value(e.mean);
      // A BSDF's two halves, each by the same estimator restricted to its side (flux).
      double reflectance = v, transmittance = 0;
      if (fn.sphere()) {
        const auto half = [&](bool below) {
          BrdfFunctions h = fn;
          h.eval = [&fn, below](Vec3 wo, Vec3 wi) { return (wi.z < 0) == below ? fn.eval(wo, wi) : Rgb(); };
          h.sample = [&fn, below](Vec3 wo, Vec2 u, float ul) {
            BrdfSample s = fn.sample(wo, u, ul);
            if (s.valid() && (s.wi.z < 0) != below) s.f = Rgb(), s.weight = Rgb();
            return s;
          };
          return value(directional_albedo(h, dir_deg(theta, 0), o.samples, o.seed + 7919 * k).mean);
        };
        reflectance = half(false), transmittance = half(true);
      }
      t.labels.push_back(materials[mi].name);
      t.rows.push_back({theta, e.mean.r, e.mean.g, e.mean.b, e.std_error.r, e.std_error.g, e.std_error.b, v, reflectance, transmittance});
    }
  }
  return t;
}

Table lobe_data(const MaterialSpec& m, const LobeOptions& o) {
  Table t;
  t.columns = {"theta_deg", "phi_deg", "wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z", "f_r", "f_g", "f_b", "value"};
  const AnyBrdf brdf = brdf_of(m);
  const Vec3 wi = dir_deg(o.theta_i, o.phi_i);
  const int nt = o.resolution, np = 2 * o.resolution;
  const int rows = brdf.transmissive() ? 2 * nt : nt;  // θo to 180° for a BSDF
  std::vector<Vec3> wos, wis(size_t(rows + 1) * size_t(np + 1), wi);
  for (int i = 0; i <= rows; ++i)
    for (int j = 0; j <= np; ++j) wos.push_back(dir_deg(90.0 * i / nt, 360.0 * j / np));
  std::vector<Rgb> fs(wos.size());
  brdf.eval_exact(wos, wis, fs);
  for (int i = 0; i <= rows; ++i) {
    for (int j = 0; j <= np; ++j) {
      const double theta = 90.0 * i / nt, phi = 360.0 * j / np;
      const size_t at = size_t(i) * size_t(np + 1) + size_t(j);
      const Vec3 wo = wos[at];
      const Rgb f = fs[at];
      const double v = disney_luminance(f) * (o.times_cos ? std::abs(wo.z) : 1.0f);
      t.rows.push_back({theta, phi, wo.x, wo.y, wo.z, wi.x, wi.y, wi.z, f.r, f.g, f.b, v});
    }
  }
  return t;
}

Table terms_data(const TermsOptions& o) {
  Table t;
  t.columns = {"angle_deg", "D_gtr2", "D_gtr1", "F_schlick", "F_exact", "G1_i", "G1_v", "G_separable",
               "G_correlated", "Fd_factor", "Fd_factor_r0", "Fd_factor_r1", "G_separable_r1", "G_correlated_r1"};
  const float alpha = alpha_from_roughness(o.roughness);
  const float alpha_cc = clearcoat_alpha(o.clearcoat_gloss);
  const float eta = ior_from_f0(o.f0);
  const Vec3 wo = dir_deg(o.theta_v, 0);
  for (int k = 0; k <= 179; ++k) {
    const double a = 0.5 * k;  // up to 89.5°: the terms are singular or zero at 90°
    const Vec3 h = dir_deg(a, 0);
    const Vec3 wi = dir_deg(a, 180);  // in the plane of incidence, opposite wo
    // Fd in the retro-reflection configuration wi = wo = (θ, 0): θd = 0, so FD90 = 0.5 + 2r.
    const float c = h.z;
    t.rows.push_back({a, D_gtr2(h, alpha), D_gtr1(h, alpha_cc), F_schlick(o.f0, h.z), F_dielectric(h.z, eta),
                      G1_ggx(wi, alpha, alpha), G1_ggx(wo, alpha, alpha), G2_separable(wo, wi, alpha, alpha),
                      G2_correlated(wo, wi, alpha, alpha), burley_retro_factor(c, c, 1.0f, o.roughness),
                      burley_retro_factor(c, c, 1.0f, 0.0f), burley_retro_factor(c, c, 1.0f, 1.0f),
                      G2_separable(wo, wi, 1.0f, 1.0f), G2_correlated(wo, wi, 1.0f, 1.0f)});
  }
  return t;
}

}  // namespace facet::plot
