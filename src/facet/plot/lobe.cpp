// facet/plot/lobe.cpp — the 3D lobe: the surface f(wo, wi)·wo (or f·cos θo·wo) over the hemisphere
// of wo for a fixed wi (over the whole sphere when the material transmits: the transmitted lobe
// hangs below the horizon), scaled to unit size, shaded and drawn back to front under an
// orthographic camera, with the axes, the horizon circle and wi. One panel per material.
#include <algorithm>
#include <numeric>

#include <fmt/format.h>

#include "facet/plot/common.h"

namespace facet::plot {

Table lobe_data(const MaterialSpec& m, const LobeOptions& o) {
  Table t;
  t.columns = {"theta_deg", "phi_deg", "wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z", "f_r", "f_g", "f_b", "value"};
  const AnyBrdf brdf = brdf_of(m);
  const Vec3 wi = dir_deg(o.theta_i, o.phi_i);
  const int nt = o.resolution, np = 2 * o.resolution;
  const int rows = brdf.transmissive() ? 2 * nt : nt;  // θo to 180° for a BSDF
  for (int i = 0; i <= rows; ++i) {
    for (int j = 0; j <= np; ++j) {
      const double theta = 90.0 * i / nt, phi = 360.0 * j / np;
      const Vec3 wo = dir_deg(theta, phi);
      const Rgb f = brdf.eval(wo, wi);
      const double v = disney_luminance(f) * (o.times_cos ? std::abs(wo.z) : 1.0f);
      t.rows.push_back({theta, phi, wo.x, wo.y, wo.z, wi.x, wi.y, wi.z, f.r, f.g, f.b, v});
    }
  }
  return t;
}

namespace {

struct Camera {
  Vec3 right, up, forward;  // forward points from the scene towards the viewer
  static Camera orbit(double elevation, double azimuth) {
    const Vec3 f = dir_deg(90.0 - elevation, azimuth);
    const Vec3 r = normalize(cross(Vec3{0, 0, 1}, f));
    return {r, cross(f, r), f};
  }
};

struct Quad {
  Point p[4];
  double depth;
  double shade;
};

}  // namespace

void plot_lobe(const std::vector<MaterialSpec>& materials, const LobeOptions& o, const Output& out) {
  Canvas c(out.path, out.width, out.height);
  const double W = out.width, H = out.height;
  const size_t k = materials.size();
  const size_t cols = std::min<size_t>(k, 3), rows = (k + cols - 1) / cols;
  const double pw = W / cols, ph = (H - 36) / rows;
  const Camera cam = Camera::orbit(o.elevation, o.azimuth);
  const Vec3 light = normalize(cam.forward + 0.6f * cam.up - 0.4f * cam.right);
  const Vec3 wi = dir_deg(o.theta_i, o.phi_i);
  Table all;
  const int nt = o.resolution, np = 2 * o.resolution;

  for (size_t mi = 0; mi < k; ++mi) {
    const Table t = lobe_data(materials[mi], o);
    const int theta_rows = int(t.rows.size() / size_t(np + 1)) - 1;  // nt, or 2 nt for a BSDF
    const bool below = theta_rows > nt;
    all.columns = {"material"};
    all.columns.insert(all.columns.end(), t.columns.begin(), t.columns.end());
    for (const auto& row : t.rows) {
      all.labels.push_back(materials[mi].name);
      all.rows.push_back(row);
    }
    double vmax = 0;
    for (const auto& row : t.rows) vmax = std::max(vmax, row[11]);
    if (!(vmax > 0)) vmax = 1;
    auto point = [&](int i, int j) {
      const auto& row = t.rows[size_t(i) * (np + 1) + j];
      const float s = static_cast<float>(row[11] / vmax);
      return Vec3{float(row[2]) * s, float(row[3]) * s, float(row[4]) * s};
    };
    const double cx = pw * (mi % cols) + pw / 2, cy = 36 + ph * (mi / cols) + ph * (below ? 0.5 : 0.62);
    const double scale = std::min(pw, ph) * (below ? 0.36 : 0.42);
    auto project = [&](Vec3 p) { return Point{cx + scale * dot(p, cam.right), cy - scale * dot(p, cam.up)}; };

    // The horizon circle and the axes behind the lobe.
    std::vector<Point> horizon;
    for (int a = 0; a <= 96; ++a) horizon.push_back(project(dir_deg(90, 360.0 * a / 96)));
    c.polyline(horizon, kGrid, 1.2);
    const std::pair<Vec3, const char*> axes[] = {{{1.15f, 0, 0}, "x (tangent)"}, {{0, 1.15f, 0}, "y"}, {{0, 0, 1.15f}, "z (normal)"}};
    for (const auto& [a, name] : axes) {
      c.line(project({0, 0, 0}), project(a), kMuted, 1.2);
      c.text(project(a * 1.06f) + Point{0, 4}, name, 10.5, kMuted, Align::center);
    }

    // One flat-shaded quad per grid cell (half the primitives of triangles: smaller SVG files).
    std::vector<Quad> quads;
    for (int i = 0; i < theta_rows; ++i) {
      for (int j = 0; j < np; ++j) {
        const Vec3 q[4] = {point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)};
        Vec3 n = cross(q[2] - q[0], q[3] - q[1]);
        const float len = length(n);
        const double shade = len > 0 ? std::abs(dot(n / len, light)) : 0.0;
        const double depth = dot(q[0] + q[1] + q[2] + q[3], cam.forward) / 4.0;
        quads.push_back({{project(q[0]), project(q[1]), project(q[2]), project(q[3])}, depth, shade});
      }
    }
    std::sort(quads.begin(), quads.end(), [](const Quad& x, const Quad& y) { return x.depth < y.depth; });
    const Color base = palette(mi);
    for (const Quad& q : quads) {
      const double s = 0.3 + 0.7 * q.shade;
      const Color fill{base.r * s + 0.12, base.g * s + 0.12, base.b * s + 0.12};
      const std::vector<Point> pts{q.p[0], q.p[1], q.p[2], q.p[3]};
      if (o.wireframe) {
        c.polyline({q.p[0], q.p[1], q.p[2], q.p[3], q.p[0]}, {base.r, base.g, base.b, 0.6}, 0.5);
      } else {
        c.polygon(pts, fill, fill, 0.4);  // the stroke hides seams between neighbours
      }
    }
    // The incident direction in front.
    c.line(project({0, 0, 0}), project(wi * 1.1f), {0.1, 0.1, 0.1}, 2.2);
    c.text(project(wi * 1.18f) + Point{0, 4}, "wi", 12, kInk, Align::center, 0, true);
    c.text({cx, 36 + ph * (mi / cols) + 16}, materials[mi].name, 12.5, kInk, Align::center, 0, true);
  }
  c.text({W / 2, 20}, fmt::format("{}(wo) for θi = {:g}°, φi = {:g}°", o.times_cos ? "Lobe f · cos θo" : "Lobe f", o.theta_i, o.phi_i),
         13, kInk, Align::center, 0, true);
  c.text({W - 8, H - 8}, fmt::format("scaled to unit size; camera elevation {:g}°, azimuth {:g}°", o.elevation, o.azimuth),
         10, kMuted, Align::right);
  finish(c, all, out);
}

}  // namespace facet::plot
