// apps/facet/cmd_fit.cpp — `facet fit TARGET [--brdf MODEL.brdf]`: the Disney parameters, or a
// BRDF Explorer file's, that best reproduce a measured BRDF, another `.brdf` file or a facet
// material (facet/analysis/fit.h), printed as a JSON material usable in a scene, with the residual;
// and optionally a side-by-side picture of the measured data and the fit.
#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "options.h"
#include "facet/analysis/fit.h"
#include "facet/bsdf/rgl.h"
#include "facet/math/shortest.h"
#include "facet/bsdf/file_brdf.h"
#include "facet/bsdf/glsl_brdf.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/progress.h"
#include "facet/render/compare.h"
#include "facet/render/distributed.h"

namespace facet::cli {

namespace {

struct FitArgs {
  std::vector<std::string> files;  // the targets as given; `file` is the one being fitted
  std::string file, measured, model = "principled", out, compare, name, brdf;
  // Several targets (fit_many): the one-line result goes here instead of the JSON to stdout.
  std::string* summary = nullptr;
  std::vector<std::string> fix, params, target_params;
  int bins = 1500, starts = FitOptions{}.starts, threads = 0;
  uint64_t seed = 1;
  bool trilinear = false, quiet = false;
};

int fit_many(const FitArgs& a);
int fit_one(const std::shared_ptr<FitArgs>& a);

// A target's name: its file name without the folder and the format's extension.
std::string target_stem(const std::string& file) {
  std::string stem = file;
  if (const size_t slash = stem.find_last_of('/'); slash != std::string::npos) stem = stem.substr(slash + 1);
  for (std::string_view ext : {".binary", ".brdf", ".bsdf"})
    if (stem.size() >= ext.size() && stem.compare(stem.size() - ext.size(), ext.size(), ext) == 0) stem.resize(stem.size() - ext.size());
  return stem;
}

// `--brdf MODEL.brdf`: the file's parameters, printed as a scene material {"brdf", "params"}.
int fit_file_command(const FitArgs& a, const std::function<std::vector<FitBin>(int, uint64_t)>& bins,
                     const std::shared_ptr<MerlBrdf>& measured, const std::string& stem) {
  BrdfFile file = load_brdf_file(a.brdf);
  FileBrdf::Params assignments = parse_param_assignments(a.params);
  FileFitOptions opt;
  opt.bins = a.bins;
  opt.seed = a.seed;
  opt.starts = a.starts;
  for (const std::string& f : a.fix) {
    const size_t eq = f.find('=');
    const std::string name = f.substr(0, eq);
    if (!file.find(name)) throw InputError(fmt::format("--fix {}: {} has no parameter '{}' ({})", f, a.brdf, name, describe_params(file)));
    if (eq != std::string::npos) assignments.emplace_back(name, f.substr(eq + 1));
    opt.fixed.push_back(name);
  }
  for (const auto& [k, v] : assignments) set_param(file, k, v);
  GlslBrdf glsl(std::move(file));
  std::vector<FitBin> data = bins(opt.bins, opt.seed);
  if (measured) rotate_about_normal(data, opt.seed);  // every azimuth, for an anisotropic file
  std::atomic<int64_t> done{0};
  std::unique_ptr<ProgressMeter> meter;
  if (!a.quiet) {
    opt.progress = &done;
    meter = std::make_unique<ProgressMeter>(stderr, done, fit_work(opt), "facet fit");
  }
  const FileFitResult r = fit_brdf_file(glsl, data, opt);
  if (meter) meter->stop();
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  FileBrdf::Params fitted;
  for (const BrdfParam& q : r.params) {
    switch (q.type) {
      case BrdfParam::Type::scalar: params[q.name] = shortest(q.value.r); break;
      case BrdfParam::Type::boolean: params[q.name] = q.value.r != 0; break;
      case BrdfParam::Type::color: params[q.name] = {shortest(q.value.r), shortest(q.value.g), shortest(q.value.b)}; break;
    }
    fitted.emplace_back(q.name, param_value_text(q));
  }
  nlohmann::ordered_json j;
  j["name"] = a.name.empty() ? stem + "-" + glsl.file().name : a.name;
  j["brdf"] = a.brdf;
  j["params"] = params;
  const std::string json = j.dump(2);
  const std::string line = fmt::format("{} bins, {} starts, {} parameters fitted ({}), RMS log error {:.3e} (at the start {:.3e}), "
                                       "{} GLSL batches, {:.2f} s",
                                       data.size(), r.starts, r.fitted.size(), fmt::join(r.fitted, ", "), r.rms_log_error,
                                       r.start_rms_log_error, r.evaluations, r.seconds);
  if (a.summary) {
    *a.summary = line;
  } else {
    fmt::print(std::cout, "{}\n", json);
    fmt::print(std::cerr, "facet fit: {}\n", line);
  }
  if (r.non_finite > 0)
    fmt::print(std::cerr, "facet fit: warning: {} is not finite at {} of the {} bins with the fitted parameters (counted as 0)\n",
               a.brdf, r.non_finite, data.size());
  if (!a.out.empty()) write_file_atomic(a.out, json + "\n");
  if (!a.compare.empty()) {
    MaterialSpec spec;
    spec.name = j["name"].get<std::string>();
    spec.brdf_file = FileBrdf::load(a.brdf, fitted);
    write_measured_vs_fit(a.compare, measured, std::filesystem::path(a.file).filename().string(), spec);
  }
  return 0;
}

}  // namespace

void add_fit_command(CLI::App& root, std::vector<Command>& commands) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* sub = root.add_subcommand("fit", "Fit the Disney parameters, or a .brdf file's, to a measured MERL BRDF or another BRDF (Ceres Solver)");
  sub->add_option("file", a->files,
                  "the target: a MERL .binary file (or --measured FILE), an RGL .bsdf file, a .brdf file, or a facet material (roughness=0.3,...); "
                  "several: each fitted, one JSON each in --out DIR (and spread over the ranks under mpirun)");
  sub->add_option("--measured", a->measured, "MERL .binary file, as for brdf, verify and plot");
  add_model_option(sub, a->model, "model to fit: principled or disney2012")->capture_default_str();
  sub->add_option("--fix", a->fix, "hold a parameter: name=value (repeatable), e.g. --fix metallic=0 --fix subsurface=0; with --brdf, NAME or NAME=VALUE");
  sub->add_option("--brdf", a->brdf, "fit this BRDF Explorer .brdf file's float and colour parameters instead of the Disney ones");
  sub->add_option("--param", a->params, "NAME=VALUE: a --brdf parameter's starting value")->type_name("NAME=VALUE");
  sub->add_option("--target-param", a->target_params, "NAME=VALUE: a parameter of a .brdf target")->type_name("NAME=VALUE");
  sub->add_option("--bins", a->bins, "measured bins in the error (more: slower, steadier)")->capture_default_str()->check(CLI::Range(50, 200000));
  sub->add_option("--starts", a->starts, "starting points surveyed (more: slower, surer of the global minimum)")->capture_default_str()->check(CLI::Range(1, 1000));
  add_threads_option(sub, a->threads);
  add_seed_option(sub, a->seed, "which bins and which random starts");
  add_quiet_flag(sub, a->quiet);
  sub->add_flag("--trilinear", a->trilinear, "read the measured data with trilinear interpolation");
  sub->add_option("-o,--out", a->out, "also write the fitted material to this .json file (atomically); with several targets, the folder for their FILE.json");
  sub->add_option("--name", a->name, "the fitted material's name (default: the file's stem)");
  sub->add_option("--compare", a->compare, "write a PNG: the measured BRDF (left) and the fit (right) on spheres, path-traced");
  sub->footer("The error is the cosine-weighted log difference, sum of [log(1 + cos(theta_i) f_fit) - log(1 + cos(theta_i) f_measured)]^2\n"
              "over the bins; the residual printed is its RMS. Many starting points are surveyed on a few bins, the best three\n"
              "refined on all of them (docs/measured.md).\n"
              "Examples:\n  facet brdf tabulate roughness=0.3,metallic=1 --out copper.binary && facet fit copper.binary --compare fit.png\n"
              "  facet fit copper.binary --brdf cooktorrance.brdf      a Cook-Torrance lobe's m and f0 for the measured copper\n"
              "  facet fit roughness=0.4 --brdf ward.brdf --fix rho_d   a Ward lobe for facet's material, rho_d held");
  commands.push_back({sub, [a] {
    if (a->files.size() > 1 || launched_by_mpi()) return fit_many(*a);
    a->file = a->files.empty() ? std::string() : a->files[0];
    return fit_one(a);
  }});
}

