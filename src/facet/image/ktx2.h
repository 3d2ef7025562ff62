// facet/image/ktx2.h — KTX 2.0 files (Khronos, "KTX File Format Specification" 2.0) of linear
// half-float RGBA images, as engines load them: one 2D image or a cube map (6 faces), with its mip
// levels, uncompressed, VK_FORMAT_R16G16B16A16_SFLOAT, a Data Format Descriptor saying linear
// Rec. 709 RGBA float. Written atomically; read back (for tests and tools) with every offset and
// length checked.
//
//   Ktx2Image                       width, height, faces (1 or 6) and levels[l][face]: RGBA floats,
//                                   max(1, width >> l) × max(1, height >> l), row 0 first
//   write_ktx2(path, image)         InputError naming the path on failure
//   read_ktx2(path)                 InputError naming the path and what is wrong
//   half_from_float, float_from_half   IEEE 754 binary16, round to nearest even
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace facet {

struct Ktx2Image {
  int width = 0, height = 0;
  int faces = 1;                                     // 1: 2D, 6: a cube map (+x −x +y −y +z −z)
  std::vector<std::vector<std::vector<float>>> levels;  // [level][face] → RGBA, row-major
};

inline constexpr uint32_t kVkFormatR16G16B16A16Sfloat = 97;

void write_ktx2(const std::string& path, const Ktx2Image& image);
Ktx2Image read_ktx2(const std::string& path);

uint16_t half_from_float(float f);
float float_from_half(uint16_t h);

}  // namespace facet
