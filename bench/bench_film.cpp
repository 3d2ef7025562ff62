// bench/bench_film.cpp — what rank 0 of a distributed render does per result (docs/distributed.md):
// Film::add of one unit (16 rows × W pixels of float sums into the double film), at the default
// scene's 800 and at 4K's 3840 wide. Its bytes per second bound how many results rank 0 merges.
#include <benchmark/benchmark.h>

#include <vector>

#include "facet/render/integrator.h"

namespace {

void BM_FilmAdd(benchmark::State& state) {
  const int width = int(state.range(0)), rows = 16;
  facet::Film film(width, 4 * rows, false);
  std::vector<float> unit(size_t(width) * rows * 3, 0.25f);
  int band = 0;
  for (auto _ : state) {
    film.add({band * rows, (band + 1) * rows, 0, 1}, unit.data(), nullptr);
    band = (band + 1) % 4;
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(unit.size() * sizeof(float)));
}
BENCHMARK(BM_FilmAdd)->Arg(800)->Arg(3840);

}  // namespace

BENCHMARK_MAIN();