namespace {

int fit_one(const std::shared_ptr<FitArgs>& a) {
  {
    if (a->file.empty() == a->measured.empty())
      throw InputError("fit: give the target once, as FILE or --measured FILE");
    if (a->file.empty()) a->file = a->measured;
    const auto ends_with = [](const std::string& s, std::string_view end) {
      return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
    };
    // The target: measured data, another .brdf file's GLSL, or a facet material.
    std::shared_ptr<MerlBrdf> measured;
    std::unique_ptr<GlslBrdf> target_glsl;
    std::optional<AnyBrdf> target_model;
    std::optional<RglBrdf> rgl;
    MerlBrdf::BatchEval target;
    if (!a->target_params.empty() && !ends_with(a->file, ".brdf")) throw InputError("fit: --target-param needs a .brdf target");
    if (is_rgl_path(a->file)) {  // an RGL measured BRDF: its values at the bins' centres
      rgl.emplace(RglBrdf::load(a->file));
      target_model.emplace(&*rgl);
      target = [&b = *target_model](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) {
        for (size_t i = 0; i < f.size(); ++i) f[i] = b.eval(wo[i], wi[i]);
      };
    } else if (!a->measured.empty() || ends_with(a->file, ".binary")) {
      measured = std::make_shared<MerlBrdf>(MerlBrdf::load(a->file));
      if (a->trilinear) measured->set_lookup(MerlLookup::trilinear), measured->build_sampler();
    } else if (ends_with(a->file, ".brdf")) {
      BrdfFile tf = load_brdf_file(a->file);
      for (const auto& [k, v] : parse_param_assignments(a->target_params)) set_param(tf, k, v);
      target_glsl = std::make_unique<GlslBrdf>(std::move(tf));
      target = [&g = *target_glsl](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) { g.eval(wo, wi, f); };
    } else {
      const MaterialSpec spec = parse_material_argument(a->file);
      target_model.emplace(brdf_of(spec));
      target = [&b = *target_model](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> f) {
        for (size_t i = 0; i < f.size(); ++i) f[i] = b.eval(wo[i], wi[i]);
      };
    }
    if (a->trilinear && !measured) throw InputError("fit: --trilinear reads measured data; the target is not a .binary file");
    if (!a->compare.empty() && !measured)
      throw InputError("fit: --compare draws the measured data beside the fit; the target is not a .binary file");
    const auto bins = [&](int count, uint64_t seed) { return measured ? fit_bins(*measured, count, seed) : fit_bins(target, count, seed); };
    const std::string stem = target_stem(a->file);

    if (!a->brdf.empty()) return fit_file_command(*a, bins, measured, stem);
    if (!a->params.empty()) throw InputError("fit: --param sets a --brdf file's parameter; give --brdf");
    FitOptions opt;
    opt.options.model = model_option(a->model);
    opt.bins = a->bins;
    opt.seed = a->seed;
    opt.starts = a->starts;
    opt.threads = a->threads;  // the target was evaluated once, in fit_bins: the Disney fit runs on the CPU
    for (const std::string& f : a->fix) {
      const size_t eq = f.find('=');
      const auto p = eq == std::string::npos ? std::nullopt : param_from_name(f.substr(0, eq));
      if (!p) throw InputError(fmt::format("--fix: '{}' is not name=value with a material parameter name", f));
      float v = 0;
      try {
        size_t used = 0;
        v = std::stof(f.substr(eq + 1), &used);
        if (used != f.size() - eq - 1) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        throw InputError(fmt::format("--fix: '{}': the value is not a number", f));
      }
      if (!(v >= 0 && v <= 1)) throw InputError(fmt::format("--fix: '{}': the value must be in [0, 1]", f));
      opt.fixed.push_back({*p, v});
    }
    const std::vector<FitBin> fit_data = bins(opt.bins, opt.seed);
    std::atomic<int64_t> done{0};
    std::unique_ptr<ProgressMeter> meter;
    if (!a->quiet) {
      opt.progress = &done;
      meter = std::make_unique<ProgressMeter>(stderr, done, fit_work(opt), "facet fit");
    }
    const FitResult r = fit_disney(fit_data, opt);
    if (meter) meter->stop();
    MaterialSpec spec;
    spec.material = r.material;
    spec.options = opt.options;
    spec.name = a->name;
    if (spec.name.empty()) spec.name = stem;
    nlohmann::json j = material_to_json(spec);
    std::string undetermined;
    for (MaterialParam q : r.undetermined) {
      j["undetermined"].push_back(param_name(q));
      undetermined += (undetermined.empty() ? "" : ", ") + std::string(param_name(q));
    }
    const std::string json = j.dump(2);
    const std::string line = fmt::format("{} bins, {} starts, RMS log error {:.3e}, {:.2f} s{}", a->bins, r.starts, r.rms_log_error, r.seconds,
                                         undetermined.empty() ? ""
                                                              : fmt::format("; the data do not determine {} (the residual does not change "
                                                                            "with them: their values are arbitrary)", undetermined));
    if (a->summary) {
      *a->summary = line;
    } else {
      fmt::print(std::cout, "{}\n", json);
      fmt::print(std::cerr, "facet fit: {}\n", line);
    }
    if (!a->out.empty()) write_file_atomic(a->out, json + "\n");
    if (!a->compare.empty()) {
      const auto t = std::chrono::steady_clock::now();
      if (!a->quiet) fmt::print(std::cerr, "facet fit: rendering the comparison {} ...\n", a->compare);
      write_measured_vs_fit(a->compare, measured, std::filesystem::path(a->file).filename().string(), spec);
      if (!a->quiet)
        fmt::print(std::cerr, "facet fit: comparison {} in {:.2f} s\n", a->compare, std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count());
    }
    return 0;
  }
}

// Several targets: each fitted as alone (the same JSON), into --out DIR as STEM.json; under mpirun
// rank r fits targets r, r + N, …, and rank 0 prints every target's line in the order given.
int fit_many(const FitArgs& a) {
  if (!a.measured.empty()) throw InputError("fit: --measured takes one file; give several targets as arguments");
  if (a.out.empty()) throw InputError("fit: several targets need --out DIR (one STEM.json each)");
  if (!a.name.empty() || !a.compare.empty()) throw InputError("fit: --name and --compare apply to one target");
  if (a.files.empty()) throw InputError("fit: give the targets");
  std::unique_ptr<MpiSession> mpi;
  if (launched_by_mpi()) mpi = std::make_unique<MpiSession>();
  const int rank = mpi ? mpi->rank() : 0, size = mpi ? mpi->size() : 1;
  std::string error;
  try {
    std::filesystem::create_directories(a.out);
  } catch (const std::exception& e) {
    error = fmt::format("--out {}: cannot make the folder ({})", a.out, e.what());
  }
  std::string mine;  // "index<TAB>line" rows for this rank's targets
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = size_t(rank); error.empty() && i < a.files.size(); i += size_t(size)) {
    auto one = std::make_shared<FitArgs>(a);
    one->file = a.files[i];
    one->quiet = true;
    one->out = (std::filesystem::path(a.out) / (target_stem(a.files[i]) + ".json")).string();
    std::string line;
    one->summary = &line;
    try {
      fit_one(one);
    } catch (const std::exception& e) {
      error = e.what();
    }
    mine += fmt::format("{}\t{}: {} -> {}\n", i, a.files[i], line, one->out);
  }
  std::vector<std::string> texts = {mine};  // every rank's rows, on rank 0
  if (mpi) {
    const std::string first = mpi_first_error(*mpi, error);
    if (first == "-") return kMpiQuietStatus;  // rank 0 reports the error, and its status is the job's
    if (!first.empty()) throw InputError(first);
    texts = mpi_gather_text(*mpi, mine);
    if (rank != 0) return 0;
  } else if (!error.empty()) {
    throw InputError(error);
  }
  std::vector<std::string> rows(a.files.size());
  for (const std::string& text : texts) {
    size_t at = 0;
    for (size_t nl = text.find('\n'); nl != std::string::npos; at = nl + 1, nl = text.find('\n', at)) {
      const std::string row = text.substr(at, nl - at);
      rows[std::stoul(row.substr(0, row.find('\t')))] = row.substr(row.find('\t') + 1);
    }
  }
  for (const std::string& r : rows) fmt::print(std::cout, "{}\n", r);
  if (!a.quiet)
    fmt::print(std::cerr, "facet fit: {} targets fitted into {}{} in {:.2f} s\n", a.files.size(), a.out,
               mpi ? fmt::format(" on {} processes", size) : "", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}

}  // namespace

}  // namespace facet::cli
