// facet/image/texture.cpp — see texture.h.
#include "facet/image/texture.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <fstream>
#include <iterator>
#include <map>

#include <ImfArray.h>
#include <ImfIO.h>
#include <ImfRgbaFile.h>
#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/image/decode.h"
#include "facet/image/image.h"

namespace facet {

namespace {

int wrap(int i, int n, Wrap mode) {
  switch (mode) {
    case Wrap::clamp_to_edge:
      return std::clamp(i, 0, n - 1);
    case Wrap::mirrored_repeat: {
      const int period = 2 * n;
      int k = i % period;
      if (k < 0) k += period;
      return k < n ? k : period - 1 - k;
    }
    case Wrap::repeat:
    default: {
      int k = i % n;
      return k < 0 ? k + n : k;
    }
  }
}

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

}  // namespace

std::array<float, 4> Texture::lookup(Vec2 uv) const {
  if (width <= 0 || height <= 0) return {1, 1, 1, 1};
  // Texel centres sit at half-integers: x = u·w − ½.
  const float fx = uv.x * float(width) - 0.5f, fy = uv.y * float(height) - 0.5f;
  if (!std::isfinite(fx) || !std::isfinite(fy)) return texel(0, 0);
  // Far-away coordinates would overflow int; the wrap modes make them periodic or clamped anyway.
  const auto to_int = [](float v) { return int(std::clamp(v, -1e8f, 1e8f)); };
  if (nearest) {
    const int x = wrap(to_int(std::floor(fx + 0.5f)), width, wrap_s), y = wrap(to_int(std::floor(fy + 0.5f)), height, wrap_t);
    return texel(x, y);
  }
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float tx = fx - x0f, ty = fy - y0f;
  const int x0 = to_int(x0f), y0 = to_int(y0f);
  const int xa = wrap(x0, width, wrap_s), xb = wrap(x0 + 1, width, wrap_s);
  const int ya = wrap(y0, height, wrap_t), yb = wrap(y0 + 1, height, wrap_t);
  const auto a = texel(xa, ya), b = texel(xb, ya), c = texel(xa, yb), d = texel(xb, yb);
  std::array<float, 4> r{};
  for (int k = 0; k < 4; ++k) r[size_t(k)] = (1 - ty) * ((1 - tx) * a[size_t(k)] + tx * b[size_t(k)]) + ty * ((1 - tx) * c[size_t(k)] + tx * d[size_t(k)]);
  return r;
}

std::array<float, 4> Texture::average() const {
  std::array<double, 4> s{};
  const size_t n = size_t(width) * size_t(height);
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < 4; ++k) s[k] += double(texels[4 * i + k]);
  std::array<float, 4> r{};
  for (size_t k = 0; k < 4; ++k) r[k] = n ? float(s[k] / double(n)) : 0.0f;
  return r;
}

Texture texture_from_pixels(const void* data, int width, int height, int channels, int bits, bool srgb) {
  Texture t;
  t.width = width, t.height = height;
  const size_t n = size_t(width) * size_t(height);
  t.texels.assign(n * 4, 1.0f);
  const float scale = bits == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;
  // An 8-bit sRGB decode table: exact and fast for large textures.
  std::array<float, 256> lut{};
  for (int i = 0; i < 256; ++i) lut[size_t(i)] = srgb ? srgb_to_linear(float(i) / 255.0f) : float(i) / 255.0f;
  for (size_t i = 0; i < n; ++i) {
    float v[4] = {0, 0, 0, 1};
    for (int c = 0; c < channels && c < 4; ++c) {
      const size_t k = i * size_t(channels) + size_t(c);
      const bool colour = c < 3 && !(channels == 2 && c == 1);  // grey+alpha: channel 1 is alpha
      if (bits == 16) {
        const float x = float(static_cast<const uint16_t*>(data)[k]) * scale;
        v[c] = srgb && colour ? srgb_to_linear(x) : x;
      } else {
        const uint8_t x = static_cast<const uint8_t*>(data)[k];
        v[c] = colour ? lut[x] : float(x) * scale;
      }
    }
    float* out = &t.texels[i * 4];
    if (channels <= 2) out[0] = out[1] = out[2] = v[0], out[3] = channels == 2 ? v[1] : 1.0f;
    else out[0] = v[0], out[1] = v[1], out[2] = v[2], out[3] = channels == 4 ? v[3] : 1.0f;
  }
  return t;
}

