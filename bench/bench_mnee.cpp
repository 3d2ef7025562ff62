// The cost of shadow caustics' search (render/mnee.h, caustic_paths): one receiver, one light point,
// one glass ball of radius 0.5 at height 0.6 and the light 2.5 above and beside it — receivers in
// the caustic under the ball (where up to three paths fold), and anywhere on a 10 × 10 floor around
// it (most points still have one path, at low G). Google Benchmark, one core:
//
//   build/release/bench/bench_mnee
#include <benchmark/benchmark.h>

#include <vector>

#include "facet/render/mnee.h"
#include "facet/sampling/pcg32.h"

namespace {

using facet::CausticPath, facet::CausticSphere, facet::CausticTarget, facet::Pcg32, facet::Vec3;

void search(benchmark::State& state, float extent) {
  CausticSphere s;
  s.center = {0, 0.6f, 0}, s.radius = 0.5f, s.eta = 1.5f;
  Pcg32 rng(1);
  std::vector<Vec3> x0(4096), x3(4096);
  for (size_t i = 0; i < x0.size(); ++i) {
    x0[i] = {extent * (2 * rng.next_float() - 1), 1e-4f, extent * (2 * rng.next_float() - 1)};
    x3[i] = {1.3f + 0.4f * rng.next_float(), 3, -0.2f + 0.4f * rng.next_float()};
  }
  size_t i = 0;
  int64_t paths = 0;
  for (auto _ : state) {
    CausticTarget t;
    t.point = x3[i];
    CausticPath p[4];
    paths += facet::caustic_paths(s, x0[i], t, p, 4);
    benchmark::DoNotOptimize(p[0].geometry);
    i = (i + 1) & 4095;
  }
  state.counters["paths/call"] = benchmark::Counter(double(paths) / double(state.iterations()));
}

void BM_caustic_paths_under_the_ball(benchmark::State& state) { search(state, 0.5f); }
void BM_caustic_paths_across_the_floor(benchmark::State& state) { search(state, 5.0f); }
BENCHMARK(BM_caustic_paths_under_the_ball);
BENCHMARK(BM_caustic_paths_across_the_floor);

}  // namespace

BENCHMARK_MAIN();
