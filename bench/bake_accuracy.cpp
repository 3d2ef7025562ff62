// bench/bake_accuracy.cpp — how close `facet bake`'s prefiltered levels are to the exact
// convolution (prefilter_reference: every texel of the map), with and without the pdf-based
// source-mip filtering, on the given maps: the relative RMSE and the worst relative error over
// random directions, per level. Small bright sources (a sunlit hall) are where a prefilter
// without it leaves fireflies.
//
// usage: bake_accuracy MAP... [--samples N] [--directions N]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "facet/bake/bake.h"
#include "facet/parallel.h"
#include "facet/sampling/pcg32.h"

using namespace facet;

int main(int argc, char** argv) {
  std::vector<std::string> maps;
  int samples = 512, directions = 64;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf("usage: bake_accuracy MAP... [--samples N] [--directions N]\n");
      return 0;
    }
    if (!std::strcmp(argv[i], "--samples") && i + 1 < argc) samples = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--directions") && i + 1 < argc) directions = std::atoi(argv[++i]);
    else maps.push_back(argv[i]);
  }
  if (maps.empty()) {
    std::fprintf(stderr, "usage: bake_accuracy MAP... [--samples N] [--directions N]\n");
    return 2;
  }
  std::printf("map,level,roughness,filtering,rel_rmse,max_rel_error\n");
  for (const std::string& path : maps) {
    BakeJob job;
    job.env_path = path;
    job.samples = samples;
    const Environment env = load_bake_environment(job);
    const MipCubemap src(cubemap_from_environment(env, bake_source_size(job, env), 0));
    Pcg32 rng(1);
    std::vector<Vec3> dirs;
    for (int i = 0; i < directions; ++i) {
      Vec3 d;
      do d = Vec3{2 * rng.next_float() - 1, 2 * rng.next_float() - 1, 2 * rng.next_float() - 1};
      while (length_squared(d) > 1 || length_squared(d) < 1e-4f);
      dirs.push_back(normalize(d));
    }
    for (int l = 1; l < job.levels; ++l) {
      const float r = level_roughness(l, job.levels);
      const int size = std::max(1, job.size >> l);
      std::vector<Rgb> ref(dirs.size());
      parallel_indices(dirs.size(), 0, [&](size_t i) { ref[i] = prefilter_reference(env, dirs[i], r); });
      for (bool filtering : {true, false}) {
        const Cubemap c = prefilter_ggx(src, size, r, samples, 0, nullptr, filtering);
        double se = 0, sr = 0, worst = 0;
        for (size_t i = 0; i < dirs.size(); ++i) {
          const double a = luminance(c.lookup(dirs[i])), b = luminance(ref[i]);
          se += (a - b) * (a - b), sr += b;
          worst = std::max(worst, std::abs(a - b) / std::max(1e-6, b));
        }
        const double mean = sr / double(dirs.size());
        std::printf("%s,%d,%.2f,%s,%.4f,%.4f\n", path.c_str(), l, r, filtering ? "pdf-mip" : "none",
                    std::sqrt(se / double(dirs.size())) / mean, worst);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
