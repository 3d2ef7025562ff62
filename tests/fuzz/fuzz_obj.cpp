// libFuzzer harness: Wavefront OBJ + MTL. The input is split at the first line "#MTL": what
// comes before is model.obj, what follows is m.mtl (which the OBJ may name with "mtllib m.mtl").
#include <string>

#include "facet/scene/load.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t split = text.find("\n#MTL\n");
  const std::string obj = text.substr(0, split), mtl = split == std::string::npos ? "" : text.substr(split + 6);
  facet::fuzz::as_file(reinterpret_cast<const uint8_t*>(mtl.data()), mtl.size(), "m.mtl");
  const std::string path = facet::fuzz::as_file(reinterpret_cast<const uint8_t*>(obj.data()), obj.size(), "model.obj");
  facet::fuzz::expect_clean([&] { facet::load_scene(path); });
  return 0;
}