namespace {


// OpenEXR reads from the bytes facet has already read and checked (read_input_file).
class MemoryStream : public Imf::IStream {
 public:
  MemoryStream(const std::string& bytes, const std::string& name) : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || size_t(n) > bytes_.size() - pos_) throw std::runtime_error("unexpected end of file");
    std::memcpy(c, bytes_.data() + pos_, size_t(n));
    pos_ += size_t(n);
    return pos_ < bytes_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = std::min<uint64_t>(pos, bytes_.size()); }

 private:
  const std::string& bytes_;
  size_t pos_ = 0;
};

// The header's attributes (name, type, int32 size, value), walked before OpenEXR sees them. OpenEXR
// reads most values by their type, not by the declared size (a chlist up to its terminating
// name, a box2i as 16 bytes), and allocates what a string or preview declares before reading it;
// so every declared size must be what the type takes and fit in the file, or the file is refused.
// Deep and multi-part files are refused too (not images facet reads).
void check_exr_header(const std::string& path, const std::string& b) {
  if (b.size() < 8 || std::memcmp(b.data(), "\x76\x2f\x31\x01", 4) != 0)
    throw InputError(fmt::format("{}: not an OpenEXR file (no magic number)", path));
  uint32_t version = 0;
  std::memcpy(&version, b.data() + 4, 4);
  if ((version & 0xff) != 2) throw InputError(fmt::format("{}: byte 4: OpenEXR version {} (only 2 exists)", path, version & 0xff));
  if (version & 0x1800) throw InputError(fmt::format("{}: byte 4: deep or multi-part OpenEXR files are not supported", path));
  static const std::map<std::string, int, std::less<>> kFixed = {
      {"box2i", 16}, {"box2f", 16}, {"compression", 1}, {"envmap", 1}, {"lineOrder", 1}, {"deepImageState", 1},
      {"float", 4}, {"double", 8}, {"int", 4}, {"v2i", 8}, {"v2f", 8}, {"v2d", 16}, {"v3i", 12}, {"v3f", 12},
      {"v3d", 24}, {"m33f", 36}, {"m33d", 72}, {"m44f", 64}, {"m44d", 128}, {"chromaticities", 32},
      {"keycode", 28}, {"timecode", 8}, {"rational", 8}, {"tiledesc", 9}};
  size_t pos = 8;
  const auto bad = [&](size_t at, const std::string& what) {
    throw InputError(fmt::format("{}: byte {}: {} in the OpenEXR header", path, at, what));
  };
  const auto cstring = [&](const char* what) {
    const size_t end = b.find('\0', pos);
    if (end == std::string::npos || end - pos > 255) bad(pos, fmt::format("a bad attribute {}", what));
    std::string s = b.substr(pos, end - pos);
    pos = end + 1;
    return s;
  };
  for (int n = 0;; ++n) {
    if (n > 10000) bad(pos, "more than 10000 attributes");
    const std::string name = cstring("name");
    if (name.empty()) break;  // the empty name ends the header
    const std::string type = cstring("type");
    int32_t size = 0;
    if (b.size() - pos < 4) bad(pos, "a truncated attribute");
    std::memcpy(&size, b.data() + pos, 4);
    pos += 4;
    const size_t value = pos;
    if (size < 0 || size_t(size) > b.size() - pos) bad(value - 4, fmt::format("an attribute of {} bytes in a file of {}", size, b.size()));
    size_t takes = size_t(size);
    if (const auto it = kFixed.find(type); it != kFixed.end()) {
      takes = size_t(it->second);
    } else if (type == "chlist") {  // entries: name, then 16 bytes, up to an empty name
      size_t q = pos;
      while (q < pos + size_t(size) && b[q] != '\0') {
        const size_t end = b.find('\0', q);
        if (end == std::string::npos) bad(q, "a truncated channel list");
        q = end + 1 + 16;
      }
      takes = q + 1 - pos;
    } else if (type == "preview") {  // width, height, then 4 bytes a pixel
      uint32_t wh[2] = {0, 0};
      if (size >= 8) std::memcpy(wh, b.data() + pos, 8);
      takes = 8 + 4 * size_t(wh[0]) * size_t(wh[1]);
    }
    if (takes != size_t(size))
      bad(value - 4, fmt::format("attribute '{}' of type {} declares {} bytes but takes {}", printable(name, 40), printable(type, 40), size, takes));
    // The data window sizes OpenEXR's line buffers, which its reader allocates on opening the file
    // (a window 11 M pixels wide took 2 GB there): checked here, before OpenEXR sees it.
    if (name == "dataWindow" && type == "box2i") {
      int32_t box[4];
      std::memcpy(box, b.data() + pos, 16);
      const long long w = (long long)box[2] - box[0] + 1, h = (long long)box[3] - box[1] + 1;
      if (!(w > 0 && h > 0 && w <= 65536 && h <= 65536 && size_t(w) * size_t(h) <= kMaxImagePixels))
        bad(value - 4, fmt::format("dataWindow: image size {}x{} is empty or too large (at most {} pixels)", w, h, kMaxImagePixels));
    }
    pos += size_t(size);
  }
}

