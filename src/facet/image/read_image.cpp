// facet/image/read_image.cpp — read_image (see texture.h): the file's extension picks the reader
// (OpenEXR, Radiance HDR, PFM, or PNG/JPEG by their signatures in decode.cpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <ImfArray.h>
#include <ImfIO.h>
#include <ImfRgbaFile.h>
#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/image/decode.h"
#include "facet/image/image.h"
#include "facet/image/texture.h"

namespace facet {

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
      if (!image_size_ok(w, h))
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

Texture read_environment_image(const std::string& path, std::string* note) {
  const std::string ext = lower_extension(path);
  if (ext == ".exr" || ext == ".hdr" || ext == ".pfm") return read_image(path, false);
  if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") {
    if (note) *note = fmt::format("approximated: environment {}: an 8-bit image, read as sRGB-decoded radiance 0 to 1 "
                                  "(an HDR map, .hdr, .exr or .pfm, holds the sky's real range)", path);
    return read_image(path, true);
  }
  throw InputError(fmt::format("{}: not an environment map: an equirectangular .hdr, .exr or .pfm (or an 8-bit .png or .jpg, "
                               "read as sRGB)", path));
}

}  // namespace facet
