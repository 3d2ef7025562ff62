// facet/image/hdr.cpp — read_hdr (see texture.h): Radiance RGBE without any image library, so
// that the explorer's WebAssembly build (web/) reads the same environment maps as the renderer.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/image/decode.h"
#include "facet/image/texture.h"

namespace facet {

// Radiance RGBE (.hdr), read here rather than by stb_image so that truncated or malformed files
// are errors instead of silently black rows. Header lines up to an empty line, a resolution line
// "-Y H +X W", then H scanlines, each flat or in the new run-length encoding (Ward, "Real
// Pixels", Graphics Gems II; the Radiance file format notes).
Texture read_hdr(const std::string& path) {
  const std::string bytes = read_input_file(path, "Radiance HDR image");
  size_t pos = 0;
  int line_no = 0;
  const auto line = [&]() -> std::string {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string::npos || end - pos > 4096) throw InputError(fmt::format("{}: line {}: truncated Radiance header", path, line_no + 1));
    std::string l = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    return l;
  };
  const std::string magic = line();
  if (magic.rfind("#?", 0) != 0) throw InputError(fmt::format("{}: line 1: not a Radiance HDR file (no #? signature)", path));
  for (std::string l = line(); !l.empty(); l = line())
    if (l.rfind("FORMAT=", 0) == 0 && l != "FORMAT=32-bit_rle_rgbe")
      throw InputError(fmt::format("{}: line {}: unsupported {}", path, line_no, printable(l)));
  const std::string res = line();
  int h = 0, w = 0;
  char extra = 0;
  if (std::sscanf(res.c_str(), "-Y %d +X %d%c", &h, &w, &extra) != 2)
    throw InputError(fmt::format("{}: line {}: unsupported resolution line '{}' (expected -Y H +X W)", path, line_no, printable(res)));
  check_image_size(path, w, h);
  // The smallest a scanline can be: 4 bytes flat per pixel, or, run-length encoded, a 4-byte
  // marker and 4 channels of runs of at most 127 (2 bytes each). A file shorter than h of them
  // is truncated: refused before the image is allocated.
  const double min_line = (w >= 8 && w < 32768) ? 4.0 + 8.0 * std::ceil(w / 127.0) : 4.0 * w;
  if (double(bytes.size() - pos) < min_line * h)
    throw InputError(fmt::format("{}: truncated: {} bytes of pixels cannot hold {}x{}", path, bytes.size() - pos, w, h));
  Texture t;
  t.width = w, t.height = h;
  t.texels.resize(size_t(w) * size_t(h) * 4);
  std::vector<uint8_t> scan(size_t(w) * 4);
  const auto need = [&](size_t n, int y) {
    if (pos + n > bytes.size()) throw InputError(fmt::format("{}: truncated at scanline {} of {}", path, y, h));
  };
  const auto byte = [&](int y) {
    need(1, y);
    return uint8_t(bytes[pos++]);
  };
  for (int y = 0; y < h; ++y) {
    need(4, y);
    const uint8_t b0 = uint8_t(bytes[pos]), b1 = uint8_t(bytes[pos + 1]), b2 = uint8_t(bytes[pos + 2]), b3 = uint8_t(bytes[pos + 3]);
    if (w >= 8 && w < 32768 && b0 == 2 && b1 == 2 && ((b2 << 8) | b3) == w) {
      pos += 4;
      for (int c = 0; c < 4; ++c) {
        int x = 0;
        while (x < w) {
          int count = byte(y);
          if (count > 128) {
            count -= 128;
            if (x + count > w) throw InputError(fmt::format("{}: scanline {}: run past the end of the line", path, y));
            const uint8_t v = byte(y);
            for (int k = 0; k < count; ++k) scan[size_t(4 * (x++) + c)] = v;
          } else {
            if (count == 0 || x + count > w) throw InputError(fmt::format("{}: scanline {}: bad run length", path, y));
            need(size_t(count), y);
            for (int k = 0; k < count; ++k) scan[size_t(4 * (x++) + c)] = uint8_t(bytes[pos++]);
          }
        }
      }
    } else {
      need(size_t(w) * 4, y);  // flat scanline
      std::copy(bytes.begin() + ptrdiff_t(pos), bytes.begin() + ptrdiff_t(pos + size_t(w) * 4), scan.begin());
      pos += size_t(w) * 4;
    }
    for (int x = 0; x < w; ++x) {
      const uint8_t* p = &scan[size_t(4 * x)];
      const float f = p[3] ? std::ldexp(1.0f, int(p[3]) - 136) : 0.0f;
      float* o = &t.texels[(size_t(y) * size_t(w) + size_t(x)) * 4];
      o[0] = float(p[0]) * f, o[1] = float(p[1]) * f, o[2] = float(p[2]) * f, o[3] = 1.0f;
    }
  }
  return t;
}

}  // namespace facet
