// apps/facet/cmd_verify.cpp — `facet verify`: positivity, reciprocity, energy and sampling
// checks over a sweep of materials (facet/analysis/verify.h). Exit 1 when a check fails.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "commands.h"
#include "options.h"
#include "facet/analysis/verify.h"
#include "facet/render/distributed.h"
#include "facet/bsdf/rgl.h"
#include "facet/error.h"
#include "facet/progress.h"

namespace facet::cli {

void add_verify_command(CLI::App& root, std::vector<Command>& commands) {
  struct Args {
    std::string model = "principled", measured;
    std::vector<std::string> files, params, require, only;
    bool g_remap = false, all = false, trilinear = false, quiet = false;
    int64_t samples = 100000, pairs = 10000, furnace_samples = VerifyConfig{}.furnace_samples;
    uint64_t seed = 1;
    int random = 200, threads = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = root.add_subcommand("verify", "Check positivity, reciprocity, energy and sampling over a sweep of materials");
  sub->add_option("-m,--model", a->model, "BRDF model: disney2012, principled or openpbr")->capture_default_str();
  sub->add_flag("--g-remap", a->g_remap, "use the 2012 notes' specular G remap");
  sub->add_option("-n,--samples", a->samples, "samples per albedo estimate and per chi-square test")
      ->capture_default_str()->check(CLI::Range(int64_t{1000}, int64_t{100000000}));
  sub->add_option("--pairs", a->pairs, "direction pairs per material for positivity and reciprocity")
      ->capture_default_str()->check(CLI::Range(int64_t{1}, int64_t{100000000}));
  sub->add_option("-s,--seed", a->seed, "random seed (materials and all estimates)")->capture_default_str();
  sub->add_option("--random", a->random, "number of random materials (the sweep's default is 200)")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  sub->add_option("-j,--threads", a->threads, "worker threads (0: all cores)")->capture_default_str()
      ->check(CLI::Range(0, 1024));
  sub->add_option("--furnace-samples", a->furnace_samples, "samples per white-furnace estimate (0: no furnace table)")
      ->capture_default_str()->check(CLI::Range(int64_t(0), int64_t(1) << 40));
  sub->add_option("--only", a->only, "only the sweep's rows and furnace rows whose names start with one of these")
      ->delimiter(',')->type_name("PREFIX,...");
  add_quiet_flag(sub, a->quiet);
  sub->add_flag("--all", a->all, "print a row for every random material, not only the worst");
  sub->add_option("--measured", a->measured, "check this measured BRDF instead of the model sweep: a MERL .binary file, or an RGL .bsdf file (reported as the .brdf files are)");
  sub->add_flag("--trilinear", a->trilinear, "with --measured: trilinear interpolation");
  sub->add_option("files,--brdf", a->files, "BRDF Explorer .brdf files: one table of the seed's criteria for all of them");
  sub->add_option("--param", a->params, "NAME=VALUE: a .brdf parameter (every file that has it)")->type_name("NAME=VALUE");
  sub->add_option("--require", a->require, "with .brdf files: criteria that must hold (positivity, reciprocity, energy)")
      ->delimiter(',');
  sub->footer(
      "Examples:\n"
      "  facet verify                        the principled model, default sweep\n"
      "  facet verify --model disney2012     reports Disney 2012's known energy gain\n"
      "  facet verify --model openpbr        OpenPBR Surface: its sweep and the specification's furnace list\n"
      "  facet verify --samples 1000000 --seed 7 --all\n"
      "  facet verify --only metallic=,metal   the metallic rows and the metal furnace rows\n"
      "  facet verify ../shared/data/brdf-explorer/*.brdf   a table for the user's own BRDFs");
  commands.push_back({sub, [a] {
    if (launched_by_mpi() && (!a->files.empty() || !a->measured.empty()))
      throw InputError("facet verify: under mpirun the model sweep is spread over the ranks; check .brdf files and --measured without mpirun");
    VerifyConfig cfg;
    const bool openpbr = a->model == "openpbr";
    if (!openpbr) cfg.options.model = model_option(a->model);
    cfg.options.g_remap = a->g_remap;
    cfg.samples = a->samples;
    cfg.pairs = a->pairs;
    cfg.seed = a->seed;
    cfg.random_materials = a->random;
    cfg.furnace_samples = a->furnace_samples;
    cfg.threads = a->threads;
    if (!a->files.empty()) {
      if (!a->measured.empty()) throw InputError("facet verify: give .brdf files or --measured, not both");
      const auto files = load_file_brdfs(a->files, parse_param_assignments(a->params));
      std::vector<const FileBrdf*> ptrs;
      for (const auto& f : files) ptrs.push_back(f.get());
      const VerifyReport report = run_verify_files(ptrs, cfg, a->require);
      print_verify_report(report, std::cout, a->all);
      return report.passed ? 0 : 1;
    }
    if (!a->params.empty() || !a->require.empty()) throw InputError("facet verify: --param and --require apply to .brdf files");
    if (openpbr) {
      if (!a->measured.empty()) throw InputError("facet verify: --model openpbr checks the model; --measured checks data (give one)");
      if (a->g_remap) throw InputError("facet verify: --g-remap is a Disney option; openpbr has no G remap");
      if (launched_by_mpi()) throw InputError("facet verify: --model openpbr runs in one process (its sweep is not spread over mpirun's ranks yet)");
      if (!a->only.empty()) filter_rows_by_prefix(cfg, a->only);
      std::atomic<int64_t> done{0};
      std::unique_ptr<ProgressMeter> meter;
      if (!a->quiet) {
        cfg.progress = &done;
        meter = std::make_unique<ProgressMeter>(stderr, done, int64_t(openpbr_verify_materials(cfg.random_materials, cfg.seed).size() +
                                                                       (cfg.furnace_samples > 0 ? openpbr_furnace_list().size() : 0)),
                                                "facet verify");
      }
      const VerifyReport report = run_verify_openpbr(cfg);
      if (meter) meter->stop();
      print_verify_report(report, std::cout, a->all);
      return report.passed ? 0 : 1;
    }
    if (!a->only.empty()) {
      if (!a->measured.empty()) throw InputError("facet verify: --only selects rows of the model sweep, not of --measured");
      select_rows_by_prefix(cfg, a->only);
    }
    if (!a->measured.empty() && is_rgl_path(a->measured)) {  // an RGL tensor file: one row of the files' table
      if (a->trilinear) throw InputError("facet verify: --trilinear applies to a MERL .binary file, not an RGL .bsdf file");
      const RglBrdf rgl = RglBrdf::load(a->measured);
      const VerifyReport report = run_verify_rgl(rgl, std::filesystem::path(a->measured).stem().string(), cfg);
      print_verify_report(report, std::cout, a->all);
      return report.passed ? 0 : 1;
    }
    std::optional<MerlBrdf> measured;
    if (!a->measured.empty()) {
      measured.emplace(MerlBrdf::load(a->measured));
      if (a->trilinear) measured->set_lookup(MerlLookup::trilinear), measured->build_sampler();
      cfg.furnace_samples = 0;
    }
    if (launched_by_mpi()) {  // the sweep's rows dealt out over the ranks; rank 0 merges and prints
      MpiSession mpi;
      std::string error, bytes;
      VerifyReport report;
      try {
        report = run_verify_shard(cfg, mpi.rank(), mpi.size());
        bytes = verify_shard_bytes(report, mpi.rank(), mpi.size());
      } catch (const std::exception& e) {
        error = e.what();
      }
      const std::string first = mpi_first_error(mpi, error);
      if (first == "-") return kMpiQuietStatus;  // rank 0 reports the error, and its status is the job's
      if (!first.empty()) throw InputError(first);
      const std::vector<std::string> shards = mpi_gather_text(mpi, bytes);
      if (mpi.rank() != 0) return 0;
      verify_merge_shards(report, shards, mpi.size());
      print_verify_report(report, std::cout, a->all);
      return report.passed ? 0 : 1;
    }
    std::atomic<int64_t> done{0};
    std::unique_ptr<ProgressMeter> meter;
    if (!a->quiet && !measured) {
      cfg.progress = &done;
      meter = std::make_unique<ProgressMeter>(stderr, done, verify_work(cfg), "facet verify");
    }
    const VerifyReport report = measured ? run_verify_measured(*measured, a->measured, cfg) : run_verify(cfg);
    if (meter) meter->stop();
    print_verify_report(report, std::cout, a->all);
    return report.passed ? 0 : 1;
  }});
}

}  // namespace facet::cli
