// facet/image/decode.h — PNG and JPEG from bytes, with decoders written for untrusted input
// (Debian's libpng and libjpeg-turbo; stb_image is not one: issue 18 found out-of-bounds writes in
// its Huffman tables). The format is sniffed from the signature, never from a file name, and the
// size in the header is checked against kMaxImagePixels before any pixel memory is allocated.
//
//   decode_image(bytes, size, name)  8- or 16-bit channels, 1–4 of them (grey, grey+alpha, RGB,
//                                    RGBA; palettes and low bit depths expanded), row 0 at the top,
//                                    16-bit samples in native byte order; InputError "NAME: ..."
//   check_image_size(name, w, h)     the one size limit of every image reader (1 GiB of float
//                                    RGBA texels: 8192 × 8192)
//   kMaxImagePixels
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "facet/error.h"

namespace facet {

inline constexpr size_t kMaxImagePixels = size_t(1) << 26;

struct DecodedImage {
  int width = 0, height = 0, channels = 0, bits = 8;
  std::vector<uint8_t> data;  // width × height × channels samples of bits/8 bytes
};

DecodedImage decode_image(const uint8_t* bytes, size_t size, const std::string& name);
inline bool image_size_ok(long long width, long long height) {
  return width > 0 && height > 0 && width <= 65536 && height <= 65536 && size_t(width) * size_t(height) <= kMaxImagePixels;
}
// Header-only (with image_size_ok), so that the readers without an image library share it.
inline void check_image_size(const std::string& name, long long width, long long height) {
  if (!image_size_ok(width, height))
    throw InputError(fmt::format("{}: image size {}x{} is empty or too large (at most {} pixels)", name, width, height, kMaxImagePixels));
}

}  // namespace facet
