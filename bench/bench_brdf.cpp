// BRDF throughput, one core: ns per eval, sample and pdf call, for both models, on the default
// material and on one with every lobe active; the same for a measured (MERL-layout) table, nearest
// and trilinear; and seconds per `facet fit` of a synthetic table (1000 and 1500 bins, the test's
// and the CLI's defaults; one thread and all). Directions and random numbers are precomputed, and
// the table tabulated once, so that only the calls are timed. BM_textured_hit times what a
// textured hit costs: construct the BRDF for the texel's parameters, then two evals.
//   build/release/bench/bench_brdf [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <vector>

#include "facet/analysis/fit.h"
#include "facet/bsdf/bsdf.h"
#include "facet/bsdf/merl.h"
#include "facet/sampling/pcg32.h"
#include "facet/sampling/warp.h"

namespace facet {
namespace {

constexpr int kInputs = 4096;

struct Inputs {
  std::vector<Vec3> wo, wi;
  std::vector<Vec2> u;
  std::vector<float> ul;
  Inputs() {
    Pcg32 rng(1);
    for (int i = 0; i < kInputs; ++i) {
      wo.push_back(square_to_cosine_hemisphere({rng.next_float(), rng.next_float()}));
      wi.push_back(square_to_cosine_hemisphere({rng.next_float(), rng.next_float()}));
      u.push_back({rng.next_float(), rng.next_float()});
      ul.push_back(rng.next_float());
    }
  }
};

const Inputs& inputs() {
  static const Inputs in;
  return in;
}

DisneyMaterial material(bool full) {
  DisneyMaterial m;
  if (full) {
    m.metallic = 0.3f, m.subsurface = 0.5f, m.roughness = 0.35f, m.specular_tint = 0.4f;
    m.anisotropic = 0.6f, m.sheen = 0.8f, m.clearcoat = 1.0f, m.clearcoat_gloss = 0.6f;
  }
  return m;
}

void BM_eval(benchmark::State& state) {
  const DisneyBrdf brdf(material(state.range(1)), {static_cast<Model>(state.range(0)), false});
  const Inputs& in = inputs();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(brdf.eval(in.wo[i], in.wi[i]));
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(std::string(model_name(brdf.options().model)) + (state.range(1) ? " all lobes" : " defaults"));
}

void BM_sample(benchmark::State& state) {
  const DisneyBrdf brdf(material(state.range(1)), {static_cast<Model>(state.range(0)), false});
  const Inputs& in = inputs();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(brdf.sample(in.wo[i], in.u[i], in.ul[i]));
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(std::string(model_name(brdf.options().model)) + (state.range(1) ? " all lobes" : " defaults"));
}

void BM_pdf(benchmark::State& state) {
  const DisneyBrdf brdf(material(state.range(1)), {static_cast<Model>(state.range(0)), false});
  const Inputs& in = inputs();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(brdf.pdf(in.wo[i], in.wi[i]));
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(std::string(model_name(brdf.options().model)) + (state.range(1) ? " all lobes" : " defaults"));
}

DisneyMaterial dielectric() {
  DisneyMaterial m;
  m.base_color = {0.2f, 0.5f, 0.7f}, m.roughness = 0.45f, m.specular = 0.6f, m.clearcoat = 0.4f, m.sheen = 0.3f;
  m.subsurface = 0.3f;
  return m;
}

const MerlBrdf& table() {
  static const MerlBrdf t = [] {
    const DisneyBrdf brdf(dielectric());
    return MerlBrdf::tabulate([&](Vec3 wo, Vec3 wi) { return brdf.eval(wo, wi); });
  }();
  return t;
}

void BM_merl_eval(benchmark::State& state) {
  MerlBrdf t = table();
  t.set_lookup(state.range(0) ? MerlLookup::trilinear : MerlLookup::nearest);
  const Inputs& in = inputs();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.eval(in.wo[i], in.wi[i]));
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(state.range(0) ? "trilinear" : "nearest");
}

void BM_merl_sample(benchmark::State& state) {
  const MerlBrdf& t = table();
  const Inputs& in = inputs();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.sample(in.wo[i], in.u[i], in.ul[i]));
    i = (i + 1) & (kInputs - 1);
  }
}

void BM_merl_pdf(benchmark::State& state) {
  const MerlBrdf& t = table();
  const Inputs& in = inputs();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.pdf(in.wo[i], in.wi[i]));
    i = (i + 1) & (kInputs - 1);
  }
}

void BM_fit(benchmark::State& state) {
  FitOptions opt;
  opt.bins = int(state.range(0));
  opt.threads = int(state.range(1));
  double error = 0;
  for (auto _ : state) error = fit_measured(table(), opt).rms_log_error;
  state.counters["rms_log_error"] = error;
}

