// facet/plot/sphere_trace.cpp — the material ball's numbers (see views.h): an orthographic sphere
// lit by a directional light and a uniform environment or an environment map. Without Cairo or
// Embree, so that the explorer's WebAssembly build (web/) computes the same pixels.
//
// Radiance per pixel: L = E·f(wo, wl)·cos θl + Lenv·Ê(wo), where Ê(wo) is the directional albedo
// estimated with the BRDF's own importance sampling (stratified, seeded per pixel and pass, so the
// image is deterministic). Under a map, ∫ Lmap f cos is estimated by multiple importance sampling:
// per stratum one BRDF sample and one sample of the map's own distribution (the renderer's
// EnvironmentSampler), balance heuristic. The tangent follows the sphere's parallels (around the
// view's vertical axis), so anisotropic highlights stretch as on a lathe-turned ball.
#include <algorithm>
#include <cmath>

#include "facet/math/frame.h"
#include "facet/parallel.h"
#include "facet/plot/common.h"
#include "facet/plot/views.h"
#include "facet/sampling/pcg32.h"

namespace facet::plot {

SphereTracer::SphereTracer(const MaterialSpec& m, const SphereOptions& o, int res)
    : brdf_(brdf_of(m)),
      o_(o),
      light_(dir_deg(o.light_theta, o.light_phi)),  // view frame: x right, y up, z to the viewer
      strata_(std::max(1, static_cast<int>(std::sqrt(double(o.ambient_samples))))),
      res_(std::max(0, res)),
      env_sampler_(o.environment ? EnvironmentSampler(*o.environment, true) : EnvironmentSampler()) {}

namespace {

// The pixel's centre in [−1, 1]², y up.
Vec2 centre(int px, int py, int res) { return {(2.0f * (px + 0.5f) / res) - 1.0f, 1.0f - (2.0f * (py + 0.5f) / res)}; }

}  // namespace

bool SphereTracer::on_sphere(int px, int py, int res) {
  const Vec2 c = centre(px, py, res);
  return c.x * c.x + c.y * c.y < 1.0f;
}

bool SphereTracer::pixel(int px, int py, int pass, SpherePixel* out) const {
  if (!on_sphere(px, py, res_)) return false;
  const Vec2 c = centre(px, py, res_);
  const float x = c.x, y = c.y, r2 = x * x + y * y;
  const Vec3 n{x, y, std::sqrt(1.0f - r2)};
  const Frame frame = Frame::from_normal_tangent(n, cross(Vec3{0, 1, 0}, n));
  const Vec3 wo = frame.to_local({0, 0, 1}), wl = frame.to_local(light_);
  const Rgb f = brdf_.eval(wo, wl);
  Rgb radiance = f * (o_.light_intensity * std::max(0.0f, wl.z));
  const Environment* env = o_.environment;
  if (env || o_.ambient > 0) {
    // Stratified BRDF samples; under a map each is weighted against the map's density where the
    // map could have drawn it, and a sample of the map joins it (balance heuristic).
    Pcg32 rng(uint64_t(py) * 65536u + uint64_t(px), 0x5851f42d4c957f2dULL + uint64_t(pass));
    const int strata = strata_;
    Rgb sum;
    for (int a = 0; a < strata; ++a)
      for (int b = 0; b < strata; ++b) {
        const Vec2 u{(a + rng.next_float()) / strata, (b + rng.next_float()) / strata};
        const BrdfSample s = brdf_.sample(wo, u, rng.next_float());
        if (!env) {
          if (s.valid()) sum += s.weight;
          continue;
        }
        if (s.valid()) {
          const Vec3 d = frame.to_world(s.wi);
          const float pe = s.wi.z > 0 ? env_sampler_.pdf(d, n) : 0.0f;
          sum += s.weight * env->eval(d) * (s.pdf / (s.pdf + pe));
        }
        float pe = 0;
        const Vec3 d = env_sampler_.sample({(a + rng.next_float()) / strata, (b + rng.next_float()) / strata}, n, &pe);
        const Vec3 wi = frame.to_local(d);
        if (pe > 0 && wi.z > 0) {
          const EvalPdf fp = brdf_.eval_pdf(wo, wi);
          sum += fp.f * env->eval(d) * (wi.z / (pe + fp.pdf));
        }
      }
    radiance += env ? sum / float(strata * strata) : sum * (o_.ambient / float(strata * strata));
  }
  *out = {wo, wl, f, radiance};
  return true;
}

Table sphere_data(const MaterialSpec& m, const SphereOptions& o, int res) {
  Table t;
  t.columns = {"px", "py", "wo_x", "wo_y", "wo_z", "wl_x", "wl_y", "wl_z", "f_r", "f_g", "f_b", "L_r", "L_g", "L_b"};
  const SphereTracer tracer(m, o, res);
  const int passes = std::max(1, o.passes);
  // Rows in parallel: each pixel's numbers depend on its position and pass alone, so the table is
  // the same for any thread count. The passes' mean is accumulated in pass order, in float, as the
  // explorer's running mean is.
  std::vector<std::vector<std::vector<double>>> rows(size_t(tracer.resolution()));
  parallel_indices(rows.size(), o.threads, [&](size_t row) {
    const int py = int(row);
    for (int px = 0; px < tracer.resolution(); ++px) {
      SpherePixel p;
      if (!tracer.pixel(px, py, 0, &p)) continue;
      Rgb sum = p.L;
      for (int k = 1; k < passes; ++k) {
        SpherePixel q;
        tracer.pixel(px, py, k, &q);
        sum += q.L;
      }
      const Rgb L = sum / float(passes);
      rows[row].push_back({double(px), double(py), p.wo.x, p.wo.y, p.wo.z, p.wl.x, p.wl.y, p.wl.z, p.f.r, p.f.g, p.f.b, L.r, L.g, L.b});
    }
    if (o.progress) *o.progress += 1000 * (py + 1) / res - 1000 * py / res;
  });
  for (auto& r : rows)
    for (auto& v : r) t.rows.push_back(std::move(v));
  return t;
}

}  // namespace facet::plot
