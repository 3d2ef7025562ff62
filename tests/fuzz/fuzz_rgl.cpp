// libFuzzer harness: RGL measured BRDFs (`.bsdf` tensor files, bsdf/rgl.h) — the reader's checks
// of the field table, dtypes, shapes and offsets, then the warps built and queried on what loads.
#include "facet/bsdf/rgl.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  facet::fuzz::expect_clean([&] {
    const facet::RglBrdf b = facet::RglBrdf::parse(bytes, "fuzz.bsdf");
    const facet::Vec3 wo{0.3f, 0.1f, 0.948683f}, wi{-0.5f, 0.2f, 0.842615f};
    (void)b.eval(wo, wi);
    (void)b.pdf(wo, wi);
    (void)b.sample(wo, {0.3f, 0.7f}, 0.5f);
  });
  return 0;
}
