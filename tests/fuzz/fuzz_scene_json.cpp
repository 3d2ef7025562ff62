// libFuzzer harness: facet's JSON scene format (load_scene on a .json file).
#include "facet/scene/load.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = facet::fuzz::as_file(data, size, "scene.json");
  facet::fuzz::expect_clean([&] { facet::load_scene(path); });
  return 0;
}
