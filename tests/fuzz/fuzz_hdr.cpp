// libFuzzer harness: .hdr images through read_image (the path every environment map takes).
#include "facet/image/texture.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = facet::fuzz::as_file(data, size, "image.hdr");
  facet::fuzz::expect_clean([&] { facet::read_image(path, false); });
  return 0;
}
