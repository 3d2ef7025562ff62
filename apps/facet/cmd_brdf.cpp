// apps/facet/cmd_brdf.cpp — `facet brdf eval | sample | pdf | albedo`: the CSV batch interface to the BRDF
// (contract in DESIGN.md and facet/analysis/brdf_batch.h).
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "commands.h"
#include "options.h"
#include "facet/analysis/brdf_batch.h"
#include "facet/bsdf/rgl.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/scene/material_spec.h"

namespace facet::cli {

namespace {

struct BrdfArgs {
  std::string input, output, model = "principled", measured, brdf_file;
  std::vector<std::string> params;
  bool g_remap = false, trilinear = false;
  CLI::Option* model_option = nullptr;  // given on the command line, or the default
  AlbedoBatch albedo;
};

MerlBrdf load_measured(const std::string& path, bool trilinear) {
  MerlBrdf m = MerlBrdf::load(path);
  if (trilinear) {
    m.set_lookup(MerlLookup::trilinear);
    m.build_sampler();
  }
  return m;
}

int run_brdf(BrdfQuery query, const BrdfArgs& a) {
  BrdfOptions options;
  const bool openpbr = a.model == "openpbr";
  if (!openpbr) options.model = model_option(a.model);
  options.g_remap = a.g_remap;
  if (openpbr && a.g_remap) throw InputError("facet brdf: --g-remap is a Disney option; openpbr has no G remap");

  // --measured: a MERL .binary table, or an RGL .bsdf tensor file (bsdf/rgl.h).
  std::optional<MerlBrdf> merl;
  std::optional<RglBrdf> rgl;
  std::optional<AnyBrdf> measured;
  if (!a.measured.empty()) {
    if (is_rgl_path(a.measured)) {
      if (a.trilinear) throw InputError("facet brdf: --trilinear applies to a MERL .binary file, not an RGL .bsdf file");
      rgl.emplace(RglBrdf::load(a.measured));
      measured.emplace(&*rgl);
    } else {
      merl.emplace(load_measured(a.measured, a.trilinear));
      measured.emplace(&*merl);
    }
  }
  const AnyBrdf* m = measured ? &*measured : nullptr;
  if (!a.brdf_file.empty() && m) throw InputError("facet brdf: give --measured or --brdf, not both");
  // The Disney model's options mean nothing for a file's BRDF: said, not ignored.
  if (m || !a.brdf_file.empty()) {
    const char* what = m ? "--measured" : "--brdf";
    if (a.model_option && a.model_option->count()) throw InputError(fmt::format("facet brdf: --model applies to the Disney model, not to {} FILE", what));
    if (a.g_remap) throw InputError(fmt::format("facet brdf: --g-remap applies to the Disney model, not to {} FILE", what));
  }
  if (a.trilinear && !m) throw InputError("facet brdf: --trilinear applies to a --measured MERL file");
  if (a.brdf_file.empty() && !a.params.empty()) throw InputError("facet brdf: --param applies to a .brdf file (--brdf FILE)");
  std::shared_ptr<FileBrdf> brdf_file;
  if (!a.brdf_file.empty()) brdf_file = load_file_brdfs({a.brdf_file}, parse_param_assignments(a.params)).front();
  std::istringstream file;
  std::istream* in = &std::cin;
  std::string source = "<stdin>";
  if (!a.input.empty() && a.input != "-") {
    file.str(read_input_file(a.input, "CSV file", kMaxTextBytes));
    in = &file;
    source = a.input;
  }
  if (a.output.empty() || a.output == "-") {
    std::ostringstream buffer;  // nothing reaches stdout unless every row was valid
    run_brdf_batch(query, options, *in, source, buffer, m, a.albedo, brdf_file.get(), openpbr);
    std::cout << buffer.str() << std::flush;
  } else {
    std::ostringstream buffer;
    run_brdf_batch(query, options, *in, source, buffer, m, a.albedo, brdf_file.get(), openpbr);
    write_file_atomic(a.output, buffer.str());
  }
  return 0;
}

}  // namespace

void add_brdf_commands(CLI::App& root, std::vector<Command>& commands) {
  CLI::App* brdf = root.add_subcommand("brdf", "Evaluate, sample, get the pdf or the albedo of the BRDF for rows of a CSV file");
  brdf->require_subcommand(1);
  brdf->footer(  // its own examples, not the top level's
      "Examples:\n"
      "  printf 'roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\\n0.3,0,0.6,0.8,0,-0.6,0.8\\n' | facet brdf eval\n"
      "  facet brdf eval --model disney2012 --in queries.csv --out f.csv\n"
      "  facet brdf sample --in wo_u.csv --out samples.csv         (columns wo_x,wo_y,wo_z,u1,u2,u3)\n"
      "  facet brdf albedo --model openpbr --in rows.csv -n 1000000  (OpenPBR's own column names)\n"
      "  facet brdf eval --measured gold.binary --in queries.csv   (a MERL or RGL file, no material columns)\n"
      "  facet brdf eval --brdf ward.brdf --param alpha_x=0.2 --in queries.csv\n"
      "  facet brdf tabulate roughness=0.3,metallic=1 --out copper.binary\n"
      "Run 'facet brdf QUERY --help' for a query's columns.");
  const struct {
    const char* name;
    BrdfQuery query;
    const char* help;
    const char* columns;
  } kinds[] = {
      {"eval", BrdfQuery::eval, "f(wo, wi) per row: writes f_r,f_g,f_b", "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z"},
      {"sample", BrdfQuery::sample, "sample wi for (wo, u1, u2, u3): writes wi_x,wi_y,wi_z,pdf,w_r,w_g,w_b",
       "wo_x,wo_y,wo_z,u1,u2,u3"},
      {"pdf", BrdfQuery::pdf, "density of sample() at wi: writes pdf", "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z"},
      {"albedo", BrdfQuery::albedo,
       "directional albedo per row (Monte Carlo, importance-sampled): writes albedo_r,albedo_g,albedo_b,se_r,se_g,se_b",
       "wo_x,wo_y,wo_z"},
  };
  for (const auto& k : kinds) {
    auto args = std::make_shared<BrdfArgs>();
    CLI::App* sub = brdf->add_subcommand(k.name, k.help);
    sub->add_option("-i,--in", args->input, "CSV input file (default: standard input)");
    add_out_option(sub, args->output, "CSV output file, written atomically (default: standard output)");
    add_hidden_alias(sub, "--input", args->input);
    add_hidden_alias(sub, "--output", args->output);
    args->model_option = add_model_option(sub, args->model, "BRDF model: disney2012, principled or openpbr (OpenPBR Surface: its material columns are its own names)")->capture_default_str();
    sub->add_flag("--g-remap", args->g_remap, "use the 2012 notes' specular G remap alpha_g = (0.5 + roughness/2)^2");
    sub->add_option("--measured", args->measured, "query this measured BRDF instead of the Disney model (no material columns): a MERL .binary file or an RGL .bsdf file");
    sub->add_flag("--trilinear", args->trilinear, "with --measured: trilinear interpolation instead of the nearest bin");
    sub->add_option("--brdf", args->brdf_file, "query this BRDF Explorer .brdf file, evaluated by its own GLSL (no material columns)");
    sub->add_option("--param", args->params, "NAME=VALUE: a parameter of the --brdf file (repeatable)")->type_name("NAME=VALUE");
    if (k.query == BrdfQuery::albedo) {
      sub->add_option("-n,--samples", args->albedo.samples, "samples per row")->capture_default_str()->check(CLI::Range(int64_t(1), int64_t(1) << 40));
      add_seed_option(sub, args->albedo.seed, "row r uses the stream albedo_row_seed(seed, r)");
    }
    sub->footer(fmt::format(
        "Columns: {} (required, local frame: normal = +z, tangent = +x), plus any material column:\n"
        "  baseColor_r baseColor_g baseColor_b (linear) metallic subsurface specular roughness\n"
        "  specularTint anisotropic sheen sheenTint clearcoat clearcoatGloss, in [0, 1]; transmission: specTrans\n"
        "  diffTrans (in [0, 1]), ior (in [1, 3]), thin (0 or 1) -- a transmissive row is the BSDF, wi below the\n"
        "  surface transmits; glTF's sheen layer: khrSheenColor_r _g _b khrSheenRoughness. Missing ones take the\n"
        "  Disney defaults. Bad rows are reported as FILE:LINE:COLUMN and exit 2.\n"
        "Example:\n"
        "  printf '{}\\n{}\\n' | facet brdf {} --model disney2012",
        k.columns, std::string("roughness,") + k.columns,
        k.query == BrdfQuery::sample   ? "0.3,0,0.6,0.8,0.25,0.5,0.1"
        : k.query == BrdfQuery::albedo ? "0.3,0,0.6,0.8"
                                       : "0.3,0,0.6,0.8,0,-0.6,0.8",
        k.name));
    const BrdfQuery q = k.query;
    commands.push_back({sub, [q, args] { return run_brdf(q, *args); }});
  }

  // tabulate: any analytic material in MERL layout.
  struct TabArgs {
    std::string material, out, model = "principled", brdf_file;
    std::vector<std::string> params;
    bool g_remap = false;
  };
  auto t = std::make_shared<TabArgs>();
  CLI::App* tab = brdf->add_subcommand("tabulate", "Write an analytic material as a MERL .binary file (90 x 90 x 180 bins, bin centres)");
  tab->add_option("material", t->material, "inline material (roughness=0.3,metallic=1,baseColor=0.9/0.6/0.2), a .json file, or an RGL .bsdf file");
  add_model_option(tab, t->model, "disney2012 or principled (a material's own model key wins)")->capture_default_str();
  tab->add_flag("--g-remap", t->g_remap, "the 2012 notes' specular G remap");
  tab->add_option("-o,--out", t->out, "output .binary file (written atomically)")->required();
  tab->add_option("--brdf", t->brdf_file, "a BRDF Explorer .brdf file instead (a positional FILE.brdf too): its GLSL at the bins' centres");
  tab->add_option("--param", t->params, "NAME=VALUE: a parameter of the .brdf file (repeatable)")->type_name("NAME=VALUE");
  tab->footer("Examples:\n  facet brdf tabulate roughness=0.3,metallic=1,baseColor=0.95/0.64/0.54 --out copper.binary\n"
              "  facet brdf tabulate walter.brdf --param alphaG=0.2 --out walter.binary\n"
              "  facet brdf tabulate paper_white_rgb.bsdf --out paper.binary");
  commands.push_back({tab, [t] {
    if (t->brdf_file.empty() && t->material.size() > 5 && t->material.compare(t->material.size() - 5, 5, ".brdf") == 0)
      t->brdf_file = t->material, t->material.clear();
    if (!t->brdf_file.empty()) {
      if (!t->material.empty()) throw InputError("facet brdf tabulate: give a material or a .brdf file, not both");
      const auto file = load_file_brdfs({t->brdf_file}, parse_param_assignments(t->params)).front();
      file->table().save(t->out);  // the GLSL at every bin's centre, in one batch (bsdf/file_brdf.h)
      fmt::print("facet brdf tabulate: {} ({}) -> {}\n", file->file().name, describe_params(file->file()), t->out);
      return 0;
    }
    if (!t->params.empty()) throw InputError("facet brdf tabulate: --param applies to a .brdf file");
    if (is_rgl_path(t->material)) {  // an RGL measured BRDF: its model at every bin's centre
      const RglBrdf rgl = RglBrdf::load(t->material);
      MerlBrdf::tabulate([&](Vec3 wo, Vec3 wi) { return rgl.eval(wo, wi); }).save(t->out);
      fmt::print("facet brdf tabulate: {} (RGL, {}) -> {}\n", t->material, rgl.description(), t->out);
      return 0;
    }
    const Model model = model_option(t->model);
    MaterialSpec spec = parse_material_argument(t->material, {model, false});
    if (t->g_remap) spec.options.g_remap = true;
    const DisneyBrdf analytic(spec.material, spec.options);
    MerlBrdf::tabulate([&](Vec3 wo, Vec3 wi) { return analytic.eval(wo, wi); }).save(t->out);
    fmt::print("facet brdf tabulate: {} ({}) -> {}\n", spec.name, model_name(spec.options.model), t->out);
    return 0;
  }});
}

}  // namespace facet::cli
