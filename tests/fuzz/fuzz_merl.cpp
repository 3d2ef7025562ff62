// libFuzzer harness: MERL tables (MerlBrdf::load). Only a file of exactly the MERL size gets past
// the header checks, so some inputs are laid over a valid table: the first 12 bytes are the
// header, the rest overwrite samples from an offset given by bytes 13–15.
#include <cstring>
#include <vector>

#include "facet/bsdf/merl.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static std::vector<uint8_t> table = [] {
    std::vector<uint8_t> t(facet::MerlBrdf::kFileBytes, 0);
    const int32_t dims[3] = {facet::MerlBrdf::kThetaH, facet::MerlBrdf::kThetaD, facet::MerlBrdf::kPhiD};
    std::memcpy(t.data(), dims, 12);
    for (size_t i = 12; i + 8 <= t.size(); i += 8) {
      const double v = 0.01 * double((i / 8) % 97);
      std::memcpy(t.data() + i, &v, 8);
    }
    return t;
  }();
  // Most inputs are files as they are (the header and size checks); those with byte 12 = 'M' are
  // laid over a whole valid table (the value checks and the sampler; about 0.3 s each).
  std::vector<uint8_t> file(data, data + size);
  if (size >= 16 && data[12] == 'M') {
    file = table;
    std::memcpy(file.data(), data, 12);
    uint32_t offset = 0;
    std::memcpy(&offset, data + 13, 3);
    const size_t at = 12 + size_t(offset) % (file.size() - 12);
    std::memcpy(file.data() + at, data + 16, std::min(size - 16, file.size() - at));
  }
  const std::string path = facet::fuzz::as_file(file.data(), file.size(), "table.binary");
  facet::fuzz::expect_clean([&] {
    const facet::MerlBrdf m = facet::MerlBrdf::load(path);
    (void)m.eval({0.3f, 0.1f, 0.9f}, {-0.2f, 0.4f, 0.8f});
  });
  return 0;
}
