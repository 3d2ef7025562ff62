// facet/image/ktx2.cpp — see ktx2.h. The layout follows the KTX 2.0 specification's sections:
// identifier, header, index, level index (§3), the Data Format Descriptor (§3.10, Khronos Data
// Format Specification 1.3 basic block), key/value data (§3.11: KTXwriter), then the levels from
// the smallest to the largest (§3.9.7), each at an offset that is a multiple of 8 (lcm of the
// texel size and 4).
#include "facet/image/ktx2.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>

#include <Imath/half.h>
#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"

namespace facet {
namespace {

constexpr unsigned char kIdentifier[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
constexpr size_t kHeader = 12 + 9 * 4 + 4 * 4 + 2 * 8;  // identifier, header, index: 80 bytes
constexpr size_t kTexel = 8;                              // RGBA16F

void put32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(char((v >> (8 * i)) & 0xFF));
}
void put64(std::string& s, uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(char((v >> (8 * i)) & 0xFF));
}
uint32_t get32(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(uint8_t(s[at + i])) << (8 * i);
  return v;
}
uint64_t get64(const std::string& s, size_t at) { return uint64_t(get32(s, at)) | (uint64_t(get32(s, at + 4)) << 32); }

int level_side(int side, int level) { return std::max(1, side >> level); }

// The basic descriptor block for RGBA16F, linear, BT.709: 24 bytes and 16 per sample (KDFS §5).
std::string data_format_descriptor() {
  std::string b;
  const uint32_t block = 24 + 16 * 4;
  put32(b, 4 + block);                   // dfdTotalSize
  put32(b, 0);                           // vendorId 0 (Khronos), descriptorType 0 (basic)
  put32(b, 2 | (block << 16));           // versionNumber 2, descriptorBlockSize
  put32(b, 1 | (1 << 8) | (1 << 16));    // colorModel RGBSDA, primaries BT709, transfer LINEAR, flags 0
  put32(b, 0);                           // texelBlockDimension 1×1×1×1 (stored as value − 1)
  put32(b, uint32_t(kTexel));            // bytesPlane0 = 8
  put32(b, 0);                           // bytesPlane4..7
  const uint32_t channels[4] = {0, 1, 2, 15};  // R, G, B, alpha
  for (int c = 0; c < 4; ++c) {
    const uint32_t qualifiers = 0x80 | 0x40;  // float, signed
    put32(b, uint32_t(16 * c) | (15u << 16) | ((channels[c] | qualifiers) << 24));  // bitOffset, bitLength − 1, channel
    put32(b, 0);                                                                    // samplePosition
    put32(b, 0xBF800000u);                                                          // sampleLower: −1.0f
    put32(b, 0x3F800000u);                                                          // sampleUpper: 1.0f
  }
  return b;
}

}  // namespace

uint16_t half_from_float(float f) { return Imath::half(f).bits(); }
float float_from_half(uint16_t h) {
  Imath::half x;
  x.setBits(h);
  return float(x);
}

void write_ktx2(const std::string& path, const Ktx2Image& im) {
  if (im.width < 1 || im.height < 1 || (im.faces != 1 && im.faces != 6) || im.levels.empty())
    throw InputError(fmt::format("{}: a KTX2 image needs a size, 1 or 6 faces and a level", path));
  if (im.faces == 6 && im.width != im.height) throw InputError(fmt::format("{}: cube map faces must be square", path));
  const uint32_t level_count = uint32_t(im.levels.size());
  for (uint32_t l = 0; l < level_count; ++l) {
    const size_t texels = size_t(level_side(im.width, int(l))) * size_t(level_side(im.height, int(l)));
    if (im.levels[l].size() != size_t(im.faces)) throw InputError(fmt::format("{}: level {} has {} faces", path, l, im.levels[l].size()));
    for (const auto& face : im.levels[l])
      if (face.size() != texels * 4) throw InputError(fmt::format("{}: level {} is not {} RGBA texels", path, l, texels));
  }
  const std::string dfd = data_format_descriptor();
  std::string kvd;
  {
    const std::string key = "KTXwriter", value = "facet bake";
    put32(kvd, uint32_t(key.size() + 1 + value.size() + 1));
    kvd += key, kvd.push_back('\0'), kvd += value, kvd.push_back('\0');
    while (kvd.size() % 4) kvd.push_back('\0');
  }
  const size_t level_index = kHeader, dfd_at = level_index + 24 * level_count, kvd_at = dfd_at + dfd.size();
  size_t at = kvd_at + kvd.size();
  // The levels' places: the smallest first in the file (§3.9.7), each aligned to 8 bytes.
  std::vector<uint64_t> offset(level_count), length(level_count);
  for (uint32_t k = level_count; k-- > 0;) {
    at = (at + kTexel - 1) / kTexel * kTexel;
    offset[k] = at;
    length[k] = uint64_t(level_side(im.width, int(k))) * uint64_t(level_side(im.height, int(k))) * kTexel * uint64_t(im.faces);
    at += length[k];
  }
  std::string out(reinterpret_cast<const char*>(kIdentifier), 12);
  put32(out, kVkFormatR16G16B16A16Sfloat);
  put32(out, 2);  // typeSize: half floats
  put32(out, uint32_t(im.width)), put32(out, uint32_t(im.height)), put32(out, 0);  // pixelDepth 0: not 3D
  put32(out, 0);  // layerCount 0: not an array
  put32(out, uint32_t(im.faces)), put32(out, level_count), put32(out, 0);  // no supercompression
  put32(out, uint32_t(dfd_at)), put32(out, uint32_t(dfd.size()));
  put32(out, uint32_t(kvd_at)), put32(out, uint32_t(kvd.size()));
  put64(out, 0), put64(out, 0);  // no supercompression global data
  for (uint32_t l = 0; l < level_count; ++l) put64(out, offset[l]), put64(out, length[l]), put64(out, length[l]);
  out += dfd;
  out += kvd;
  for (uint32_t k = level_count; k-- > 0;) {
    out.resize(size_t(offset[k]), '\0');
    for (const auto& face : im.levels[k])
      for (float v : face) {
        const uint16_t h = half_from_float(v);
        out.push_back(char(h & 0xFF)), out.push_back(char(h >> 8));
      }
  }
  write_file_atomic(path, out);
}

Ktx2Image read_ktx2(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", path));
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = [&](const std::string& what) { return InputError(fmt::format("{}: not a facet KTX2 file: {}", path, what)); };
  if (s.size() < kHeader || std::memcmp(s.data(), kIdentifier, 12) != 0) throw bad("no KTX 2.0 identifier");
  if (get32(s, 12) != kVkFormatR16G16B16A16Sfloat) throw bad(fmt::format("vkFormat {} is not R16G16B16A16_SFLOAT", get32(s, 12)));
  if (get32(s, 16) != 2) throw bad("typeSize is not 2");
  Ktx2Image im;
  im.width = int(get32(s, 20)), im.height = int(get32(s, 24));
  const uint32_t depth = get32(s, 28), layers = get32(s, 32), faces = get32(s, 36), levels = get32(s, 40), scheme = get32(s, 44);
  if (im.width < 1 || im.height < 1 || im.width > 65536 || im.height > 65536) throw bad("size out of range");
  if (depth != 0 || layers != 0 || scheme != 0 || (faces != 1 && faces != 6) || levels < 1 || levels > 17) throw bad("not a 2D or cube image");
  im.faces = int(faces);
  if (kHeader + 24 * size_t(levels) > s.size()) throw bad("truncated level index");
  const uint32_t dfd_at = get32(s, 48), dfd_len = get32(s, 52);
  if (size_t(dfd_at) + dfd_len > s.size() || dfd_len < 28 || get32(s, dfd_at) != dfd_len) throw bad("bad data format descriptor");
  if ((get32(s, dfd_at + 12) & 0xFFFFFF) != (1 | (1 << 8) | (1 << 16))) throw bad("not linear BT.709 RGB");
  for (uint32_t l = 0; l < levels; ++l) {
    const uint64_t off = get64(s, kHeader + 24 * l), len = get64(s, kHeader + 24 * l + 8);
    const uint64_t texels = uint64_t(level_side(im.width, int(l))) * uint64_t(level_side(im.height, int(l)));
    if (len != texels * kTexel * faces || off % kTexel != 0 || off > s.size() || len > s.size() - off) throw bad(fmt::format("level {} out of place", l));
    std::vector<std::vector<float>> fs(faces);
    for (uint32_t f = 0; f < faces; ++f) {
      fs[f].resize(size_t(texels) * 4);
      const size_t base = size_t(off) + size_t(f) * size_t(texels) * kTexel;
      for (size_t i = 0; i < fs[f].size(); ++i) fs[f][i] = float_from_half(uint16_t(uint8_t(s[base + 2 * i]) | (uint8_t(s[base + 2 * i + 1]) << 8)));
    }
    im.levels.push_back(std::move(fs));
  }
  return im;
}

}  // namespace facet
