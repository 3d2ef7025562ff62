// libFuzzer harness: BRDF Explorer `.brdf` files — the parser, and the GLSL ES translation of the
// shader and isFunc text that the explorer's WebGL2 compiles (GlslBrdf::webgl_source). No GL here:
// the translation is facet's own code on the user's text; the compiler's is Mesa's and the browser's.
#include "facet/bsdf/brdf_file.h"
#include "facet/bsdf/glsl_brdf.h"
#include "facet/bsdf/glsl_es.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The raw bytes as GLSL: the translator must never crash, hang or throw, whatever it is given.
  (void)facet::glsl_es_from_desktop(text, {{"float", "k"}});
  facet::fuzz::expect_clean([&] {
    const facet::BrdfFile file = facet::parse_brdf_file(text, "fuzz.brdf");
    (void)facet::GlslBrdf::webgl_source(file);
    (void)facet::GlslBrdf::compute_source(file, !file.is_func.empty(), true);
  });
  return 0;
}
