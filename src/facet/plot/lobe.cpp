// facet/plot/lobe.cpp — the 3D lobe: the surface f(wo, wi)·wo (or f·cos θo·wo) over the hemisphere
// of wo for a fixed wi (over the whole sphere when the material transmits: the transmitted lobe
// hangs below the horizon), scaled to unit size, shaded and drawn back to front under an
// orthographic camera, with the axes, the horizon circle and wi. One panel per material.
#include <algorithm>
#include <numeric>

#include <fmt/format.h>

#include "facet/plot/axes.h"
#include "facet/plot/common.h"

namespace facet::plot {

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
  const double W = out.width;
  const size_t k = materials.size();
  const size_t cols = std::min<size_t>(k, 3), rows = (k + cols - 1) / cols;
  const double pw = W / double(cols);
  const Camera cam = Camera::orbit(o.elevation, o.azimuth);
  const Vec3 light = normalize(cam.forward + 0.6f * cam.up - 0.4f * cam.right);
  const Vec3 wi = dir_deg(o.theta_i, o.phi_i);
  const int np = 2 * o.resolution;
  constexpr double kTitle = 36, kHeader = 34, kFooter = 40, kSide = 44;  // pixels: titles, scale bar, labels

  // Each lobe is scaled to unit size (its largest value has length 1); everything drawn in a panel
  // — lobe, horizon, axes, wi — is then fitted to the panel, so the picture has no empty band.
  // Comparing materials (o.shared_scale, the default), every panel has the largest lobe's scale —
  // unit length and pixels alike — so that sizes compare; with --own-scale each fills its panel.
  struct Panel {
    Table table;
    double vmax = 1, own_max = 1;
    double u0 = 1e30, u1 = -1e30, v0 = 1e30, v1 = -1e30;  // projected bounds, unit lengths
  };
  std::vector<Panel> panels(k);
  const std::pair<Vec3, const char*> axes[] = {{{1.15f, 0, 0}, "x (tangent)"}, {{0, 1.15f, 0}, "y"}, {{0, 0, 1.15f}, "z (normal)"}};
  double shared_max = 0;
  for (size_t mi = 0; mi < k; ++mi) {
    Panel& P = panels[mi];
    P.table = lobe_data(materials[mi], o);
    P.vmax = 0;
    for (const auto& row : P.table.rows) P.vmax = std::max(P.vmax, row[11]);
    if (!(P.vmax > 0)) P.vmax = 1;
    P.own_max = P.vmax;
    shared_max = std::max(shared_max, P.vmax);
  }
  for (size_t mi = 0; mi < k; ++mi) {
    Panel& P = panels[mi];
    if (o.shared_scale) P.vmax = shared_max;
    auto grow = [&](Vec3 p) {
      const double u = dot(p, cam.right), v = dot(p, cam.up);
      P.u0 = std::min(P.u0, u), P.u1 = std::max(P.u1, u), P.v0 = std::min(P.v0, v), P.v1 = std::max(P.v1, v);
    };
    for (const auto& row : P.table.rows) {
      const float sc = static_cast<float>(row[11] / P.vmax);
      grow(Vec3{float(row[2]), float(row[3]), float(row[4])} * sc);
    }
    for (int a = 0; a < 96; ++a) grow(dir_deg(90, 360.0 * a / 96));
    for (const auto& ax : axes) grow(ax.first * 1.06f);
    grow(wi * 1.18f);
    grow({0, 0, 0});
  }
  // Height 0: what the panels need at the width's scale.
  auto width_scale = [&](const Panel& P) { return (pw - 2 * kSide) / std::max(1e-6, P.u1 - P.u0); };
  auto fit_scale = [&](const Panel& P, double ph) {
    return std::min(width_scale(P), (ph - kHeader - kFooter) / std::max(1e-6, P.v1 - P.v0));
  };
  double ph = 0;
  if (out.height > 0) {
    ph = (out.height - kTitle) / double(rows);
  } else {
    for (const Panel& P : panels) ph = std::max(ph, width_scale(P) * (P.v1 - P.v0) + kHeader + kFooter);
    ph = std::min(ph, 4.0 * pw);
  }
  const double H = out.height > 0 ? out.height : std::round(kTitle + ph * double(rows));
  Canvas c(out.path, out.width, static_cast<int>(H));
  Table all;

