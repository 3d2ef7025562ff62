// facet/render/checkpoint.h — a render's accumulated passes on disk, to continue it after a stop
// (a scheduler's SIGTERM, a crash, a killed node) to the image an uninterrupted render makes.
//
// A checkpoint holds the Film (per pixel the sums of its samples in double, the samples and passes
// done) and the render's identity: every input the pixels depend on — the scene file's bytes (or
// the built-in scene's name), the environment map's bytes, size, samples, depth, seed, filter,
// light and environment sampling, model override, the glass reference, the AOVs, facet's version.
// Resuming checks the identity line by line and refuses a checkpoint of another render, naming the
// first input that differs. The passes already summed are kept and the render continues from the
// next sample index; since a pixel's samples are keyed by the pixel and the sample index and the
// film adds passes in order, the result is bit-identical to one run (for any thread or process
// count on either side).
//
//   render_identity(job inputs)       the identity, as "key value" lines
//   write_checkpoint(path, id, film)  atomically (a temporary file renamed over the old one)
//   read_checkpoint(path, id)         the film; InputError "<path>: ..." (exit 2) when it is not a
//                                     facet checkpoint, is truncated, or belongs to another render
#pragma once

#include <string>
#include <vector>

#include "facet/render/integrator.h"

namespace facet {

struct RenderIdentityInputs {
  std::string scene_path;  // a file, or empty for the built-in
  std::string builtin;     // default | grid, when scene_path is empty
  std::string env_path;    // a replacement environment map, or empty
  float env_strength = -1, env_rotation = 0;  // the replacement's (−1: the scene's)
  float aperture_radius = -1, focus_distance = -1;  // the camera's replacements (−1: the scene's)
  RenderSettings settings;
  bool aovs = false;
};

// FNV-1a, 64 bits: the files' fingerprint (a changed byte changes it; not a cryptographic hash).
uint64_t fnv1a64(std::string_view bytes);
std::string render_identity(const RenderIdentityInputs& in);

void write_checkpoint(const std::string& path, const std::string& identity, const Film& film);
Film read_checkpoint(const std::string& path, const std::string& identity);

}  // namespace facet
