// facet/plot/albedo.cpp — directional albedo E(θo) = ∫ f(wo, wi) cos θi dωi against θo, estimated
// with each BRDF's own importance sampling (analysis/checks.h), with the line y = 1 marked: above
// it a surface reflects more than it receives. A transmissive material's is of flux, over the
// sphere, drawn with its reflected and transmitted parts.
#include <algorithm>

#include <fmt/format.h>

#include "facet/analysis/checks.h"
#include "facet/plot/axes.h"
#include "facet/plot/common.h"

namespace facet::plot {

void plot_albedo(const std::vector<MaterialSpec>& materials, const AlbedoOptions& o, const Output& out) {
  const Table t = albedo_data(materials, o);
  double ymax = 1.1;
  for (const auto& row : t.rows) ymax = std::max(ymax, 1.05 * std::max({row[1], row[2], row[3]}));
  Canvas c(out.path, out.width, out.height);
  XYPlot p(c, 0, 0, out.width, out.height, {0, 90, false, "θo (degrees from the normal)"},
           {0, ymax, false, o.channels == Channels::rgb ? "albedo per channel" : "albedo (luminance)"},
           fmt::format("Directional albedo E(θo) = ∫ f cos θi dωi{}", o.white ? ", baseColor white" : ""));
  p.draw_frame();
  p.hline(1.0, {0.75, 0.1, 0.1}, true, "E = 1: reflects all it receives");
  const size_t per = t.rows.size() / std::max<size_t>(1, materials.size());
  std::vector<LegendEntry> legend;
  for (size_t mi = 0; mi < materials.size(); ++mi) {
    std::vector<double> xs;
    std::vector<double> ys[3];
    for (size_t k = 0; k < per; ++k) {
      const auto& row = t.rows[mi * per + k];
      xs.push_back(row[0]);
      if (o.channels == Channels::rgb) {
        for (int ch = 0; ch < 3; ++ch) ys[ch].push_back(row[1 + ch]);
      } else {
        ys[0].push_back(row[7]);
      }
    }
    const bool transmissive = brdf_of(materials[mi]).transmissive();
    if (transmissive) {
      // Reflectance (dashed) and transmittance (dotted) beside their sum.
      std::vector<double> r, tr;
      for (size_t k = 0; k < per; ++k) r.push_back(t.rows[mi * per + k][8]), tr.push_back(t.rows[mi * per + k][9]);
      p.series(xs, r, palette(mi), 1.6, Dash::dashed);
      p.series(xs, tr, palette(mi), 2.2, Dash::dotted);
      legend.push_back({materials[mi].name + ": reflected", palette(mi), Dash::dashed});
      legend.push_back({materials[mi].name + ": transmitted", palette(mi), Dash::dotted});
    }
    if (o.channels == Channels::rgb) {
      const Color ch_col[] = {{0.85, 0.15, 0.15}, {0.15, 0.65, 0.2}, {0.15, 0.3, 0.9}};
      for (int ch = 0; ch < 3; ++ch) p.series(xs, ys[ch], ch_col[ch], 1.8, mi % 2 == 1);
      legend.push_back({materials[mi].name, kInk, mi % 2 == 1});
    } else {
      // ±2 standard errors as a band (the channels share their samples, so the luminance's
      // standard error is the same weighted sum of theirs).
      std::vector<Point> band;
      for (size_t k = 0; k < per; ++k) {
        const auto& row = t.rows[mi * per + k];
        band.push_back(p.to_px(row[0], row[7] + 2 * (0.3 * row[4] + 0.6 * row[5] + 0.1 * row[6])));
      }
      for (size_t k = per; k-- > 0;) {
        const auto& row = t.rows[mi * per + k];
        band.push_back(p.to_px(row[0], row[7] - 2 * (0.3 * row[4] + 0.6 * row[5] + 0.1 * row[6])));
      }
      Color fill = palette(mi);
      fill.a = 0.25;
      c.polygon(band, fill);
      p.series(xs, ys[0], palette(mi));
      legend.push_back({materials[mi].name + (transmissive ? ": sum" : ""), palette(mi)});
    }
  }
  p.legend(legend);
  c.text({out.width - 10.0, out.height - 8.0}, "bands: ±2 standard errors", 10, kMuted, Align::right);
  finish(c, t, out);
}

}  // namespace facet::plot
