// facet/plot/slice.cpp — the θh × θd image slice of the BRDF for a fixed φd (Burley 2012, the
// figures of §4): θh across, θd up, false colour, with a colour bar. Several materials are drawn
// side by side on one shared colour scale.
#include <algorithm>

#include <fmt/format.h>

#include "facet/bsdf/rusinkiewicz.h"
#include "facet/plot/axes.h"
#include "facet/plot/common.h"

namespace facet::plot {

std::string slice_title(const SliceOptions& o, bool grey, double log_top) {
  const std::string what = o.channel < 0 ? "luminance" : std::string(1, "RGB"[o.channel]);
  const std::string scale = o.log ? fmt::format("log scale, saturating above {}", tick_label(log_top))
                                  : fmt::format("(f·2^{:g})^(1/{:g})", o.exposure, o.gamma);
  return fmt::format("f(θh, θd) at φd = {:g}°, φh = {:g}° — {}, {}{}", o.phi_d, o.phi_h, what, scale, grey ? "; grey: below the horizon" : "");
}


void plot_slice(const std::vector<MaterialSpec>& materials, const SliceOptions& o, const Output& out) {
  Table all;
  std::vector<Table> tables;
  std::vector<double> values;
  for (const MaterialSpec& m : materials) {
    tables.push_back(slice_data(m, o));
    for (const auto& row : tables.back().rows)
      values.push_back(row[12]);
    all.columns = {"material"};
    for (const auto& col : tables.back().columns) all.columns.push_back(col);
    for (const auto& row : tables.back().rows) {
      all.labels.push_back(m.name);
      all.rows.push_back(row);
    }
  }
  // The log scale's top: the 99th percentile, not the largest value — the grazing row reaches
  // 10⁴ and would push everything else below the scale's four decades. Above it: saturated.
  const double vmax = slice_log_top(std::move(values));
  auto normalised = [&](double v) { return slice_display(v, o, vmax); };

  const double bar_w = 120, top = 56, bottom = 52, left = 58, gap = 26;
  const size_t k = materials.size();
  const double W = out.width;
  // Height 0: as tall as the squares need, no empty band under them.
  const double fit = std::max(16.0, (W - left - bar_w - gap * double(k - 1)) / double(k));
  const double H = out.height > 0 ? out.height : std::round(top + fit + bottom);
  Canvas c(out.path, out.width, static_cast<int>(H));
  const double side = std::max(16.0, std::min(fit, H - top - bottom));
  const double left_used = left + std::max(0.0, (W - left - bar_w - gap * double(k - 1) - side * double(k)) / 2);
  const int n = o.resolution;
  bool grey = false;  // a pixel below the horizon (no value) is drawn grey; the title says so then
  for (size_t mi = 0; mi < k; ++mi) {
    std::vector<uint8_t> rgb(size_t(n) * n * 3);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double v = tables[mi].rows[size_t(j) * n + i][12];
        const Color col = std::isfinite(v) ? colormap(normalised(v)) : Color{0.8, 0.8, 0.8};
        grey = grey || !std::isfinite(v);
        uint8_t* p = &rgb[(size_t(n - 1 - j) * n + i) * 3];  // θd up: row 0 is the top (θd = 90°)
        p[0] = to_byte(col.r), p[1] = to_byte(col.g), p[2] = to_byte(col.b);
      }
    }
    const double x0 = left_used + double(mi) * (side + gap), y0 = top;
    c.image(rgb, n, n, x0, y0, side, side);
    c.polyline({{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}, {x0, y0}}, kInk, 1.0);
    for (int a = 0; a <= 90; a += 15) {
      const double px = x0 + side * a / 90.0, py = y0 + side * (1 - a / 90.0);
      c.line({px, y0 + side}, {px, y0 + side + 5}, kInk);
      c.text({px, y0 + side + 18}, fmt::format("{}", a), 10.5, kInk, Align::center);
      if (mi == 0) {
        c.line({x0 - 5, py}, {x0, py}, kInk);
        c.text({x0 - 8, py + 4}, fmt::format("{}", a), 10.5, kInk, Align::right);
      }
    }
    c.text({x0 + side / 2, y0 + side + 36}, "θh (degrees)", 12, kInk, Align::center);
    c.text({x0 + side / 2, y0 - 10}, materials[mi].name, 12.5, kInk, Align::center, 0, true);
  }
  c.text({left_used - 40, top + side / 2}, "θd (degrees)", 12, kInk, Align::center, M_PI / 2);

  // Colour bar, labelled in f.
  const double bx = left_used + double(k) * side + double(k - 1) * gap + 24, bh = side;
  const int steps = 256;
  std::vector<uint8_t> bar(size_t(steps) * 3);
  for (int s = 0; s < steps; ++s) {
    const Color col = colormap(1.0 - (s + 0.5) / steps);
    bar[s * 3] = to_byte(col.r), bar[s * 3 + 1] = to_byte(col.g), bar[s * 3 + 2] = to_byte(col.b);
  }
  c.image(bar, 1, steps, bx, top, 16, bh);
  c.polyline({{bx, top}, {bx + 16, top}, {bx + 16, top + bh}, {bx, top + bh}, {bx, top}}, kInk, 0.8);
  for (const auto& [v, t] : slice_colorbar_ticks(o, vmax, 16.0 / bh)) {
    const double y = top + bh * (1 - t);
    c.line({bx + 16, y}, {bx + 21, y}, kInk);
    c.text({bx + 24, y + 4}, tick_label(v), 10.5, kInk);
  }
  c.text({bx + 84, top + bh / 2}, "f (1/sr)", 12, kInk, Align::center, M_PI / 2);
  c.text({W / 2, 24}, slice_title(o, grey, vmax),
         13.5, kInk, Align::center, 0, true);
  finish(c, all, out);
}

}  // namespace facet::plot
