// facet/math/shortest.h — a float as the double that prints as the float's shortest decimal:
// what facet writes where people read numbers (JSON materials, `facet fit`'s output, the bake's
// manifest, Python's attributes). A float 0.95 widened to double is 0.949999988079071; printed as
// JSON or Python's repr that is noise. shortest(0.95f) is the double 0.95, which prints as 0.95 and
// rounds back to the same float (fmt's "{}" is the shortest text that round-trips the float).
#pragma once

#include <cstdlib>
#include <string>

#include <fmt/format.h>

namespace facet {

inline double shortest(float v) {
  if (!(v == v) || v - v != 0) return double(v);  // NaN and infinities as they are
  return std::strtod(fmt::format("{}", v).c_str(), nullptr);
}

}  // namespace facet
