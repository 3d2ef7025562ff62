// facet/plot/ticks.cpp — axis values and their labels (axes.h), apart from the drawing: the
// WebAssembly explorer labels its colour bar with them and has no Cairo.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "facet/plot/axes.h"

namespace facet::plot {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + step * 1e-9; t += step) ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

std::string tick_label(double v) {
  if (v == 0) return "0";
  const double a = std::abs(v);
  if (a >= 1e5 || a < 1e-3) {
    const int e = static_cast<int>(std::floor(std::log10(a) + 1e-9));
    const double m = v / std::pow(10.0, e);
    if (std::abs(m - std::round(m)) < 1e-9 && std::abs(std::round(m)) == 1) return fmt::format("{}1e{}", m < 0 ? "-" : "", e);
    return fmt::format("{:.3g}e{}", m, e);
  }
  // Three significant digits, no exponent, no trailing zeros: 10000, 4.32, 0.0432.
  const int decimals = std::max(0, 2 - static_cast<int>(std::floor(std::log10(a))));
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

std::string decade_label(int e) {
  static const char* const digits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string s = "10";
  if (e < 0) s += "⁻";
  const std::string d = std::to_string(std::abs(e));
  for (char ch : d) s += digits[ch - '0'];
  return s;
}

double log_axis_top(double vmax) {
  const double decade = std::pow(10.0, std::floor(std::log10(vmax)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * decade >= vmax * (1 - 1e-9)) return m * decade;
  return 10 * decade;
}

}  // namespace facet::plot