  for (size_t mi = 0; mi < k; ++mi) {
    const Panel& P = panels[mi];
    const Table& t = P.table;
    const int theta_rows = int(t.rows.size() / size_t(np + 1)) - 1;  // nt, or 2 nt for a BSDF
    all.columns = {"material"};
    all.columns.insert(all.columns.end(), t.columns.begin(), t.columns.end());
    for (const auto& row : t.rows) {
      all.labels.push_back(materials[mi].name);
      all.rows.push_back(row);
    }
    auto point = [&](int i, int j) {
      const auto& row = t.rows[size_t(i) * (np + 1) + j];
      const float sc = static_cast<float>(row[11] / P.vmax);
      return Vec3{float(row[2]) * sc, float(row[3]) * sc, float(row[4]) * sc};
    };
    const double px0 = pw * double(mi % cols), py0 = kTitle + ph * double(mi / cols);
    double scale = std::max(1.0, fit_scale(P, ph));
    if (o.shared_scale)
      for (const Panel& Q : panels) scale = std::min(scale, std::max(1.0, fit_scale(Q, ph)));
    // Centre the bounds in the area between the header and the footer.
    const double cx = px0 + pw / 2 - scale * (P.u0 + P.u1) / 2;
    const double cy = py0 + kHeader + (ph - kHeader - kFooter) / 2 + scale * (P.v0 + P.v1) / 2;
    auto project = [&](Vec3 p) { return Point{cx + scale * dot(p, cam.right), cy - scale * dot(p, cam.up)}; };

    // The horizon circle and the axes behind the lobe.
    std::vector<Point> horizon;
    for (int a = 0; a <= 96; ++a) horizon.push_back(project(dir_deg(90, 360.0 * a / 96)));
    c.polyline(horizon, kGrid, 1.2);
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
      const double sh = 0.3 + 0.7 * q.shade;
      const Color fill{base.r * sh + 0.12, base.g * sh + 0.12, base.b * sh + 0.12};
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
    c.text({px0 + pw / 2, py0 + 16}, materials[mi].name, 12.5, kInk, Align::center, 0, true);

    // The magnitude: a bar of a round value of f (lengths along the screen's horizontal are
    // true lengths under the orthographic camera) and the largest value.
    double bar = std::pow(10.0, std::floor(std::log10(P.vmax)));
    for (double m : {5.0, 2.0, 1.0})
      if (m * bar <= 0.75 * P.vmax) { bar *= m; break; }
    const double bar_px = scale * bar / P.vmax, bx = px0 + kSide, by = py0 + ph - 22;
    c.line({bx, by}, {bx + bar_px, by}, kInk, 2.0);
    c.line({bx, by - 4}, {bx, by + 4}, kInk, 1.2);
    c.line({bx + bar_px, by - 4}, {bx + bar_px, by + 4}, kInk, 1.2);
    const std::string unit = o.times_cos ? "f·cos θo" : "f";
    c.text({bx + bar_px + 8, by + 4},
           fmt::format("{} = {} 1/sr   (largest: {}{})", unit, tick_label(bar), tick_label(P.own_max),
                       o.shared_scale && k > 1 ? "; one scale for all" : ""), 10.5, kInk);
  }
  c.text({W / 2, 20}, fmt::format("{}(wo) for θi = {:g}°, φi = {:g}° — camera elevation {:g}°, azimuth {:g}°",
                                  o.times_cos ? "Lobe f · cos θo" : "Lobe f", o.theta_i, o.phi_i, o.elevation, o.azimuth),
         13, kInk, Align::center, 0, true);
  finish(c, all, out);
}

}  // namespace facet::plot
