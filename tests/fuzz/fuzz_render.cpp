// libFuzzer harness: a tiny render of a loaded JSON scene (8 × 8 pixels, 1 sample): what the
// loaders accept must also render without a crash, NaN trap or sanitizer report.
#include "facet/render/job.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  facet::RenderJob job;
  job.scene_path = facet::fuzz::as_file(data, size, "render.json");
  job.out = facet::fuzz::scratch_dir() + "/render.pfm";
  job.width = 8, job.height = 8, job.spp = 1, job.max_depth = 4;
  job.film_limit_bytes = 64.0 * 1024 * 1024;
  facet::fuzz::expect_clean([&] {
    const facet::PreparedRender p = facet::prepare(job);
    facet::run_render_job(job, p);
  });
  return 0;
}
