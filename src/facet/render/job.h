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
#include "facet/render/distributed.h"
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
  bool write = true;                 // false: nothing written, the image kept in the result (Python)
  std::optional<int> width, height, spp, max_depth;
  std::optional<PixelFilter> filter;
  std::optional<ShadowCaustics> shadow_caustics;  // replaces the scene's render.shadowCaustics (default all)
  RenderSettings settings;           // seed, threads, model, strategy, environment sampling
  std::string env_path;              // replaces the scene's environment with this map
  std::optional<float> env_strength, env_rotation;
  // The camera's thin lens (scene.h), replacing the scene's: radius in scene units (0: a pinhole),
  // distance to the plane in focus.
  std::optional<float> aperture_radius, focus_distance;
  float exposure = 0;
  ToneMap tonemap = ToneMap::neutral;
  double film_limit_bytes = 4.0 * 1024 * 1024 * 1024;
  bool force = false;                // render films larger than the limit
  // AOV layers in the EXR, for denoisers: any of "albedo", "normal", "depth" (RenderAovs).
  std::vector<std::string> aovs;
  // Checkpoints (render/checkpoint.h): the film written to `checkpoint` every
  // `checkpoint_every_s` seconds or `checkpoint_every_passes` passes (0: not by count), and when
  // the render stops early; `resume` continues a checkpoint of this same render.
  std::string checkpoint, resume;
  double checkpoint_every_s = 60;
  int checkpoint_every_passes = 0;
  // Under mpirun: the session, with every rank running the job (render/distributed.h). Rank 0
  // writes the outputs and checkpoints; the others render units and write nothing.
  const MpiSession* mpi = nullptr;
  DistributedOptions distributed;
};

struct PreparedRender {
  Scene scene;
  RenderSettings settings;
  std::string scene_name;
  // What loading approximated or ignored (LoadedScene::notes, the --env map's note): the CLI
  // says how many, and `--info` lists them.
  std::vector<std::string> notes;
};

struct RenderJobResult {
  RenderStats stats;
  std::vector<std::string> written;
  double write_seconds = 0;  // the output files
  int resumed_spp = 0;       // samples per pixel the resumed checkpoint held
  int checkpoints = 0;       // written
  double checkpoint_seconds = 0;
  size_t checkpoint_bytes = 0;
  Image image;      // the mean of the passes (also when written)
  RenderAovs aovs;  // the AOV layers the job asked for
};

PreparedRender prepare(const RenderJob& job);
RenderJobResult run_render_job(const RenderJob& job, const PreparedRender& p);

}  // namespace facet
