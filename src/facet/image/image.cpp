// facet/image/image.cpp — see image.h.
#include "facet/image/image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <ImfFloatAttribute.h>
#include <ImfIntAttribute.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <fmt/format.h>
#include <png.h>
#include <stb/stb_image_write.h>
#include <csetjmp>
#include <unistd.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/math/numeric.h"

namespace facet {

namespace {

// CRC-32 of PNG chunks (ISO 3309, the table-less bitwise form: text chunks are tiny).
uint32_t png_crc(const std::string& bytes) {
  uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

std::string png_chunk(const char* type, const std::string& data) {
  const auto be32 = [](uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  const std::string body = std::string(type, 4) + data;
  return be32(uint32_t(data.size())) + body + be32(png_crc(body));
}

}  // namespace

void write_png(const std::string& path, const Image& img, float exposure, ToneMap tm, const Metadata& text) {
  const float gain = std::exp2(exposure);
  std::vector<unsigned char> bytes(size_t(img.width) * img.height * 3);
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    const Rgb c = tone_map(img.pixels[i] * gain, tm);
    for (int ch = 0; ch < 3; ++ch)
      bytes[i * 3 + ch] = static_cast<unsigned char>(std::lround(srgb_from_linear(c[ch]) * 255.0));
  }
  std::string png;
  auto sink = [](void* ctx, void* data, int size) { static_cast<std::string*>(ctx)->append(static_cast<char*>(data), size); };
  if (!stbi_write_png_to_func(sink, &png, img.width, img.height, 3, bytes.data(), img.width * 3))
    throw InputError(fmt::format("{}: PNG encoding failed", path));
  // tEXt chunks (keyword, NUL, Latin-1 text) right after the 33-byte signature and IHDR.
  std::string chunks;
  for (const MetaEntry& m : text) chunks += png_chunk("tEXt", m.key.substr(0, 79) + std::string(1, '\0') + m.value);
  png.insert(33, chunks);
  write_file_atomic(path, png);
}

namespace {
// libpng reports errors by longjmp; this function holds nothing that needs destroying past setjmp
// but the png structs, which the caller frees.
bool encode_png16(png_structp png, png_infop info, int width, int height, int channels, const std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 16, channels == 4 ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_gAMA(png, info, 1.0);  // linear data, not sRGB
  png_write_info(png, info);
  png_set_swap(png);  // samples are native-endian uint16; PNG stores big-endian
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, info);
  return true;
}
}  // namespace

void write_png16(const std::string& path, int width, int height, int channels, const std::vector<uint16_t>& samples) {
  if ((channels != 3 && channels != 4) || samples.size() != size_t(width) * height * channels)
    throw InputError(fmt::format("{}: PNG encoding failed (bad image layout)", path));
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw InputError(fmt::format("{}: PNG encoding failed", path));
  }
  png_set_write_fn(png, &out, [](png_structp p, png_bytep data, png_size_t n) {
    static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
  }, [](png_structp) {});
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (int y = 0; y < height; ++y)
    rows[size_t(y)] = reinterpret_cast<png_bytep>(const_cast<uint16_t*>(&samples[size_t(y) * width * channels]));
  const bool ok = encode_png16(png, info, width, height, channels, rows);
  png_destroy_write_struct(&png, &info);
  if (!ok) throw InputError(fmt::format("{}: PNG encoding failed", path));
  write_file_atomic(path, out);
}

namespace {

// OpenEXR writes here, seeking back to fill in its offset table; the bytes then go out through
// write_file_atomic like every other output.
class MemoryOStream : public Imf::OStream {
 public:
  explicit MemoryOStream(const char* name) : Imf::OStream(name) {}
  void write(const char c[], int n) override {
    if (pos_ + size_t(n) > bytes_.size()) bytes_.resize(pos_ + size_t(n));
    std::memcpy(bytes_.data() + pos_, c, size_t(n));
    pos_ += size_t(n);
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = size_t(pos); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  size_t pos_ = 0;
};

}  // namespace

void write_exr(const std::string& path, const Image& img, const Metadata& meta, const std::vector<ExrChannel>& extra) {
  MemoryOStream stream(path.c_str());
  try {
    Imf::Header header(img.width, img.height);
    for (const char* ch : {"R", "G", "B"}) header.channels().insert(ch, Imf::Channel(Imf::FLOAT));
    for (const ExrChannel& c : extra) header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
    Imf::addChromaticities(header, Imf::Chromaticities());  // the default: Rec. 709 primaries, D65
    for (const MetaEntry& m : meta) {
      switch (m.type) {
        case MetaEntry::Type::string: header.insert(m.key, Imf::StringAttribute(m.value)); break;
        case MetaEntry::Type::int32: header.insert(m.key, Imf::IntAttribute(std::stoi(m.value))); break;
        case MetaEntry::Type::float32: header.insert(m.key, Imf::FloatAttribute(std::stof(m.value))); break;
      }
    }
    Imf::FrameBuffer fb;
    char* base = reinterpret_cast<char*>(const_cast<Rgb*>(img.pixels.data()));
    const size_t xs = sizeof(Rgb), ys = sizeof(Rgb) * img.width;
    fb.insert("R", Imf::Slice(Imf::FLOAT, base + offsetof(Rgb, r), xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + offsetof(Rgb, g), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + offsetof(Rgb, b), xs, ys));
    for (const ExrChannel& c : extra) {
      char* p = reinterpret_cast<char*>(const_cast<float*>(c.data));
      fb.insert(c.name, Imf::Slice(Imf::FLOAT, p, sizeof(float) * c.stride, sizeof(float) * c.stride * size_t(img.width)));
    }
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(fb);
    file.writePixels(img.height);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: cannot write EXR: {}", path, e.what()));
  }
  write_file_atomic(path, stream.bytes());
}

// PFM: "PF", width height, scale (negative: little-endian), then rows bottom to top.
void write_pfm(const std::string& path, const Image& img) {
  std::string out = fmt::format("PF\n{} {}\n-1.0\n", img.width, img.height);
  const size_t header = out.size();
  out.resize(header + img.pixels.size() * 12);
  char* p = out.data() + header;
  for (int y = img.height - 1; y >= 0; --y)
    for (int x = 0; x < img.width; ++x, p += 12) std::memcpy(p, &img.at(x, y), 12);
  write_file_atomic(path, out);
}

Image read_pfm(const std::string& path) {
  const std::string bytes = read_input_file(path, "PFM image");
  std::istringstream in(bytes);
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  in >> magic >> w >> h >> scale;
  in.get();
  if (!in || magic != "PF" || w <= 0 || h <= 0 || w > 65536 || h > 65536 || !(scale < 0))
    throw InputError(fmt::format("{}: not a little-endian RGB PFM file", path));
  // The header's size is checked against the bytes that follow before anything is allocated.
  const size_t pixels = size_t(in.tellg());
  if (bytes.size() - pixels < size_t(w) * size_t(h) * 12)
    throw InputError(fmt::format("{}: truncated: {} bytes of pixels for {}x{} (needs {})", path, bytes.size() - pixels, w, h, size_t(w) * size_t(h) * 12));
  Image img(w, h);
  const char* p = bytes.data() + pixels;
  for (int y = h - 1; y >= 0; --y)
    for (int x = 0; x < w; ++x, p += 12) std::memcpy(&img.at(x, y), p, 12);
  return img;
}

}  // namespace facet
