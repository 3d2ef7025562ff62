// libFuzzer harness: glTF 2.0, as JSON (.gltf) or binary (.glb) by the first byte of the input,
// through load_scene (tinygltf, facet's image decoders, the loader's checks, scene validation).
#include "facet/scene/load.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool binary = size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F';
  const std::string path = facet::fuzz::as_file(data, size, binary ? "model.glb" : "model.gltf");
  facet::fuzz::expect_clean([&] { facet::load_scene(path); });
  return 0;
}