// Args: {model (0 disney2012, 1 principled), all lobes}
// A textured hit: the texel changes base colour, roughness and metallic, so the renderer builds
// the BRDF for the hit (and its per-material energy set-up) and evaluates it twice (light sample
// and BRDF sample, as next-event estimation with MIS does).
void BM_textured_hit(benchmark::State& state) {
  const Inputs& in = inputs();
  const BrdfOptions options{static_cast<Model>(state.range(0)), false};
  DisneyMaterial m = material(state.range(1));
  int i = 0;
  for (auto _ : state) {
    m.base_color = Rgb(0.2f + 0.5f * in.ul[i], 0.5f, 0.3f);
    m.roughness = 0.2f + 0.6f * in.u[i].x, m.metallic = in.u[i].y;
    const DisneyBrdf brdf(m, options);
    benchmark::DoNotOptimize(brdf.eval(in.wo[i], in.wi[i]));
    benchmark::DoNotOptimize(brdf.eval(in.wo[i], in.wi[(i + 1) & (kInputs - 1)]));
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(std::string(model_name(options.model)) + (state.range(1) ? " all lobes" : " defaults"));
}

// Next-event estimation needs f and the pdf of the same direction pair: eval_pdf against the two
// calls, through the closed BSDF type (bsdf.h) the renderer uses.
void BM_eval_pdf(benchmark::State& state) {
  const AnyBrdf brdf(DisneyBrdf(material(state.range(1)), {static_cast<Model>(state.range(0)), false}));
  const Inputs& in = inputs();
  int i = 0;
  const bool together = state.range(2) != 0;
  for (auto _ : state) {
    if (together) {
      benchmark::DoNotOptimize(brdf.eval_pdf(in.wo[i], in.wi[i]));
    } else {
      benchmark::DoNotOptimize(brdf.eval(in.wo[i], in.wi[i]));
      benchmark::DoNotOptimize(brdf.pdf(in.wo[i], in.wi[i]));
    }
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(std::string(state.range(0) ? "principled" : "disney2012") + (state.range(1) ? " all lobes" : " defaults") +
                 (together ? ", eval_pdf" : ", eval + pdf"));
}

// OpenPBR (bsdf/openpbr.h): the default material, and one with every lobe the BRDF expresses
// (metal 0.3, anisotropic 0.6, subsurface, coat, fuzz, a thin film). eval, sample, pdf per call;
// and the construction, which integrates the material's albedo curves (ms per material).
OpenPbrMaterial openpbr_material(int kind) {
  OpenPbrMaterial m;
  if (kind >= 1) {
    m.base_metalness = 0.3f, m.specular_roughness = 0.35f, m.subsurface_weight = 0.5f;
    m.coat_weight = 1.0f, m.coat_roughness = 0.2f, m.fuzz_weight = 0.8f, m.base_diffuse_roughness = 0.5f;
  }
  if (kind >= 2) m.specular_roughness_anisotropy = 0.6f, m.thin_film_weight = 1.0f, m.thin_film_thickness = 0.4f;
  return m;
}
const char* openpbr_label(int kind) { return kind == 0 ? "openpbr defaults" : kind == 1 ? "openpbr all lobes, isotropic" : "openpbr all lobes, anisotropic, thin film"; }

void BM_openpbr_eval(benchmark::State& state) {
  const OpenPbrBrdf brdf(openpbr_material(int(state.range(0))));
  const Inputs& in = inputs();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(brdf.eval(in.wo[i], in.wi[i]));
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(openpbr_label(int(state.range(0))));
}

void BM_openpbr_sample(benchmark::State& state) {
  const OpenPbrBrdf brdf(openpbr_material(int(state.range(0))));
  const Inputs& in = inputs();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(brdf.sample(in.wo[i], in.u[i], in.ul[i]));
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(openpbr_label(int(state.range(0))));
}

void BM_openpbr_pdf(benchmark::State& state) {
  const OpenPbrBrdf brdf(openpbr_material(int(state.range(0))));
  const Inputs& in = inputs();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(brdf.pdf(in.wo[i], in.wi[i]));
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(openpbr_label(int(state.range(0))));
}

void BM_openpbr_construct(benchmark::State& state) {
  const OpenPbrMaterial m = openpbr_material(int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(OpenPbrBrdf(m));
  state.SetLabel(openpbr_label(int(state.range(0))));
}

BENCHMARK(BM_eval)->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(BM_eval_pdf)->ArgsProduct({{0, 1}, {0, 1}, {0, 1}});
BENCHMARK(BM_textured_hit)->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(BM_sample)->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(BM_pdf)->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(BM_merl_eval)->Arg(0)->Arg(1);
BENCHMARK(BM_openpbr_eval)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_openpbr_sample)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_openpbr_pdf)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_openpbr_construct)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_merl_sample);
BENCHMARK(BM_merl_pdf);
// Args: {bins, threads (0: all cores)}
BENCHMARK(BM_fit)->ArgsProduct({{1000, 1500}, {1, 0}})->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

}  // namespace
}  // namespace facet

BENCHMARK_MAIN();
