// apps/facet/cmd_fit.cpp — `facet fit FILE.binary`: the Disney parameters of a measured BRDF
// (facet/analysis/fit.h), printed as a JSON material usable in a scene, with the residual; and
// optionally a side-by-side picture of the measured data and the fit.
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "options.h"
#include "facet/analysis/fit.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/progress.h"
#include "facet/render/compare.h"

namespace facet::cli {

void add_fit_command(CLI::App& root, std::vector<Command>& commands) {
  struct Args {
    std::string file, measured, model = "principled", out, compare, name;
    std::vector<std::string> fix;
    int bins = 1500, starts = FitOptions{}.starts, threads = 0;
    uint64_t seed = 1;
    bool trilinear = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = root.add_subcommand("fit", "Fit the Disney parameters to a measured MERL BRDF (Ceres Solver)");
  sub->add_option("file", a->file, "MERL .binary file (or --measured FILE)");
  sub->add_option("--measured", a->measured, "MERL .binary file, as for brdf, verify and plot");
  add_model_option(sub, a->model, "model to fit: principled or disney2012")->capture_default_str();
  sub->add_option("--fix", a->fix, "hold a parameter: name=value (repeatable), e.g. --fix metallic=0 --fix subsurface=0");
  sub->add_option("--bins", a->bins, "measured bins in the error (more: slower, steadier)")->capture_default_str()->check(CLI::Range(50, 200000));
  sub->add_option("--starts", a->starts, "starting points surveyed (more: slower, surer of the global minimum)")->capture_default_str()->check(CLI::Range(1, 1000));
  add_threads_option(sub, a->threads);
  add_seed_option(sub, a->seed, "which bins and which random starts");
  add_quiet_flag(sub, a->quiet);
  sub->add_flag("--trilinear", a->trilinear, "read the measured data with trilinear interpolation");
  sub->add_option("-o,--out", a->out, "also write the fitted material to this .json file (atomically)");
  sub->add_option("--name", a->name, "the fitted material's name (default: the file's stem)");
  sub->add_option("--compare", a->compare, "write a PNG: the measured BRDF (left) and the fit (right) on spheres, path-traced");
  sub->footer("The error is the cosine-weighted log difference, sum of [log(1 + cos(theta_i) f_fit) - log(1 + cos(theta_i) f_measured)]^2\n"
              "over the bins; the residual printed is its RMS. Many starting points are surveyed on a few bins, the best three\n"
              "refined on all of them (docs/measured.md).\n"
              "Example:\n  facet brdf tabulate roughness=0.3,metallic=1 --out copper.binary && facet fit copper.binary --compare fit.png");
  commands.push_back({sub, [a] {
    if (a->file.empty() == a->measured.empty())
      throw InputError("fit: give the MERL file once, as FILE or --measured FILE");
    if (a->file.empty()) a->file = a->measured;
    auto measured = std::make_shared<MerlBrdf>(MerlBrdf::load(a->file));
    if (a->trilinear) measured->set_lookup(MerlLookup::trilinear), measured->build_sampler();
    FitOptions opt;
    opt.options.model = model_option(a->model);
    opt.bins = a->bins;
    opt.seed = a->seed;
    opt.starts = a->starts;
    opt.threads = a->threads;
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
    std::atomic<int64_t> done{0};
    std::unique_ptr<ProgressMeter> meter;
    if (!a->quiet) {
      opt.progress = &done;
      meter = std::make_unique<ProgressMeter>(stderr, done, fit_work(opt), "facet fit");
    }
    const FitResult r = fit_measured(*measured, opt);
    if (meter) meter->stop();
    MaterialSpec spec;
    spec.material = r.material;
    spec.options = opt.options;
    spec.name = a->name;
    if (spec.name.empty()) {
      const size_t slash = a->file.find_last_of('/');
      spec.name = a->file.substr(slash == std::string::npos ? 0 : slash + 1);
      if (spec.name.size() > 7 && spec.name.substr(spec.name.size() - 7) == ".binary") spec.name.resize(spec.name.size() - 7);
    }
    const std::string json = material_to_json(spec).dump(2);
    fmt::print(std::cout, "{}\n", json);
    fmt::print(std::cerr, "facet fit: {} bins, {} starts, RMS log error {:.3e}, {:.2f} s\n", a->bins, r.starts, r.rms_log_error, r.seconds);
    if (!a->out.empty()) write_file_atomic(a->out, json + "\n");
    if (!a->compare.empty()) write_png(a->compare, render_measured_vs_fit(measured, spec));
    return 0;
  }});
}

}  // namespace facet::cli
