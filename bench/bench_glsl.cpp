// bench/bench_glsl.cpp — evaluations per second of a `.brdf` file's GLSL (bsdf/glsl_brdf.h) in
// batches, on whatever GL 4.3 implementation EGL gives (Mesa's llvmpipe on a machine without a
// GPU), against the same batch through the file's table and through facet's own disney2012.
//   build/release/bench/bench_glsl [--benchmark_filter=...]
// The counter evals/s is the rate; the files are tests/data/brdf/ward.brdf (facet's own) and,
// where ../shared/data is there, BRDF Explorer's disney.brdf.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "facet/bsdf/disney.h"
#include "facet/bsdf/file_brdf.h"
#include "facet/bsdf/glsl_brdf.h"
#include "facet/gl/compute.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace {

using namespace facet;

struct Pairs {
  std::vector<Vec3> wo, wi;
  std::vector<Rgb> f;
  explicit Pairs(size_t n) : wo(n), wi(n), f(n) {
    Pcg32 rng(1, 2);
    for (size_t i = 0; i < n; ++i) {
      wo[i] = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
      wi[i] = square_to_uniform_hemisphere({rng.next_float(), rng.next_float()});
    }
  }
};

std::string file_path(const std::string& which) {
  if (which == "ward") return std::string(FACET_SOURCE_DIR) + "/tests/data/brdf/ward.brdf";
  return std::string(FACET_SOURCE_DIR) + "/../shared/data/brdf-explorer/" + which + ".brdf";
}

void BM_glsl_eval(benchmark::State& state, const std::string& which) {
  if (const std::string why = gl::gl_unavailable(); !why.empty()) return state.SkipWithError(why.c_str());
  if (!std::filesystem::exists(file_path(which))) return state.SkipWithError("file absent");
  static std::map<std::string, std::unique_ptr<GlslBrdf>> cache;
  auto& g = cache[which];
  if (!g) g = std::make_unique<GlslBrdf>(load_brdf_file(file_path(which)));
  Pairs p(size_t(state.range(0)));
  for (auto _ : state) {
    g->eval(p.wo, p.wi, p.f);
    benchmark::DoNotOptimize(p.f.data());
  }
  state.counters["evals/s"] = benchmark::Counter(double(state.iterations()) * double(state.range(0)), benchmark::Counter::kIsRate);
}

void BM_table_eval(benchmark::State& state) {
  if (const std::string why = gl::gl_unavailable(); !why.empty()) return state.SkipWithError(why.c_str());
  static const auto file = FileBrdf::load(file_path("ward"));
  Pairs p(size_t(state.range(0)));
  for (auto _ : state) {
    for (size_t i = 0; i < p.wo.size(); ++i) p.f[i] = file->eval(p.wo[i], p.wi[i]);
    benchmark::DoNotOptimize(p.f.data());
  }
  state.counters["evals/s"] = benchmark::Counter(double(state.iterations()) * double(state.range(0)), benchmark::Counter::kIsRate);
}

void BM_native_disney2012(benchmark::State& state) {
  const DisneyBrdf brdf(DisneyMaterial{}, {Model::disney2012, false});
  Pairs p(size_t(state.range(0)));
  for (auto _ : state) {
    for (size_t i = 0; i < p.wo.size(); ++i) p.f[i] = brdf.eval(p.wo[i], p.wi[i]);
    benchmark::DoNotOptimize(p.f.data());
  }
  state.counters["evals/s"] = benchmark::Counter(double(state.iterations()) * double(state.range(0)), benchmark::Counter::kIsRate);
}

void BM_tabulate(benchmark::State& state) {
  if (const std::string why = gl::gl_unavailable(); !why.empty()) return state.SkipWithError(why.c_str());
  const BrdfFile f = load_brdf_file(file_path("ward"));
  for (auto _ : state) benchmark::DoNotOptimize(FileBrdf(f).table().invalid_samples());
}

BENCHMARK_CAPTURE(BM_glsl_eval, ward, std::string("ward"))->Arg(100000)->Arg(1 << 20)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_glsl_eval, disney, std::string("disney"))->Arg(100000)->Arg(1 << 20)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_table_eval)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_native_disney2012)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_tabulate)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
