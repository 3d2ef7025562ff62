// facet/image/texture.cpp — see texture.h.
#include "facet/image/texture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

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

}  // namespace facet
