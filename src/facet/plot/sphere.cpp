// facet/plot/sphere.cpp — the material-ball view: an orthographic sphere per material, lit by a
// directional light and a uniform environment, tone mapped and sRGB-encoded.
//
// Radiance per pixel: L = E·f(wo, wl)·cos θl + Lenv·Ê(wo), where Ê(wo) is the directional albedo
// estimated with the BRDF's own importance sampling (stratified, seeded per pixel, so the image is
// deterministic). The tangent follows the sphere's parallels (around the view's vertical axis),
// so anisotropic highlights stretch as on a lathe-turned ball.
#include <algorithm>

#include <fmt/format.h>

#include "facet/image/image.h"
#include "facet/math/frame.h"
#include "facet/sampling/pcg32.h"
#include "facet/plot/common.h"
#include "facet/parallel.h"

namespace facet::plot {

namespace {

constexpr Color kBackground{0.16, 0.16, 0.16};

// Extended Reinhard with white point 4, per channel: keeps mid-tones, rolls highlights off.
double reinhard_extended(double x) {
  constexpr double w2 = 16.0;
  return x * (1.0 + x / w2) / (1.0 + x);
}

}  // namespace

Table sphere_data(const MaterialSpec& m, const SphereOptions& o, int res) {
  Table t;
  t.columns = {"px", "py", "wo_x", "wo_y", "wo_z", "wl_x", "wl_y", "wl_z", "f_r", "f_g", "f_b", "L_r", "L_g", "L_b"};
  const AnyBrdf brdf = brdf_of(m);
  const Vec3 light = dir_deg(o.light_theta, o.light_phi);  // view frame: x right, y up, z to the viewer
  const int strata = std::max(1, static_cast<int>(std::sqrt(double(o.ambient_samples))));
  // Rows in parallel, each pixel seeded by its position: the same table for any thread count.
  std::vector<std::vector<std::vector<double>>> rows(size_t(std::max(0, res)));
  parallel_indices(rows.size(), o.threads, [&](size_t row) {
    const int py = int(row);
    for (int px = 0; px < res; ++px) {
      const float x = (2.0f * (px + 0.5f) / res) - 1.0f, y = 1.0f - (2.0f * (py + 0.5f) / res);
      const float r2 = x * x + y * y;
      if (r2 >= 1.0f) continue;
      const Vec3 n{x, y, std::sqrt(1.0f - r2)};
      const Frame frame = Frame::from_normal_tangent(n, cross(Vec3{0, 1, 0}, n));
      const Vec3 wo = frame.to_local({0, 0, 1}), wl = frame.to_local(light);
      const Rgb f = brdf.eval(wo, wl);
      Rgb radiance = f * (o.light_intensity * std::max(0.0f, wl.z));
      if (o.ambient > 0) {
        Pcg32 rng(uint64_t(py) * 65536u + uint64_t(px), 0x5851f42d4c957f2dULL);
        Rgb sum;
        for (int a = 0; a < strata; ++a)
          for (int b = 0; b < strata; ++b) {
            const Vec2 u{(a + rng.next_float()) / strata, (b + rng.next_float()) / strata};
            const BrdfSample s = brdf.sample(wo, u, rng.next_float());
            if (s.valid()) sum += s.weight;
          }
        radiance += sum * (o.ambient / float(strata * strata));
      }
      rows[row].push_back({double(px), double(py), wo.x, wo.y, wo.z, wl.x, wl.y, wl.z, f.r, f.g, f.b, radiance.r,
                           radiance.g, radiance.b});
    }
    if (o.progress) *o.progress += 1000 * (py + 1) / res - 1000 * py / res;
  });
  for (auto& r : rows)
    for (auto& v : r) t.rows.push_back(std::move(v));
  return t;
}

void plot_sphere(const std::vector<MaterialSpec>& materials, const SphereOptions& o, const Output& out) {
  Canvas c(out.path, out.width, out.height);
  const double W = out.width, H = out.height;
  c.rect(0, 0, W, H, kBackground);
  const size_t k = materials.size();
  const size_t cols = std::min<size_t>(k, std::max<size_t>(1, static_cast<size_t>(std::ceil(std::sqrt(k * W / H)))));
  const size_t rows = (k + cols - 1) / cols;
  const double cell_w = W / cols, cell_h = (H - 30) / rows;
  const double side = std::max(8.0, std::min(cell_w, cell_h - 26) * 0.92);
  // Rendered at twice the drawn size and filtered down: an antialiased silhouette.
  const int res = o.resolution > 0 ? o.resolution : std::max(8, 2 * static_cast<int>(side));
  const double gain = std::pow(2.0, o.exposure);
  Table all;
  for (size_t mi = 0; mi < k; ++mi) {
    const Table t = sphere_data(materials[mi], o, res);
    all.columns = {"material"};
    all.columns.insert(all.columns.end(), t.columns.begin(), t.columns.end());
    std::vector<uint8_t> rgb(size_t(res) * res * 3);
    for (size_t i = 0; i < rgb.size(); i += 3) rgb[i] = rgb[i + 1] = rgb[i + 2] = to_byte(kBackground.r);
    for (const auto& row : t.rows) {
      uint8_t* p = &rgb[(size_t(row[1]) * res + size_t(row[0])) * 3];
      for (int ch = 0; ch < 3; ++ch) p[ch] = to_byte(srgb_from_linear(reinhard_extended(gain * row[11 + ch])));
      all.labels.push_back(materials[mi].name);
      all.rows.push_back(row);
    }
    const double x0 = cell_w * (mi % cols) + (cell_w - side) / 2, y0 = 30 + cell_h * (mi / cols) + 4;
    c.image(rgb, res, res, x0, y0, side, side, true);
    c.text({x0 + side / 2, y0 + side + 18}, materials[mi].name, 12, {0.92, 0.92, 0.94}, Align::center);
  }
  c.text({W / 2, 20},
         fmt::format("Directional light θ = {:g}°, φ = {:g}° (E = {:g}) + uniform environment L = {:g}", o.light_theta,
                     o.light_phi, o.light_intensity, o.ambient),
         12.5, {0.92, 0.92, 0.94}, Align::center, 0, true);
  finish(c, all, out);
}

}  // namespace facet::plot
