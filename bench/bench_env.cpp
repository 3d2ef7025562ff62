// bench_env — the environment map's importance sampling (render/environment_sampler.h): the CDF
// inversion by the guide table (sampling/distribution.h) against a binary search of the same CDF
// (std::upper_bound, as Distribution1D searched before), and a whole direction sample, on a
// 2048 × 1024 map of a sky with a small bright sun (the case where the marginal and the sun's
// rows are spiky and the search is deepest).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "facet/image/texture.h"
#include "facet/render/environment_sampler.h"
#include "facet/sampling/distribution.h"
#include "facet/sampling/pcg32.h"

namespace facet {
namespace {

std::vector<float> sky_weights(size_t n) {
  std::vector<float> w(n);
  for (size_t i = 0; i < n; ++i) w[i] = 0.2f + 0.1f * std::sin(float(i) * 0.01f) + (i > n / 3 && i < n / 3 + 4 ? 5e4f : 0.0f);
  return w;
}

void BM_cdf_binary(benchmark::State& state) {
  const std::vector<float> w = sky_weights(size_t(state.range(0)));
  std::vector<double> cdf(w.size() + 1, 0.0);
  for (size_t i = 0; i < w.size(); ++i) cdf[i + 1] = cdf[i] + w[i];
  for (double& c : cdf) c /= cdf.back();
  Pcg32 rng(3);
  for (auto _ : state) {
    const double u = rng.next_float();
    benchmark::DoNotOptimize(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
  }
}

void BM_cdf_guided(benchmark::State& state) {
  const Distribution1D d(sky_weights(size_t(state.range(0))));
  Pcg32 rng(3);
  for (auto _ : state) benchmark::DoNotOptimize(d.sample_discrete(rng.next_float()));
}

void BM_env_sample(benchmark::State& state) {
  const int w = 2048, h = 1024;
  auto map = std::make_shared<Texture>();
  map->width = w, map->height = h;
  map->texels.resize(size_t(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool sun = std::abs(x - 700) < 6 && std::abs(y - 300) < 6;
      const float v = sun ? 5e4f : 0.3f + 0.5f * float(h - y) / float(h);
      float* p = &map->texels[(size_t(y) * w + size_t(x)) * 4];
      p[0] = p[1] = p[2] = v, p[3] = 1;
    }
  Environment env;
  env.kind = Environment::Kind::map;
  env.map = map;
  const EnvironmentSampler s(env, true);
  Pcg32 rng(5);
  for (auto _ : state) {
    float pdf = 0;
    benchmark::DoNotOptimize(s.sample({rng.next_float(), rng.next_float()}, {0, 1, 0}, &pdf));
    benchmark::DoNotOptimize(pdf);
  }
}

BENCHMARK(BM_cdf_binary)->Arg(1024)->Arg(2048)->Arg(1 << 16);
BENCHMARK(BM_cdf_guided)->Arg(1024)->Arg(2048)->Arg(1 << 16);
BENCHMARK(BM_env_sample);

}  // namespace
}  // namespace facet

BENCHMARK_MAIN();
