// facet/render/job.h — one `facet render` run as a library call: choose the scene (a file or a
// built-in), apply the overrides, check the film's memory, render, and write the outputs
// atomically with their metadata. The CLI only fills a RenderJob from its arguments.
//
//   RenderJob                what to render and where to write it
//   prepare(job)             the scene and the settings, after every check (InputError on bad
//                            input, before anything is written)
//   run_render_job(job, c)   renders and writes; a cancelled render writes what it has, with the
//                            true spp in the metadata; nothing is written if no pass completed
//   (progress: facet/progress.h)
#pragma once

#include <atomic>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "facet/image/image.h"
#include "facet/progress.h"
#include "facet/render/integrator.h"
#include "facet/scene/load.h"

namespace facet {

struct RenderJob {
  std::string scene_path;            // empty: the built-in scene (or scene_text)
  std::string scene_text;            // a facet JSON scene as text (the Python module's dict);
                                     // errors name scene_path, relative paths are from the
                                     // working directory
  std::string builtin = "default";   // default | grid
  std::string out = "facet.png";     // .png (with a .exr beside it), .exr or .pfm
  std::optional<int> width, height, spp, max_depth;
  std::optional<PixelFilter> filter;
  RenderSettings settings;           // seed, threads, model, strategy, environment sampling
  std::string env_path;              // replaces the scene's environment with this map
  std::optional<float> env_strength, env_rotation;
  float exposure = 0;
  ToneMap tonemap = ToneMap::neutral;
  double film_limit_bytes = 4.0 * 1024 * 1024 * 1024;
  bool force = false;                // render films larger than the limit
  // AOV layers in the EXR, for denoisers: any of "albedo", "normal", "depth" (RenderAovs).
  std::vector<std::string> aovs;
};

struct PreparedRender {
  Scene scene;
  RenderSettings settings;
  std::string scene_name;
};

struct RenderJobResult {
  RenderStats stats;
  std::vector<std::string> written;
  double write_seconds = 0;  // the output files
};

PreparedRender prepare(const RenderJob& job);
RenderJobResult run_render_job(const RenderJob& job, const PreparedRender& p);

}  // namespace facet
