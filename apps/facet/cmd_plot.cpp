// apps/facet/cmd_plot.cpp — `facet plot VIEW [materials...] [options] --out FILE`: the views of
// facet/plot/views.h. Materials are JSON files (*.json) or inline lists "key=value,key=value".
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "options.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/plot/views.h"
#include "facet/progress.h"

namespace facet::cli {

namespace {

struct PlotArgs {
  std::vector<std::string> materials;
  std::string out, csv, measured, model = "principled";
  std::vector<std::string> brdf_files, params;
  int width = 0, height = 0;
  bool quiet = false;
};

// What was written, as render and bake say theirs: "facet plot polar: 2 materials -> polar.png".
int report(const PlotArgs& a, const char* view, size_t materials) {
  if (a.quiet) return 0;
  const std::string what = materials == 0 ? "" : fmt::format("{} material{} ", materials, materials == 1 ? "" : "s");
  fmt::print(stderr, "facet plot {}: {}-> {}{}\n", view, what, a.out, a.csv.empty() ? "" : ", " + a.csv);
  return 0;
}

// `materials`: whether the view draws materials (all but terms, which takes its parameters as
// options): their positional arguments, --measured and --model.
void add_common(CLI::App* sub, PlotArgs& a, const std::string& view, int w, int h, bool materials = true) {
  a.width = w, a.height = h;
  a.out = view + ".png";
  if (materials)
    sub->add_option("materials", a.materials,
                    "materials: FILE.json or key=value,... (e.g. roughness=0.3,metallic=1,baseColor=0.9/0.6/0.2,"
                    "model=disney2012,name=gold); default: the Disney defaults");
  sub->add_option("-o,--out", a.out, "output image: .png, .svg or .pdf")->capture_default_str();
  // Pixels for PNG; an SVG or PDF takes the same numbers as points (1/72 in).
  // A size of 0 is worked out by the view (from the number of materials, or the width).
  const std::string auto_note = view == "sphere" ? " (default: from the number of materials)" : " (default: what the picture needs at that width)";
  CLI::Option* ow = sub->add_option("--width", a.width, "image width in pixels (points for SVG/PDF)" + (w > 0 ? "" : auto_note))->check(CLI::Range(16, 16384));
  CLI::Option* oh = sub->add_option("--height", a.height, "image height in pixels (points for SVG/PDF)" + (h > 0 ? "" : auto_note))->check(CLI::Range(16, 16384));
  if (w > 0) ow->capture_default_str();
  if (h > 0) oh->capture_default_str();
  sub->add_option("--csv", a.csv, "also write the numbers behind the plot as CSV");
  add_quiet_flag(sub, a.quiet);
  if (!materials) return;
  sub->add_option("--measured", a.measured, "a measured BRDF file (MERL .binary or RGL .bsdf), drawn beside the materials");
  sub->add_option("--brdf", a.brdf_files, "BRDF Explorer .brdf files, drawn beside the materials (a positional FILE.brdf too)");
  sub->add_option("--param", a.params, "NAME=VALUE: a parameter of the .brdf files (every file that has it)")->type_name("NAME=VALUE");
  add_model_option(sub, a.model, "the model of every material that names none: principled or disney2012")->capture_default_str();
}

// The analytic materials, then the measured file (drawn beside them), or the Disney defaults.
std::vector<MaterialSpec> materials_of(const PlotArgs& a) {
  const Model model = model_option(a.model);
  std::vector<MaterialSpec> out;
  std::vector<std::string> files = a.brdf_files;
  for (const std::string& m : a.materials) {
    if (m.size() > 5 && m.compare(m.size() - 5, 5, ".brdf") == 0) files.push_back(m);
    else out.push_back(parse_material_argument(m, {model, false}));
  }
  if (files.empty() && !a.params.empty()) throw InputError("--param applies to .brdf files (--brdf FILE)");
  for (const auto& f : load_file_brdfs(files, parse_param_assignments(a.params))) {
    MaterialSpec spec;
    spec.name = f->file().name;
    spec.brdf_file = f;
    out.push_back(std::move(spec));
  }
  if (!a.measured.empty()) {
    MaterialSpec measured;
    measured.name = std::filesystem::path(a.measured).filename().string();
    if (is_rgl_path(a.measured)) measured.rgl = std::make_shared<const RglBrdf>(RglBrdf::load(a.measured));
    else measured.measured = std::make_shared<const MerlBrdf>(MerlBrdf::load(a.measured));
    out.push_back(std::move(measured));
  }
  if (out.empty()) out.push_back({"defaults", DisneyMaterial{}, BrdfOptions{model, false}, nullptr, nullptr, nullptr, nullptr});
  return out;
}

plot::Output output_of(const PlotArgs& a) { return {a.out, a.width, a.height, a.csv}; }

plot::Channels channels_of(const std::string& s) {
  if (s == "lum") return plot::Channels::luminance;
  if (s == "rgb") return plot::Channels::rgb;
  throw InputError(fmt::format("--channels: '{}' is not lum or rgb", s));
}

}  // namespace

void add_plot_command(CLI::App& root, std::vector<Command>& commands) {
  CLI::App* plot = root.add_subcommand("plot", "Draw the views graphics people use to understand a BRDF (PNG, SVG, PDF)");
  plot->require_subcommand(1);
  plot->footer(
      "Examples:\n"
      "  facet plot polar roughness=0.3\n"
      "  facet plot polar roughness=0.2 roughness=0.2,model=disney2012 --log --out polar.svg\n"
      "  facet plot slice metallic=1,roughness=0.4 --log\n"
      "  facet plot lobe roughness=0.5,anisotropic=0.8 --theta-i 60\n"
      "  facet plot albedo roughness=1 roughness=1,model=disney2012 --white\n"
      "  facet plot terms --roughness 0.4\n"
      "  facet plot sphere metallic=1,roughness=0.3 clearcoat=1 sheen=1,roughness=1");

  {
    auto a = std::make_shared<PlotArgs>();
    auto o = std::make_shared<plot::PolarOptions>();
    auto ch = std::make_shared<std::string>("lum");
    CLI::App* s = plot->add_subcommand("polar", "f in the plane of incidence for a fixed wi, lobes overlaid");
    add_common(s, *a, "polar", 900, 560);
    s->add_option("--theta-i", o->theta_i, "incident polar angle (degrees)")->capture_default_str()->check(CLI::Range(0.0, 89.9));
    s->add_option("--phi-i", o->phi_i, "incident azimuth (degrees; the plane of incidence)")->capture_default_str();
    s->add_flag("--log", o->log, "logarithmic radius (4 decades)");
    s->add_flag("--cos", o->times_cos, "multiply by cos(theta_o)");
    s->add_option("--channels", *ch, "lum (one curve per material) or rgb")->capture_default_str();
    commands.push_back({s, [a, o, ch] {
      o->channels = channels_of(*ch);
      const std::vector<MaterialSpec> mats = materials_of(*a);
      plot::plot_polar(mats, *o, output_of(*a));
      return report(*a, "polar", mats.size());
    }});
  }
  {
    auto a = std::make_shared<PlotArgs>();
    auto o = std::make_shared<plot::SliceOptions>();
    auto ch = std::make_shared<std::string>("lum");
    CLI::App* s = plot->add_subcommand("slice", "the theta_h x theta_d image slice for a fixed phi_d, false colour");
    add_common(s, *a, "slice", 900, 0);
    s->add_option("--phi-d", o->phi_d, "difference azimuth (degrees)")->capture_default_str();
    s->add_option("--phi-h", o->phi_h, "half-vector azimuth (degrees; matters for anisotropy)")->capture_default_str();
    s->add_flag("--log", o->log, "logarithmic colour scale (4 decades below the 99th percentile of the values)");
    s->add_option("--exposure", o->exposure, "linear scale: f is shown as (f * 2^exposure)^(1/gamma), saturating at 1")->capture_default_str()->check(CLI::Range(-30.0, 30.0));
    s->add_option("--gamma", o->gamma, "linear scale: the display gamma (1: proportional to f)")->capture_default_str()->check(CLI::Range(0.1, 10.0));
    s->add_option("--resolution", o->resolution, "samples per axis")->capture_default_str()->check(CLI::Range(8, 2048));
    s->add_option("--channel", *ch, "lum, r, g or b")->capture_default_str();
    commands.push_back({s, [a, o, ch] {
      if (*ch == "lum") o->channel = -1;
      else if (*ch == "r") o->channel = 0;
      else if (*ch == "g") o->channel = 1;
      else if (*ch == "b") o->channel = 2;
      else throw InputError(fmt::format("--channel: '{}' is not lum, r, g or b", *ch));
      const std::vector<MaterialSpec> mats = materials_of(*a);
      plot::plot_slice(mats, *o, output_of(*a));
      return report(*a, "slice", mats.size());
    }});
  }
  {
    auto a = std::make_shared<PlotArgs>();
    auto o = std::make_shared<plot::LobeOptions>();
    CLI::App* s = plot->add_subcommand("lobe", "the 3D lobe for a fixed incident direction, shaded");
    add_common(s, *a, "lobe", 900, 0);
    s->add_option("--theta-i", o->theta_i, "incident polar angle (degrees)")->capture_default_str()->check(CLI::Range(0.0, 89.9));
    s->add_option("--phi-i", o->phi_i, "incident azimuth (degrees)")->capture_default_str();
    s->add_option("--elevation", o->elevation, "camera elevation (degrees)")->capture_default_str()->check(CLI::Range(-89.0, 89.0));
    s->add_option("--azimuth", o->azimuth, "camera azimuth (degrees)")->capture_default_str();
    s->add_flag("--cos", o->times_cos, "multiply by cos(theta_o)");
    s->add_flag("--wireframe", o->wireframe, "draw a wireframe instead of a shaded surface");
    s->add_flag("--own-scale{false}", o->shared_scale,
                "scale each material's panel to its own largest value (default: one scale for all, so that sizes compare)");
    s->add_option("--resolution", o->resolution, "theta steps (phi uses twice as many)")->capture_default_str()->check(CLI::Range(4, 256));
    commands.push_back({s, [a, o] {
      const std::vector<MaterialSpec> mats = materials_of(*a);
      plot::plot_lobe(mats, *o, output_of(*a));
      return report(*a, "lobe", mats.size());
    }});
  }
  {
    auto a = std::make_shared<PlotArgs>();
    auto o = std::make_shared<plot::AlbedoOptions>();
    auto ch = std::make_shared<std::string>("lum");
    CLI::App* s = plot->add_subcommand("albedo", "directional albedo against theta_o (the energy picture)");
    add_common(s, *a, "albedo", 900, 560);
    s->add_flag("--white", o->white, "set every baseColor to white (the white furnace)");
    s->add_option("--channels", *ch, "lum or rgb")->capture_default_str();
    s->add_option("--samples", o->samples, "importance samples per angle")->capture_default_str()->check(CLI::Range(100, 100000000));
    add_seed_option(s, o->seed);
    commands.push_back({s, [a, o, ch] {
      o->channels = channels_of(*ch);
      const std::vector<MaterialSpec> mats = materials_of(*a);
      plot::plot_albedo(mats, *o, output_of(*a));
      return report(*a, "albedo", mats.size());
    }});
  }
  {
    auto a = std::make_shared<PlotArgs>();
    auto o = std::make_shared<plot::TermsOptions>();
    CLI::App* s = plot->add_subcommand("terms", "the seed's terms D, F, G and Fd against angle (the teaching view)");
    add_common(s, *a, "terms", 1000, 760, false);
    s->add_option("--roughness", o->roughness, "perceptual roughness")->capture_default_str()->check(CLI::Range(0.0, 1.0));
    s->add_option("--f0", o->f0, "normal-incidence reflectance F0")->capture_default_str()->check(CLI::Range(0.0, 1.0));
    s->add_option("--theta-v", o->theta_v, "view angle of the G and Fd panels (degrees)")->capture_default_str()->check(CLI::Range(0.0, 89.0));
    s->add_option("--clearcoat-gloss", o->clearcoat_gloss, "clearcoat gloss of the gamma = 1 curve")->capture_default_str()->check(CLI::Range(0.0, 1.0));
    commands.push_back({s, [a, o] {
      plot::plot_terms(*o, output_of(*a));
      return report(*a, "terms", 0);
    }});
  }
  {
    auto a = std::make_shared<PlotArgs>();
    auto o = std::make_shared<plot::SphereOptions>();
    CLI::App* s = plot->add_subcommand("sphere", "a lit sphere per material, side by side (material balls)");
    add_common(s, *a, "sphere", 0, 0);
    s->add_option("--light-theta", o->light_theta, "light polar angle from the view axis (degrees)")->capture_default_str()->check(CLI::Range(0.0, 180.0));
    s->add_option("--light-phi", o->light_phi, "light azimuth, 0 = right, 90 = up (degrees)")->capture_default_str();
    s->add_option("--light", o->light_intensity, "light irradiance")->capture_default_str()->check(CLI::Range(0.0, 1e6));
    s->add_option("--ambient", o->ambient, "radiance of the uniform environment (not used with --env)")->capture_default_str()->check(CLI::Range(0.0, 1e6));
    s->add_option("--exposure", o->exposure, "exposure in stops")->capture_default_str()->check(CLI::Range(-20.0, 20.0));
    auto env = std::make_shared<std::string>();
    auto env_rotation = std::make_shared<float>(0.0f);
    auto env_strength = std::make_shared<float>(1.0f);
    CLI::Option* o_light = s->get_option("--light");
    s->add_option("--env", *env, "an equirectangular environment map (.hdr, .exr, .pfm) instead of the uniform ambient; "
                                 "the directional light is then off unless --light is given");
    s->add_option("--env-rotation", *env_rotation, "environment rotation about +y, degrees (as render's)")->capture_default_str();
    s->add_option("--env-strength", *env_strength, "environment radiance scale")->capture_default_str()->check(CLI::Range(0.0f, 1e30f));
    CLI::Option* o_samples = s->add_option("--samples", o->ambient_samples, "environment samples per rendered pixel (2 x 2 per drawn pixel); "
                                                   "default 16, with --env 64, each a BRDF and a map sample")->check(CLI::Range(1, 1 << 20));
    s->add_option("--passes", o->passes, "sample sets of --samples each, averaged (the explorer's progressive sphere adds "
                                         "one per pass; its picture after k passes is this one with --passes k)")
        ->capture_default_str()->check(CLI::Range(1, 1 << 16));
    s->add_option("--resolution", o->resolution, "rendered pixels across each sphere (default: twice the drawn size)")
        ->check(CLI::Range(8, 8192));
    add_threads_option(s, o->threads, "threads (0: all cores); the image does not depend on it");
    commands.push_back({s, [a, o, env, env_rotation, env_strength, o_light, o_samples] {
      const bool* quiet = &a->quiet;
      const std::vector<MaterialSpec> mats = materials_of(*a);
      Environment map;
      if (!env->empty()) {
        std::string note;
        map = environment_from_file(*env, *env_rotation, *env_strength, &note);
        if (!note.empty() && !*quiet) fmt::print(stderr, "facet plot: warning: {}\n", note.substr(14));
        o->environment = &map;
        if (o_light->count() == 0) o->light_intensity = 0;
        if (o_samples->count() == 0) o->ambient_samples = 64;
      }
      check_writable_destination(a->out);  // before the work, not after it
      if (!a->csv.empty()) check_writable_destination(a->csv);
      std::atomic<int64_t> done{0};
      std::unique_ptr<ProgressMeter> meter;
      if (!*quiet) {
        o->progress = &done;
        meter = std::make_unique<ProgressMeter>(stderr, done, 1000 * int64_t(mats.size()), "facet plot sphere");
      }
      plot::Output out = output_of(*a);
      const auto [w, h] = plot::sphere_default_size(mats.size());
      if (out.width == 0) out.width = w;
      if (out.height == 0) out.height = h;
      plot::plot_sphere(mats, *o, out);
      if (meter) meter->stop();
      return report(*a, "sphere", mats.size());
    }});
  }
}

}  // namespace facet::cli
