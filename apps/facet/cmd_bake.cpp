// apps/facet/cmd_bake.cpp — `facet bake ENV --out DIR`: the real-time IBL assets of an environment
// (facet/bake/bake.h), and with --check the split-sum shading against the path tracer.
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "options.h"
#include "facet/bake/bake.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/progress.h"

namespace facet::cli {

void add_bake_command(CLI::App& root, std::vector<Command>& commands) {
  struct Args {
    BakeJob job;
    bool quiet = false, check = false;
    CheckJob check_job;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = root.add_subcommand("bake", "Bake an environment map for real-time engines: prefiltered GGX cube levels (KTX2 and EXR), irradiance SH, the DFG table, the shader");
  sub->add_option("env", a->job.env_path, "equirectangular environment map, 2:1 (.hdr, .exr, .pfm)")->required();
  add_out_option(sub, a->job.out_dir, "output folder (written whole or not at all; an existing bake there is replaced)")->required();
  sub->add_option("--size", a->job.size, "face size of level 0 in texels (each level halves it)")->capture_default_str()->check(CLI::Range(1, 4096));
  sub->add_option("--levels", a->job.levels, "prefiltered levels; level l has roughness l/(levels - 1)")->capture_default_str()->check(CLI::Range(1, 16));
  sub->add_option("--samples", a->job.samples, "GGX samples per texel")->capture_default_str()->check(CLI::Range(1, 1 << 16));
  sub->add_flag("--irradiance-cube", a->job.irradiance_cube,
                "also bake an irradiance cube (irradiance_<face>.exr, irradiance.ktx2); the shader's diffuse is the SH, always baked");
  CLI::Option* o_irr_size = sub->add_option("--irradiance-size", a->job.irradiance_size, "face size of the irradiance cube (with --irradiance-cube)")
                                ->capture_default_str()
                                ->check(CLI::Range(1, 512));
  sub->add_option("--lut-size", a->job.lut_size, "resolution of the DFG table (cos theta_v x roughness)")->capture_default_str()->check(CLI::Range(2, 1024));
  sub->add_option("--env-rotation", a->job.env_rotation, "environment rotation about +y, degrees (as render's)")->capture_default_str();
  sub->add_option("--env-strength", a->job.env_strength, "environment radiance scale")->capture_default_str()->check(CLI::Range(0.0f, 1e30f));
  add_threads_option(sub, a->job.threads, "threads (0: all cores); the result does not depend on it");
  add_quiet_flag(sub, a->quiet);
  sub->add_flag("--check", a->check, "also shade a roughness x metallic grid of spheres with the assets (the shader's formula) and path-trace them: "
                                     "a table of errors, DIR/check.csv and DIR/check.png (reference, split sum, |difference| x 4)");
  sub->add_option("--check-spp", a->check_job.spp, "path-traced samples per pixel for --check")->capture_default_str()->check(CLI::Range(4, 1 << 20));
  sub->add_option("--check-tile", a->check_job.tile, "pixels per sphere for --check")->capture_default_str()->check(CLI::Range(8, 1024));
  sub->footer("Files (docs/bake.md): specular.ktx2 (the cube with level l as mip l, half float), specular_l<level>_<face>.exr\n"
              "(faces px nx py ny pz nz, OpenGL's orientation), dfg.ktx2 / dfg.exr / dfg.png (A, B, E_avg; Burley albedo in A),\n"
              "manifest.json (layout, roughness per level, SH coefficients), facet_ibl.glsl (the shader that shades the principled\n"
              "model from them); with --irradiance-cube irradiance.ktx2 and irradiance_<face>.exr.\n"
              "Example:\n  facet bake museum.exr --out museum-ibl --check");
  commands.push_back({sub, [a, o_irr_size] {
    BakeJob& job = a->job;
    // A size for a cube that is not baked would be ignored without a word.
    if (o_irr_size->count() && !job.irradiance_cube) throw InputError("--irradiance-size applies to --irradiance-cube (the shader's diffuse is the SH)");
    check_bake_job(job);
    std::string note;
    const Environment env = load_bake_environment(job, &note);
    if (!note.empty()) fmt::print(stderr, "facet bake: warning: {}\n", note.substr(14));
    std::atomic<int64_t> done{0};
    std::unique_ptr<ProgressMeter> meter;
    if (!a->quiet) {
      job.progress = &done;
      meter = std::make_unique<ProgressMeter>(stderr, done, bake_work(job), "facet bake");
    }
    double seconds = 0;
    const IblAssets assets = bake_assets(job, env, &seconds);
    if (meter) meter->stop();
    std::vector<std::string> files = write_bake(job, assets);
    if (!a->quiet)
      fmt::print(stderr, "facet bake: {} files in {} ({:.2f} s: {} levels from {} px faces, {} samples per texel)\n", files.size(),
                 job.out_dir, seconds, job.levels, job.size, job.samples);
    if (!a->check) return 0;
    a->check_job.threads = job.threads;
    const CheckResult r = check_split_sum(assets, env, a->check_job);
    std::string csv = "roughness,metallic,reference,split_sum,rel_error,without_ms,rel_error_without_ms,rel_rmse,noise\n";
    fmt::print("{:>9} {:>8} {:>10} {:>10} {:>9} {:>14} {:>9} {:>7}\n", "roughness", "metallic", "reference", "split sum", "error",
               "error (no MS)", "rel RMSE", "noise");
    for (const CheckRow& row : r.rows) {
      fmt::print("{:>9.2f} {:>8.0f} {:>10.4f} {:>10.4f} {:>+8.2f}% {:>+13.2f}% {:>9.3f} {:>6.2f}%\n", row.roughness, row.metallic,
                 row.reference, row.split_sum, 100 * row.rel_error, 100 * row.rel_error_plain, row.rel_rmse, 100 * row.noise);
      csv += fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", row.roughness, row.metallic, row.reference,
                         row.split_sum, row.rel_error, row.plain, row.rel_error_plain, row.rel_rmse, row.noise);
    }
    write_file_atomic(job.out_dir + "/check.csv", csv);
    write_check_picture(job.out_dir + "/check.png", r, a->check_job);
    if (!a->quiet) fmt::print(stderr, "facet bake: {0}/check.csv, {0}/check.png\n", job.out_dir);
    return 0;
  }});
}

}  // namespace facet::cli
