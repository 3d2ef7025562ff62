// facet/plot/common.h — helpers shared by the views (internal to facet/plot).
//
//   deg, dir_deg            degrees to radians; a direction from (θ, φ) in degrees
//   channel_value(f, c)     a channel (0–2) or the luminance (−1) of an RGB value
//   finish(canvas, table, out)   writes the CSV (atomically) when asked, then the picture
//   colormap(t)             Green's cubehelix, t ∈ [0, 1] → display RGB, brightness = t
#pragma once

#include <cmath>
#include <cstdint>

#include "facet/bsdf/material.h"
#include "facet/file.h"
#include "facet/math/numeric.h"
#include "facet/plot/canvas.h"
#include "facet/plot/views.h"

namespace facet::plot {

inline constexpr double kLogDecades = 4;  // the slice's log scale: its span below its top

inline double deg(double d) { return d * M_PI / 180.0; }

inline Vec3 dir_deg(double theta, double phi) {
  const double t = deg(theta), p = deg(phi);
  return {static_cast<float>(std::sin(t) * std::cos(p)), static_cast<float>(std::sin(t) * std::sin(p)),
          static_cast<float>(std::cos(t))};
}

inline double channel_value(Rgb f, int channel) {
  return channel < 0 ? double(disney_luminance(f)) : double(f[channel]);
}

inline void finish(Canvas& canvas, const Table& table, const Output& out) {
  if (!out.csv_path.empty()) write_file_atomic(out.csv_path, table.to_csv());
  canvas.finish();
}

// Green's cubehelix (D. A. Green 2011, "A colour scheme for the display of astronomical intensity
// images", Bull. Astr. Soc. India 39, 289), with his default parameters: start colour 0.5,
// −1.5 rotations, hue 1, gamma 1. A helix around the grey diagonal whose perturbation is
// perpendicular to perceived brightness, so 0.30 R + 0.59 G + 0.11 B = t exactly (where no channel
// clips): the order of values reads without a legend and survives greyscale printing.
inline Color colormap(double t) {
  t = std::clamp(t, 0.0, 1.0);
  constexpr double start = 0.5, rotations = -1.5, hue = 1.0;
  const double phi = 2.0 * M_PI * (start / 3.0 + rotations * t);
  const double amp = hue * t * (1.0 - t) / 2.0, c = std::cos(phi), s = std::sin(phi);
  return {std::clamp(t + amp * (-0.14861 * c + 1.78277 * s), 0.0, 1.0),
          std::clamp(t + amp * (-0.29227 * c - 0.90649 * s), 0.0, 1.0),
          std::clamp(t + amp * (1.97294 * c), 0.0, 1.0)};
}

inline uint8_t to_byte(double v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

}  // namespace facet::plot