Texture read_exr(const std::string& path) {
  const std::string bytes = read_input_file(path, "OpenEXR image");
  check_exr_header(path, bytes);
  try {
    MemoryStream stream(bytes, path);
    Imf::RgbaInputFile file(stream);
    const Imath::Box2i dw = file.dataWindow();
    const long long wl = (long long)dw.max.x - dw.min.x + 1, hl = (long long)dw.max.y - dw.min.y + 1;
    check_image_size(path, wl, hl);
    // No OpenEXR compression expands more than DWAB on a constant image (8×8 blocks to one DC
    // value, then deflate, ~66 000:1): a file too short for its data window even at 10⁵:1 is
    // refused before the frame buffer is allocated and zero-filled.
    if (double(wl) * double(hl) * 8.0 > 1e5 * double(bytes.size()) + 65536.0)  // exr_short_8192.exr
        throw InputError(fmt::format("{}: {} bytes cannot hold a {}x{} image (truncated)", path, bytes.size(), wl, hl));
    const int w = int(wl), h = int(hl);
    Imf::Array2D<Imf::Rgba> px(h, w);
    file.setFrameBuffer(&px[0][0] - dw.min.x - ptrdiff_t(dw.min.y) * w, 1, size_t(w));
    file.readPixels(dw.min.y, dw.max.y);
    Texture t;
    t.width = w, t.height = h;
    t.texels.resize(size_t(w) * size_t(h) * 4);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Imf::Rgba& p = px[y][x];
        float* o = &t.texels[(size_t(y) * size_t(w) + size_t(x)) * 4];
        o[0] = float(p.r), o[1] = float(p.g), o[2] = float(p.b), o[3] = float(p.a);
      }
    return t;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    std::string msg = e.what();
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw InputError(fmt::format("{}: cannot read the OpenEXR image: {}", path, msg));
  }
}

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

}  // namespace

Texture read_image(const std::string& path, bool srgb) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(fmt::format("{}: no such image file", path));
  const std::string ext = lower_extension(path);
  Texture t;
  if (ext == ".exr") {
    t = read_exr(path);
  } else if (ext == ".hdr") {
    t = read_hdr(path);
  } else if (ext == ".pfm") {
    const Image img = read_pfm(path);
    t.width = img.width, t.height = img.height;
    t.texels.resize(img.pixels.size() * 4);
    for (size_t i = 0; i < img.pixels.size(); ++i)
      t.texels[4 * i] = img.pixels[i].r, t.texels[4 * i + 1] = img.pixels[i].g, t.texels[4 * i + 2] = img.pixels[i].b,
      t.texels[4 * i + 3] = 1;
  } else {
    const std::string bytes = read_input_file(path, "image");
    const DecodedImage d = decode_image(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), path);
    t = texture_from_pixels(d.data.data(), d.width, d.height, d.channels, d.bits, srgb);
  }
  for (float v : t.texels)
    if (!std::isfinite(v)) throw InputError(fmt::format("{}: the image holds NaN or infinite values", path));
  return t;
}

}  // namespace facet
