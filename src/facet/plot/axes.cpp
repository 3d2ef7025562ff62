// facet/plot/axes.cpp — see axes.h.
#include "facet/plot/axes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace facet::plot {

XYPlot::XYPlot(Canvas& canvas, double x, double y, double w, double h, Axis x_axis, Axis y_axis,
               std::string title)
    : canvas_(canvas), x_(std::move(x_axis)), y_(std::move(y_axis)), title_(std::move(title)) {
  const double left = 64, right = 14, top = title_.empty() ? 14 : 34, bottom = 48;
  px_ = x + left, py_ = y + top, pw_ = w - left - right, ph_ = h - top - bottom;
}

double XYPlot::map(const Axis& a, double v, double p0, double p1) const {
  double t;
  if (a.log) {
    t = (std::log10(v) - std::log10(a.min)) / (std::log10(a.max) - std::log10(a.min));
  } else {
    t = (v - a.min) / (a.max - a.min);
  }
  return p0 + t * (p1 - p0);
}

Point XYPlot::to_px(double x, double y) const {
  return {map(x_, x, px_, px_ + pw_), map(y_, y, py_ + ph_, py_)};
}

void XYPlot::draw_frame() {
  canvas_.rect(px_, py_, pw_, ph_, {0.985, 0.985, 0.99});
  const double fs = 11.5;
  // x ticks and grid
  for (double t : nice_ticks(x_.min, x_.max, 6)) {
    const Point p = to_px(t, y_.log ? y_.min : y_.min);
    canvas_.line({p.x, py_}, {p.x, py_ + ph_}, kGrid, 1.0);
    canvas_.line({p.x, py_ + ph_}, {p.x, py_ + ph_ + 5}, kInk, 1.0);
    canvas_.text({p.x, py_ + ph_ + 18}, tick_label(t), fs, kInk, Align::center);
  }
  // y ticks and grid
  // A log axis is labelled in one style: plain numbers while they are short, else every decade
  // as a power of ten (not "10000" beside "1e5").
  std::vector<std::pair<double, std::string>> yt;
  if (y_.log) {
    const int e0 = static_cast<int>(std::ceil(std::log10(y_.min) - 1e-9));
    const int e1 = static_cast<int>(std::floor(std::log10(y_.max) + 1e-9));
    const bool powers = e0 < -2 || e1 > 3;
    for (int e = e0; e <= e1; ++e) yt.push_back({std::pow(10.0, e), powers ? decade_label(e) : tick_label(std::pow(10.0, e))});
  } else {
    for (double t : nice_ticks(y_.min, y_.max, 6)) yt.push_back({t, tick_label(t)});
  }
  for (const auto& [t, label] : yt) {
    const Point p = to_px(x_.min, t);
    canvas_.line({px_, p.y}, {px_ + pw_, p.y}, kGrid, 1.0);
    canvas_.line({px_ - 5, p.y}, {px_, p.y}, kInk, 1.0);
    canvas_.text({px_ - 8, p.y + 4}, label, fs, kInk, Align::right);
  }
  // frame, labels, title
  canvas_.polyline({{px_, py_}, {px_ + pw_, py_}, {px_ + pw_, py_ + ph_}, {px_, py_ + ph_}, {px_, py_}}, kInk, 1.0);
  canvas_.text({px_ + pw_ / 2, py_ + ph_ + 38}, x_.label, 12.5, kInk, Align::center);
  canvas_.text({px_ - 50, py_ + ph_ / 2}, y_.label, 12.5, kInk, Align::center, M_PI / 2);
  if (!title_.empty()) canvas_.text({px_ + pw_ / 2, py_ - 12}, title_, 14, kInk, Align::center, 0, true);
}

namespace {

// Points every few pixels along the segment a → b, for the legend's placement.
void sample_segment(std::vector<Point>& out, Point a, Point b) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::clamp(static_cast<int>(len / 3.0), 1, 4096);
  for (int i = 0; i < n; ++i) {
    const double t = double(i) / n;
    out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
  }
  out.push_back(b);
}

}  // namespace

