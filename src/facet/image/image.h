// facet/image/image.h — linear RGB float images and their files: PNG (sRGB, 8 bit, tone mapped),
// OpenEXR (float, linear, with metadata) and PFM (float, for scripts). Every writer is atomic
// (a temporary file, then a rename) and reports failure as InputError naming the path.
//
//   Image                      width × height linear RGB, row 0 at the top
//   ToneMap                    none (linear, clipped by the 8-bit encoding), clamp, neutral
//                              (the Khronos PBR Neutral curve)
//   tone_map(c, mode)          one colour through the curve
//   write_png / write_exr / write_pfm
//   read_pfm                   for tests and scripts
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "facet/math/color.h"

namespace facet {

struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(size_t(w) * h) {}
  Rgb& at(int x, int y) { return pixels[size_t(y) * width + x]; }
  const Rgb& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

enum class ToneMap { none, clamp, neutral };

// One metadata entry: text in a PNG; in an EXR a typed attribute (string, int or float), as
// OpenEXR has them, so that tools read counts and times as numbers.
struct MetaEntry {
  enum class Type { string, int32, float32 };
  std::string key, value;
  Type type = Type::string;
};
using Metadata = std::vector<MetaEntry>;

Rgb tone_map(Rgb c, ToneMap mode);
double srgb_from_linear(double x);

// `text`: tEXt chunks (facet:runId pairs a PNG with the EXR written beside it).
void write_png(const std::string& path, const Image& img, float exposure = 0.0f, ToneMap tm = ToneMap::neutral,
               const Metadata& text = {});
// The EXR also carries the standard `chromaticities` attribute: linear Rec. 709 / sRGB primaries
// with a D65 white, which is what facet's pixels are.
// `extra`: more float channels (AOVs: "albedo.R", "N.X", "Z", ...), pixel i of each at
// data[i * stride], in the image's layout.
struct ExrChannel {
  std::string name;
  const float* data = nullptr;
  size_t stride = 1;  // in floats
};
void write_exr(const std::string& path, const Image& img, const Metadata& meta = {}, const std::vector<ExrChannel>& extra = {});
void write_pfm(const std::string& path, const Image& img);
// 16-bit linear PNG (gAMA 1.0) of 3 or 4 channels, samples row-major, native-endian: for lookup
// tables whose values lie in [0, 1].
void write_png16(const std::string& path, int width, int height, int channels, const std::vector<uint16_t>& samples);
Image read_pfm(const std::string& path);

}  // namespace facet
