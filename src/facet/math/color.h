// facet/math/color.h — linear RGB colour (the library never sees sRGB-encoded values).
//
//   Rgb                          linear RGB; component-wise + − * / and scalar * /
//   mix(Rgb, Rgb, t)             see numeric.h
//   max_component, is_finite
//   luminance(c)                 Rec. 709 / sRGB luminance: importance weights of light and data
#pragma once

#include <algorithm>
#include <cmath>

namespace facet {

struct Rgb {
  float r = 0, g = 0, b = 0;

  constexpr Rgb() = default;
  constexpr Rgb(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
  constexpr explicit Rgb(float v) : r(v), g(v), b(v) {}

  constexpr float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
  constexpr float& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
  constexpr Rgb& operator+=(Rgb o) {
    r += o.r, g += o.g, b += o.b;
    return *this;
  }
};

constexpr Rgb operator+(Rgb a, Rgb c) { return {a.r + c.r, a.g + c.g, a.b + c.b}; }
constexpr Rgb operator-(Rgb a, Rgb c) { return {a.r - c.r, a.g - c.g, a.b - c.b}; }
constexpr Rgb operator*(Rgb a, Rgb c) { return {a.r * c.r, a.g * c.g, a.b * c.b}; }
constexpr Rgb operator*(Rgb a, float s) { return {a.r * s, a.g * s, a.b * s}; }
constexpr Rgb operator*(float s, Rgb a) { return a * s; }
constexpr Rgb operator/(Rgb a, float s) { return {a.r / s, a.g / s, a.b / s}; }
constexpr Rgb operator-(float s, Rgb a) { return {s - a.r, s - a.g, s - a.b}; }
constexpr bool operator==(Rgb a, Rgb c) { return a.r == c.r && a.g == c.g && a.b == c.b; }

inline float max_component(Rgb a) { return std::max({a.r, a.g, a.b}); }
inline float luminance(Rgb c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }
inline float min_component(Rgb a) { return std::min({a.r, a.g, a.b}); }
inline bool is_finite(Rgb a) {
  return std::isfinite(a.r) && std::isfinite(a.g) && std::isfinite(a.b);
}

}  // namespace facet