void XYPlot::series(const std::vector<double>& xs, const std::vector<double>& ys, Color c, double width, Dash dashed) {
  canvas_.clip(px_, py_, pw_, ph_);
  std::vector<Point> run;
  for (size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
    const bool ok = std::isfinite(ys[i]) && (!y_.log || ys[i] > 0);
    if (!ok) {
      canvas_.polyline(run, c, width, dashed);
      run.clear();
      continue;
    }
    // Keep far-out points finite on screen (log of huge values, lines through the frame).
    Point p = to_px(xs[i], ys[i]);
    p.y = std::clamp(p.y, py_ - 4 * ph_, py_ + 5 * ph_);
    if (!run.empty()) sample_segment(drawn_, run.back(), p);
    run.push_back(p);
  }
  canvas_.polyline(run, c, width, dashed);
  canvas_.unclip();
}

void XYPlot::hline(double y, Color c, Dash dashed, const std::string& label) {
  const Point p = to_px(x_.min, y);
  if (p.y < py_ || p.y > py_ + ph_) return;
  canvas_.line({px_, p.y}, {px_ + pw_, p.y}, c, 1.2, dashed);
  sample_segment(drawn_, {px_, p.y}, {px_ + pw_, p.y});
  // At the right end, clear of the line: the curves a reference line marks run through its left.
  if (!label.empty()) canvas_.text({px_ + pw_ - 6, p.y - 7}, label, 11, c, Align::right);
}

namespace {
constexpr double kLegendFont = 11.5, kLegendLine = 17;
}

Point XYPlot::legend_size(const std::vector<LegendEntry>& entries) {
  double w = 0;
  for (const auto& e : entries) w = std::max(w, canvas_.text_width(e.label, kLegendFont));
  return {w + 40, kLegendLine * entries.size() + 8};
}

void XYPlot::legend(const std::vector<LegendEntry>& entries, bool right, bool top) {
  if (entries.empty()) return;
  const auto [w, h] = legend_size(entries);
  draw_legend(entries, right ? px_ + pw_ - w - 8 : px_ + 8, top ? py_ + 8 : py_ + ph_ - h - 8);
}

void XYPlot::draw_legend(const std::vector<LegendEntry>& entries, double x, double y) {
  const auto [w, h] = legend_size(entries);
  const double fs = kLegendFont, line_h = kLegendLine;
  canvas_.rect(x, y, w, h, {1, 1, 1, 0.88});
  for (size_t i = 0; i < entries.size(); ++i) {
    const double ly = y + 4 + line_h * (i + 0.5);
    canvas_.line({x + 6, ly}, {x + 28, ly}, entries[i].color, 2.2, entries[i].dashed);
    canvas_.text({x + 34, ly + 4}, entries[i].label, fs);
  }
}

Point XYPlot::legend(const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return {px_, py_};
  const auto [w, h] = legend_size(entries);
  // Candidates: the four corners first (ties keep the earlier: top right, top left, bottom right,
  // bottom left), then the edges' middles and quarter heights.
  std::vector<Point> at;
  const double x0 = px_ + 8, x2 = px_ + pw_ - w - 8, y0 = py_ + 8, y4 = py_ + ph_ - h - 8;
  for (double y : {y0, y4})
    for (double x : {x2, x0}) at.push_back({x, y});
  for (double fy : {0.25, 0.5, 0.75})
    for (double x : {x2, x0, (x0 + x2) / 2}) at.push_back({x, y0 + fy * (y4 - y0)});
  at.push_back({(x0 + x2) / 2, y0});
  at.push_back({(x0 + x2) / 2, y4});
  size_t best = 0, best_hidden = SIZE_MAX;
  for (size_t k = 0; k < at.size(); ++k) {
    size_t hidden = 0;
    for (const Point& p : drawn_)
      hidden += p.x >= at[k].x - 3 && p.x <= at[k].x + w + 3 && p.y >= at[k].y - 3 && p.y <= at[k].y + h + 3;
    if (hidden < best_hidden) best_hidden = hidden, best = k;
  }
  draw_legend(entries, at[best].x, at[best].y);
  return at[best];
}


}  // namespace facet::plot
