// facet/plot/axes.h — a framed x–y plot inside a Canvas: linear or log axes with "nice" ticks,
// grid, labels, title, clipped series and a legend.
//
//   Axis                      range, log flag, label
//   nice_ticks(lo, hi, n)     about n ticks at 1, 2, 5 × 10^k
//   log_axis_top(vmax)        a log axis's outer value: the first 1, 2, 5 × 10^k ≥ vmax
//   tick_label(v)             compact label (no trailing zeros; 1e-3 style for small/large)
//   decade_label(e)           "10⁵": the labels of a log axis that spans many decades
//   XYPlot                    the frame; to_px maps data to pixels
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "facet/plot/canvas.h"

namespace facet::plot {

struct Axis {
  double min = 0, max = 1;
  bool log = false;
  std::string label;
};

std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// The outer value of a log axis for data up to `vmax` > 0: the first of 1, 2, 5 × 10^k at or above
// it (a max of 14.1 gets 20, not an empty decade to 100).
double log_axis_top(double vmax);
std::string tick_label(double v);
// A power of ten with a superscript exponent: decade_label(-3) = "10⁻³".
std::string decade_label(int e);

struct LegendEntry {
  std::string label;
  Color color;
  Dash dashed = false;
};

class XYPlot {
 public:
  // The rectangle (x, y, w, h) holds the whole plot including its labels.
  XYPlot(Canvas& canvas, double x, double y, double w, double h, Axis x_axis, Axis y_axis,
         std::string title);

  Point to_px(double x, double y) const;
  void draw_frame();
  // Draws (xs[i], ys[i]) as a line, broken where y is not finite (or ≤ 0 on a log axis).
  void series(const std::vector<double>& xs, const std::vector<double>& ys, Color c, double width = 1.8,
              Dash dashed = false);
  void hline(double y, Color c, Dash dashed, const std::string& label = "");
  void legend(const std::vector<LegendEntry>& entries, bool right, bool top);
  // The legend where it hides least (corners first, then the edges' middles and quarters): the fewest points of the series
  // (sampled along their segments) and reference lines drawn so far under its box.
  // Returns the box's top-left corner.
  Point legend(const std::vector<LegendEntry>& entries);

 private:
  double map(const Axis& a, double v, double p0, double p1) const;
  Point legend_size(const std::vector<LegendEntry>& entries);  // width, height
  void draw_legend(const std::vector<LegendEntry>& entries, double x, double y);

  Canvas& canvas_;
  double px_, py_, pw_, ph_;  // the data area
  Axis x_, y_;
  std::string title_;
  std::vector<Point> drawn_;  // points along what series() and hline() drew, in pixels
};

}  // namespace facet::plot
