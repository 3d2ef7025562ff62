// facet/image/texture.cpp — see texture.h.
#include "facet/image/texture.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iterator>

#include <ImfArray.h>
#include <ImfRgbaFile.h>
#include <fmt/format.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

#include "facet/error.h"
#include "facet/file.h"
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
  if (nearest) {
    const int x = wrap(int(std::floor(fx + 0.5f)), width, wrap_s), y = wrap(int(std::floor(fy + 0.5f)), height, wrap_t);
    return texel(x, y);
  }
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float tx = fx - x0f, ty = fy - y0f;
  // Far-away coordinates would overflow int; the wrap modes make them periodic or clamped anyway.
  const auto to_int = [](float v) { return int(std::clamp(v, -1e8f, 1e8f)); };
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

void check_size(const std::string& path, int w, int h) {
  // 1 GiB of float texels is far beyond any environment or texture a scene needs.
  if (w <= 0 || h <= 0 || double(w) * double(h) * 16.0 > double(1u << 30))
    throw InputError(fmt::format("{}: image size {}x{} is empty or too large", path, w, h));
}

Texture read_exr(const std::string& path) {
  try {
    Imf::RgbaInputFile file(path.c_str());
    const Imath::Box2i dw = file.dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    check_size(path, w, h);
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open for reading", path));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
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
      throw InputError(fmt::format("{}: line {}: unsupported {}", path, line_no, l));
  const std::string res = line();
  int h = 0, w = 0;
  char extra = 0;
  if (std::sscanf(res.c_str(), "-Y %d +X %d%c", &h, &w, &extra) != 2)
    throw InputError(fmt::format("{}: line {}: unsupported resolution line '{}' (expected -Y H +X W)", path, line_no, res));
  check_size(path, w, h);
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
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(fmt::format("{}: no such image file", path));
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
    int w = 0, h = 0, comp = 0;
    if (!stbi_info(path.c_str(), &w, &h, &comp))
      throw InputError(fmt::format("{}: not a readable image ({})", path, stbi_failure_reason()));
    check_size(path, w, h);
    {
      unsigned char* data = stbi_load(path.c_str(), &w, &h, &comp, 0);
      if (!data) throw InputError(fmt::format("{}: cannot decode the image ({})", path, stbi_failure_reason()));
      t = texture_from_pixels(data, w, h, comp, 8, srgb);
      stbi_image_free(data);
    }
  }
  for (float v : t.texels)
    if (!std::isfinite(v)) throw InputError(fmt::format("{}: the image holds NaN or infinite values", path));
  return t;
}

}  // namespace facet
