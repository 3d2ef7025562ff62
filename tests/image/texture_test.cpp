// Textures: bilinear filtering at texel centres and between them, the three glTF wrap modes,
// nearest filtering, sRGB decoding of 8-bit data, and image files (PNG, PFM, HDR, EXR) with
// their errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "facet/error.h"
#include "facet/image/image.h"
#include "facet/image/texture.h"

namespace facet {
namespace {

// A 4 × 1 texture holding 0, 1, 2, 3 in every channel.
Texture ramp(Wrap wrap) {
  Texture t;
  t.width = 4, t.height = 1;
  for (int x = 0; x < 4; ++x)
    for (int c = 0; c < 4; ++c) t.texels.push_back(float(x));
  t.wrap_s = t.wrap_t = wrap;
  return t;
}

float at(const Texture& t, float u) { return t.lookup({u, 0.5f})[0]; }

TEST(Texture, BilinearIsExactAtTexelCentresAndLinearBetween) {
  const Texture t = ramp(Wrap::clamp_to_edge);
  EXPECT_FLOAT_EQ(at(t, 0.125f), 0.0f);
  EXPECT_FLOAT_EQ(at(t, 0.375f), 1.0f);
  EXPECT_FLOAT_EQ(at(t, 0.25f), 0.5f);
  EXPECT_FLOAT_EQ(at(t, 0.5f), 1.5f);
}

TEST(Texture, WrapModes) {
  // Just past the right edge: u = 1 + 1/8 is texel 4.5 − ½ = texel 4 → wraps.
  EXPECT_FLOAT_EQ(at(ramp(Wrap::repeat), 1.125f), 0.0f);
  EXPECT_FLOAT_EQ(at(ramp(Wrap::clamp_to_edge), 1.125f), 3.0f);
  EXPECT_FLOAT_EQ(at(ramp(Wrap::mirrored_repeat), 1.125f), 3.0f);   // texel 4 mirrors to 3
  EXPECT_FLOAT_EQ(at(ramp(Wrap::mirrored_repeat), 1.375f), 2.0f);   // texel 5 mirrors to 2
  EXPECT_FLOAT_EQ(at(ramp(Wrap::repeat), -0.125f), 3.0f);           // texel −1 is texel 3
  EXPECT_FLOAT_EQ(at(ramp(Wrap::repeat), 0.0f), 1.5f);              // between texels 3 and 0
  EXPECT_FLOAT_EQ(at(ramp(Wrap::clamp_to_edge), 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(at(ramp(Wrap::repeat), 1e9f), at(ramp(Wrap::repeat), 1e9f));  // far away: finite
}

TEST(Texture, NearestPicksTheTexelUnderTheCoordinate) {
  Texture t = ramp(Wrap::repeat);
  t.nearest = true;
  EXPECT_FLOAT_EQ(at(t, 0.26f), 1.0f);
  EXPECT_FLOAT_EQ(at(t, 0.24f), 0.0f);
}

TEST(Texture, SrgbDecodingOf8BitData) {
  const uint8_t px[4] = {0, 128, 255, 128};
  const Texture srgb = texture_from_pixels(px, 1, 1, 4, 8, true);
  EXPECT_FLOAT_EQ(srgb.texels[0], 0.0f);
  EXPECT_NEAR(srgb.texels[1], 0.21586f, 1e-4f);  // the sRGB curve at 128/255
  EXPECT_FLOAT_EQ(srgb.texels[2], 1.0f);
  EXPECT_NEAR(srgb.texels[3], 128.0f / 255.0f, 1e-6f);  // alpha is never decoded
  const Texture lin = texture_from_pixels(px, 1, 1, 4, 8, false);
  EXPECT_NEAR(lin.texels[1], 128.0f / 255.0f, 1e-6f);
  const uint8_t grey[1] = {255};
  const Texture g = texture_from_pixels(grey, 1, 1, 1, 8, true);
  EXPECT_FLOAT_EQ(g.texels[2], 1.0f);
  EXPECT_FLOAT_EQ(g.texels[3], 1.0f);
}

TEST(Texture, ReadsImageFilesAndRefusesBadOnes) {
  const std::string dir = testing::TempDir();
  Image img(3, 2);
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = Rgb(0.25f * float(i), 0.5f, 2.0f);
  write_pfm(dir + "tex.pfm", img);
  write_exr(dir + "tex.exr", img);
  for (const char* name : {"tex.pfm", "tex.exr"}) {
    const Texture t = read_image(dir + name, false);
    ASSERT_EQ(t.width, 3);
    ASSERT_EQ(t.height, 2);
    EXPECT_NEAR(t.texel(2, 1)[0], 1.25f, 1e-3f) << name;  // EXR is written as float, read as half
    EXPECT_NEAR(t.texel(0, 0)[2], 2.0f, 1e-3f) << name;
  }
  write_png(dir + "tex.png", img, 0.0f, ToneMap::clamp);
  const Texture p = read_image(dir + "tex.png", true);
  EXPECT_NEAR(p.texel(1, 0)[0], 0.25f, 0.01f);  // sRGB-encoded, then decoded
  EXPECT_FLOAT_EQ(p.texel(0, 0)[2], 1.0f);      // clamped

  EXPECT_THROW(read_image(dir + "missing.png", true), InputError);
  {
    std::ofstream f(dir + "broken.png", std::ios::binary);
    f << "\x89PNG\r\n\x1a\n garbage";
  }
  try {
    read_image(dir + "broken.png", true);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.png"), std::string::npos);
  }
  {
    std::ofstream f(dir + "broken.exr", std::ios::binary);
    f << "v/1\x01 not an exr";
  }
  EXPECT_THROW(read_image(dir + "broken.exr", false), InputError);
  {
    std::ofstream f(dir + "huge.hdr", std::ios::binary);
    f << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000000 +X 100000000\n";
  }
  EXPECT_THROW(read_image(dir + "huge.hdr", false), InputError);
  for (const char* f : {"tex.pfm", "tex.exr", "tex.png", "broken.png", "broken.exr", "huge.hdr"}) std::remove((dir + f).c_str());
}

// A Radiance file written here, flat and run-length encoded: both decode to the same values, and
// every truncation is an error.
TEST(Texture, RadianceHdrFlatAndRunLengthAndTruncated) {
  const std::string dir = testing::TempDir();
  const int w = 10, h = 2;
  std::string flat = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 10\n", rle = flat;
  for (int y = 0; y < h; ++y) {
    std::string ch[4];
    for (int x = 0; x < w; ++x) {
      const uint8_t px[4] = {uint8_t(128 + x), uint8_t(64), uint8_t(y * 100), uint8_t(129 + y)};  // 2^(e−136)
      flat.append(reinterpret_cast<const char*>(px), 4);
      for (int c = 0; c < 4; ++c) ch[c] += char(px[c]);
    }
    rle += std::string{2, 2, 0, char(w)};
    for (int c = 0; c < 4; ++c) {
      if (c == 0) {
        rle += char(w), rle += ch[0];  // a literal run
      } else {
        rle += char(128 + w), rle += ch[c][0];  // a repeat run
      }
    }
  }
  for (const auto& [name, bytes] : {std::pair{"flat.hdr", flat}, std::pair{"rle.hdr", rle}}) {
    std::ofstream(dir + name, std::ios::binary) << bytes;
    const Texture t = read_image(dir + name, false);
    ASSERT_EQ(t.width, w) << name;
    EXPECT_FLOAT_EQ(t.texel(3, 0)[0], 131.0f / 128.0f) << name;
    EXPECT_FLOAT_EQ(t.texel(3, 1)[2], 100.0f / 64.0f) << name;
    EXPECT_FLOAT_EQ(t.texel(9, 1)[1], 64.0f / 64.0f) << name;
    for (size_t cut : {bytes.size() - 1, bytes.size() - 25, size_t(30)}) {
      std::ofstream(dir + "cut.hdr", std::ios::binary) << bytes.substr(0, cut);
      EXPECT_THROW(read_image(dir + "cut.hdr", false), InputError) << name << " cut at " << cut;
    }
  }
}

}  // namespace
}  // namespace facet
