// facet/bake/bake.h — `facet bake` as a library call: the IBL assets of an environment map
// (ibl.h) written to a folder with a JSON manifest, all at once or not at all; and the check of
// the real-time shading against facet's path tracer (docs/bake.md).
//
//   BakeJob                   the map, the folder, the resolutions
//   bake_assets(job)          the assets in memory (InputError on bad input, before any work)
//   write_bake(job, assets)   the folder: built beside it under a temporary name, then renamed
//                             into place, so it holds the old bake or the whole new one
//   CheckJob, check_split_sum spheres of a roughness × metallic grid shaded by shade_split_sum and
//                             path-traced by render() under the same environment: a table of
//                             per-sphere errors and a picture (reference, split sum, difference)
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "facet/bake/ibl.h"
#include "facet/image/image.h"

namespace facet {

struct BakeJob {
  std::string env_path;  // equirectangular .hdr, .exr or .pfm, 2:1
  std::string out_dir;
  int size = 256;             // level 0's face size
  int levels = 6;             // prefiltered levels, roughness l/(levels − 1); face size halves per level
  int samples = 512;          // GGX samples per texel
  int irradiance_size = 32;   // the irradiance cube's face size
  bool irradiance_cube = false;  // bake it (the shader reads the SH; engines that want a cube ask)
  int lut_size = 128;         // the DFG table's resolution
  float env_rotation = 0, env_strength = 1;
  int threads = 0;
  std::atomic<int64_t>* progress = nullptr;  // work units done (of bake_work(job))
};

int64_t bake_work(const BakeJob& job);
// The face size of the cube the levels are filtered from: a power of two ≥ size and ≥ ¼ the map's width.
int bake_source_size(const BakeJob& job, const Environment& env);
// Reads the map (read_image refuses NaN and infinite texels) and checks it is 2:1; InputError naming what is wrong.
// `note`: said for an 8-bit map (read_environment_image).
Environment load_bake_environment(const BakeJob& job, std::string* note = nullptr);
// The job's numbers and (with `destination`) that out_dir can be created or replaced.
void check_bake_job(const BakeJob& job, bool destination = true);
IblAssets bake_assets(const BakeJob& job, const Environment& env, double* seconds = nullptr);
// The files written, relative to out_dir.
std::vector<std::string> write_bake(const BakeJob& job, const IblAssets& assets);

struct CheckRow {
  float roughness = 0, metallic = 0;
  Rgb base_color;
  double reference = 0, split_sum = 0, plain = 0;  // sphere means (luminance): path traced, split sum, without the MS term
  double rel_error = 0, rel_error_plain = 0;       // split_sum / reference − 1, plain / reference − 1
  double rel_rmse = 0;                            // per pixel, relative to the reference's mean
  double noise = 0;                               // the reference mean's standard error, relative
};

struct CheckJob {
  int tile = 64;   // pixels per sphere
  int spp = 256;   // path-traced samples per pixel
  uint64_t seed = 1;
  int threads = 0;
  std::vector<float> roughness{0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
  std::vector<float> metallic{0.0f, 1.0f};
};

struct CheckResult {
  std::vector<CheckRow> rows;
  Image picture;  // per metallic: a row of references, of split-sum spheres, of |difference| × 4
};

CheckResult check_split_sum(const IblAssets& assets, const Environment& env, const CheckJob& job);
// The check's picture with its labels (roughness over the columns, metallic and what each row
// is beside the rows), PNG, SVG or PDF by the extension.
void write_check_picture(const std::string& path, const CheckResult& result, const CheckJob& job);

}  // namespace facet
