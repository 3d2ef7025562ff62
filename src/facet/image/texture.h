// facet/image/texture.h — textures for shading and lights, and reading images from files.
//
//   Texture                  width × height × 4 floats, linear; colour textures are decoded from
//                            sRGB when they are made (DESIGN: sRGB only at the edges)
//     lookup(uv)             bilinear (or nearest) with the glTF sampler's wrap modes; uv (0, 0)
//                            is the top-left corner of the image, as in glTF
//   texture_from_8bit(...)   8- or 16-bit channels (1–4 of them) from a decoder
//   read_image(path)         (image/read_image.cpp) PNG / JPEG (8 bit, sRGB-decoded when asked),
//                            Radiance HDR (read_hdr, image/hdr.cpp: truncation is an error),
//                            OpenEXR and PFM (linear) into a Texture; InputError naming the file
//                            and place otherwise
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/math/vec.h"

namespace facet {

enum class Wrap { repeat, clamp_to_edge, mirrored_repeat };

struct Texture {
  int width = 0, height = 0;
  std::vector<float> texels;  // RGBA, row 0 at the top
  Wrap wrap_s = Wrap::repeat, wrap_t = Wrap::repeat;
  bool nearest = false;

  std::array<float, 4> texel(int x, int y) const {
    const float* p = &texels[(size_t(y) * size_t(width) + size_t(x)) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
  std::array<float, 4> lookup(Vec2 uv) const;
  std::array<float, 4> average() const;
};

// `bits` 8 or 16; `srgb` decodes the colour channels (never alpha).
Texture texture_from_pixels(const void* data, int width, int height, int channels, int bits, bool srgb);
Texture read_image(const std::string& path, bool srgb);
// An environment map by its extension: .hdr, .exr, .pfm as they are (linear radiance); an 8-bit
// .png or .jpg decoded from sRGB as radiance in [0, 1], with `note` saying so (the CLI prints it:
// an LDR panorama clips the sun and the sky's range); anything else an InputError naming the file.
Texture read_environment_image(const std::string& path, std::string* note = nullptr);
// Radiance RGBE alone (image/hdr.cpp, no image library): what the WebAssembly explorer reads.
Texture read_hdr(const std::string& path);

}  // namespace facet
