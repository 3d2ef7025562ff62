// libFuzzer harness: material specs, inline ("metallic=1,roughness=0.3") and as JSON files.
#include "facet/scene/material_spec.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  facet::fuzz::expect_clean([&] { facet::parse_material_inline(text); });
  const std::string path = facet::fuzz::as_file(data, size, "material.json");
  facet::fuzz::expect_clean([&] { facet::brdf_of(facet::load_material_file(path)); });
  return 0;
}
