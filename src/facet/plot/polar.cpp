// facet/plot/polar.cpp — the BRDF in the plane of incidence (the Disney BRDF Explorer's polar
// plot): wi fixed at (θi, φi), wo swept through the plane from −90° (wi's side) to +90°; when a
// material transmits, through the whole circle (−180° … 180°: below ±90° the transmitted lobe,
// the radiance BTDF seen from inside).
#include <algorithm>

#include <fmt/format.h>

#include "facet/plot/axes.h"
#include "facet/plot/common.h"

namespace facet::plot {

namespace {

constexpr Color kChannel[] = {{0.85, 0.15, 0.15}, {0.15, 0.65, 0.2}, {0.15, 0.3, 0.9}};

}  // namespace

void plot_polar(const std::vector<MaterialSpec>& materials, const PolarOptions& o, const Output& out) {
  const Table t = polar_data(materials, o);
  Canvas c(out.path, out.width, out.height);
  const double W = out.width, H = out.height;
  const double span = polar_span(materials);
  const bool full = span > 90;  // the whole circle: the transmitted lobe below
  const double R = full ? std::max(20.0, std::min(W / 2 - 70, H / 2 - 70)) : std::max(20.0, std::min(W / 2 - 70, H - 120));
  const Point center = full ? Point{W / 2, H / 2 - 8} : Point{W / 2, H - 62};

  // Values per plotted curve: (material, channel) → points.
  const int per = static_cast<int>(t.rows.size() / std::max<size_t>(1, materials.size()));
  const std::vector<int> channels = o.channels == Channels::rgb ? std::vector<int>{0, 1, 2} : std::vector<int>{3};
  double vmax = 0;
  for (const auto& row : t.rows)
    for (int ch : channels) vmax = std::max(vmax, row[10 + ch]);
  if (!(vmax > 0)) vmax = 1;
  const double decades = 4;
  // The outer ring is a round value at or above the largest, so that no lobe runs past it: on the
  // log scale the first of 1, 2, 5 × 10^k (rings a decade apart below it: a max of 14.1 gets 20,
  // 2, 0.2, 0.02 — at the next decade, 100, the outer one would be empty), on the linear one the
  // first tick past it.
  double top = vmax;
  std::vector<double> ticks;
  if (o.log) {
    top = log_axis_top(vmax);
  } else {
    ticks = nice_ticks(0, vmax, 5);
    const double step = ticks.size() >= 2 ? ticks[1] - ticks[0] : vmax;
    while (ticks.back() < vmax * (1 - 1e-9)) ticks.push_back(ticks.back() + step);
    top = ticks.back();
  }
  auto radius = [&](double v) {
    if (!o.log) return R * v / top;
    if (!(v > 0)) return 0.0;
    return R * std::max(0.0, (std::log10(v / top) + decades) / decades);
  };
  auto at = [&](double theta_deg, double r) {
    return Point{center.x + r * std::sin(deg(theta_deg)), center.y - r * std::cos(deg(theta_deg))};
  };

  // Grid: rings with value labels, spokes every 15° with angle labels.
  std::vector<double> rings;
  if (o.log) {
    for (int d = 0; d < decades; ++d) rings.push_back(top * std::pow(10.0, -d));
  } else {
    for (double v : ticks)
      if (v > 0) rings.push_back(v);
  }
  for (double v : rings) {
    std::vector<Point> arc;
    for (int k = 0; k <= int(2 * span); ++k) arc.push_back(at(-span + k, radius(v)));
    c.polyline(arc, kGrid, 1.0);
    c.text({center.x - radius(v), center.y + 16}, tick_label(v), 10.5, kMuted, Align::center);
  }
  for (int a = -int(span); a <= int(span); a += 15) {
    if (full && a == int(span)) break;  // −180° is +180°
    c.line(center, at(a, R), kGrid, 1.0);
    c.text(at(a, R + 14) + Point{0, 4}, fmt::format("{}°", std::abs(a)), 10.5, kMuted, Align::center);
  }
  c.line({center.x - R - 8, center.y}, {center.x + R + 8, center.y}, kInk, 1.2);
  // The incident direction and its mirror.
  c.line(center, at(-o.theta_i, R * 1.02), {0.2, 0.2, 0.2}, 2.0);
  c.text(at(-o.theta_i, R * 1.02 + 26), "wi", 12, kInk, Align::center, 0, true);
  c.line(center, at(o.theta_i, R), kMuted, 1.0, true);

  std::vector<LegendEntry> legend;
  for (size_t mi = 0; mi < materials.size(); ++mi) {
    for (int ch : channels) {
      std::vector<Point> pts;
      for (int k = 0; k < per; ++k) {
        const auto& row = t.rows[mi * per + k];
        pts.push_back(at(row[0], radius(row[10 + ch])));
      }
      const Color col = ch == 3 ? palette(mi) : kChannel[ch];
      c.polyline(pts, col, 2.0, ch != 3 && mi % 2 == 1);
      if (ch == 3) legend.push_back({materials[mi].name, col});
      else legend.push_back({fmt::format("{} ({})", materials[mi].name, "rgb"[ch]), col, mi % 2 == 1});
    }
  }
  // Legend at the top left, title at the top.
  double ly = 20;
  for (const auto& e : legend) {
    c.line({14, ly}, {38, ly}, e.color, 2.4, e.dashed);
    c.text({44, ly + 4}, e.label, 11.5);
    ly += 17;
  }
  const std::string what = o.times_cos ? "f(wo, wi) · cos θo" : "f(wo, wi)";
  c.text({W / 2, H - 14},
         fmt::format("{} in the plane of incidence, θi = {:g}°, φi = {:g}°, {} scale{}", what, o.theta_i, o.phi_i,
                     o.log ? "log" : "linear", o.channels == Channels::rgb ? ", per channel" : ", luminance"),
         13, kInk, Align::center, 0, true);
  c.text({W - 14, 20}, fmt::format("radius: {} in 1/sr ({}; max {})", what, o.log ? "rings at decades" : "linear", tick_label(vmax)),
         10.5, kMuted, Align::right);
  finish(c, t, out);
}

}  // namespace facet::plot
