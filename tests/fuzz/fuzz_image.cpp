// libFuzzer harness: PNG and JPEG (image/decode.h, the decoders every texture and glTF image
// goes through), then the texture made from the pixels.
#include "facet/image/decode.h"
#include "facet/image/texture.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  facet::fuzz::expect_clean([&] {
    const facet::DecodedImage d = facet::decode_image(data, size, "fuzz");
    const facet::Texture t = facet::texture_from_pixels(d.data.data(), d.width, d.height, d.channels, d.bits, true);
    (void)t.lookup({0.3f, 0.7f});
  });
  return 0;
}
