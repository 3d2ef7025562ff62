// facet/image/tone.cpp — tone_map and srgb_from_linear (see image.h), apart from the image-file
// writers, so that the WebAssembly explorer (web/) shows its sphere through the same curve.
#include <algorithm>
#include <cmath>

#include "facet/image/image.h"
#include "facet/math/numeric.h"

namespace facet {

// Khronos PBR Neutral tone mapper (Khronos 3D Commerce, 2024): linear up to 0.76, then a
// rational shoulder to 1 that keeps hue, with a small desaturation of the brightest colours.
Rgb tone_map(Rgb c, ToneMap mode) {
  if (mode == ToneMap::none) return c;
  if (mode == ToneMap::clamp) return {std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f), std::clamp(c.b, 0.0f, 1.0f)};
  constexpr float start = 0.8f - 0.04f, desaturation = 0.15f;
  const float x = std::min({c.r, c.g, c.b});
  const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
  c = c - Rgb(offset);
  const float peak = std::max({c.r, c.g, c.b});
  if (peak < start) return c;
  const float d = 1.0f - start;
  const float new_peak = 1.0f - d * d / (peak + d - start);
  c = c * (new_peak / peak);
  const float g = 1.0f - 1.0f / (desaturation * (peak - new_peak) + 1.0f);
  return mix(c, Rgb(new_peak), g);
}

double srgb_from_linear(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

}  // namespace facet
