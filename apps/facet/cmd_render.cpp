// apps/facet/cmd_render.cpp — `facet render [SCENE]`: fills a RenderJob from the arguments,
// installs the Ctrl-C handler and the progress meter, and calls the library (facet/render/job.h).
#include <chrono>
#include <csignal>
#include <cstdio>
#include <unistd.h>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "commands.h"
#include "options.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/render/job.h"
#include "facet/scene/load.h"

namespace facet::cli {

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free int");

// SIGINT (Ctrl-C) and SIGTERM (what schedulers send): stop at the end of the pass, write what is
// done (and the checkpoint), exit 130 or 143.
extern "C" void on_signal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  g_interrupted.store(true, std::memory_order_relaxed);
}

}  // namespace

void add_render_command(CLI::App& root, std::vector<Command>& commands) {
  struct Args {
    std::string scene, builtin = "default", out = "facet.png", model, tonemap = "neutral", filter = "box",
                strategy = "mis", env_sampling = "importance", env, shadow_caustics;
    std::vector<std::string> aovs;
    std::string checkpoint, resume;
    double checkpoint_every = 60;
    int checkpoint_passes = 0;
    int width = 800, height = 450, spp = 64, max_depth = 16, threads = 0;
    uint64_t seed = 1;
    float exposure = 0, env_strength = 1, env_rotation = 0, aperture_radius = 0, focus_distance = 1;
    double film_limit_gb = 4, time_limit = 0;
    bool quiet = false, force = false, info = false, stats = false, glass_walk = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = root.add_subcommand("render", "Path-trace a scene: a facet JSON scene, glTF 2.0 (.gltf/.glb) or OBJ; default: the built-in default scene (--builtin)");
  sub->add_option("scene", a->scene, "scene file: .json (docs/scene-format.md), .gltf, .glb or .obj; none: the built-in scene");
  CLI::Option* o_builtin = sub->add_option("--builtin", a->builtin, "built-in scene when no file is given: default (the README's picture: materials by roughness, lobes and glass on a floor), grid (5 x 5 spheres, metallic x roughness, under the sky) or furnace (the same grid in a white furnace: the benchmark's)")
      ->capture_default_str();
  sub->add_option("-o,--out", a->out, "output: .png (a linear .exr with metadata is written beside it), .exr or .pfm")->capture_default_str();
  CLI::Option* o_width = sub->add_option("--width", a->width, "image width (default: the scene's, else 800)")->check(CLI::Range(1, 65536));
  CLI::Option* o_height = sub->add_option("--height", a->height, "image height (default: the scene's, else 450)")->check(CLI::Range(1, 65536));
  CLI::Option* o_spp = sub->add_option("--spp", a->spp, "samples per pixel (default: the scene's, else 64)")->check(CLI::Range(1, 1 << 24));
  CLI::Option* o_depth = sub->add_option("--max-depth", a->max_depth, "maximum path depth (default: the scene's, else 16)")->check(CLI::Range(0, 1024));
  CLI::Option* o_filter = sub->add_option("--filter", a->filter, "pixel filter: box or gaussian (sigma 0.5 px, radius 1.5 px)");
  sub->add_option("-s,--seed", a->seed, "random seed")->capture_default_str();
  sub->add_option("-j,--threads", a->threads, "threads (0: all cores)")->capture_default_str()->check(CLI::Range(0, 1024));
  sub->add_option("-m,--model", a->model, "override every Disney material's model: disney2012 or principled");
  sub->add_option("--light-sampling", a->strategy, "mis (light and BRDF sampling, power heuristic), light (next-event only) or brdf (BRDF only)")
      ->capture_default_str();
  sub->add_option("--env-sampling", a->env_sampling, "environment light sampling: importance (by luminance) or uniform")->capture_default_str();
  sub->add_option("--shadow-caustics", a->shadow_caustics,
                  "light through smooth glass spheres onto surfaces by manifold next-event estimation: delta (point, spot "
                  "and directional lights), all (area lights too) or off (default: the scene's render.shadowCaustics, "
                  "else all; docs/renderer.md)");
  sub->add_option("--env", a->env, "replace the environment with this equirectangular map (.hdr, .exr, .pfm)");
  CLI::Option* o_envs = sub->add_option("--env-strength", a->env_strength, "environment radiance scale");
  CLI::Option* o_envr = sub->add_option("--env-rotation", a->env_rotation, "environment rotation about +y, degrees");
  CLI::Option* o_aperture = sub->add_option("--aperture-radius", a->aperture_radius,
                                            "a thin-lens camera: the lens's radius in scene units (0: a pinhole, the default); "
                                            "replaces the scene's camera.apertureRadius");
  CLI::Option* o_focus = sub->add_option("--focus-distance", a->focus_distance,
                                         "the thin lens's plane in focus, its distance along the view direction "
                                         "(default: the scene's camera.focusDistance, else the distance to lookAt)");
  sub->add_option("--exposure", a->exposure, "PNG exposure in stops")->capture_default_str()->check(CLI::Range(-20.0, 20.0));
  sub->add_option("--tonemap", a->tonemap, "PNG tone mapping: none, clamp or neutral (Khronos PBR Neutral)")->capture_default_str();
  sub->add_option("--film-limit-gb", a->film_limit_gb, "refuse films needing more memory than this (GiB)")->capture_default_str()->check(CLI::Range(0.0, 1e6));
  sub->add_flag("--glass-walk", a->glass_walk,
                 "reference: sample clear glass by the microfacet random walk (Heitz 2016), with --light-sampling brdf");
  sub->add_flag("--force", a->force, "render even past --film-limit-gb");
  sub->add_flag("-q,--quiet", a->quiet, "print nothing (no progress, no statistics)");
  CLI::Option* o_time = sub->add_option("--time", a->time_limit, "render for about this many seconds: passes until the budget is spent (--spp, if given, caps them); the true spp goes in the metadata")
      ->check(CLI::Range(0.0, 1e7));
  sub->add_option("--aov", a->aovs, "AOV layers for denoisers in the EXR, comma-separated: albedo (first hit's base colour), normal (its shading normal), depth (Z)")
      ->delimiter(',');
  sub->add_option("--checkpoint", a->checkpoint,
                  "write the accumulated passes to this file (atomically) every --checkpoint-every seconds and when stopped "
                  "(SIGINT, SIGTERM, --time); continue with --resume");
  sub->add_option("--checkpoint-every", a->checkpoint_every, "seconds between checkpoints")->capture_default_str()->check(CLI::Range(1e-3, 1e9));
  sub->add_option("--checkpoint-passes", a->checkpoint_passes, "also a checkpoint every this many passes (0: by time only)")
      ->capture_default_str()->check(CLI::Range(0, 1 << 30));
  sub->add_option("--resume", a->resume,
                  "continue the render a --checkpoint file holds (the same scene and options, checked): the result is the "
                  "uninterrupted render's, bit for bit, with or without mpirun");
  sub->add_flag("--stats", a->stats, "print where the time went: load, set-up (BVH, lights), passes, writing");
  sub->add_flag("--info", a->info, "print what the scene file loads, approximates and ignores, and render nothing");
  sub->footer("Ctrl-C stops the render at the end of the current pass and writes the image so far (its true spp in the\n"
              "EXR metadata); the exit status is then 130.\n\n"
              "Examples:\n  facet render\n  facet render scenes/cornell.json --spp 256 --out cornell.png\n"
              "  facet render ../shared/data/gltf/DamagedHelmet.glb --env ../shared/data/env/museum.exr --out helmet.png\n"
              "  facet render --model disney2012 --out disney.png\n"
              "  facet render --builtin grid --width 256 --height 256 --max-depth 64 --out grid.png");
  commands.push_back({sub, [=] {
    // Under mpirun (several processes) every rank runs the job; rank 0 alone speaks and writes.
    std::unique_ptr<MpiSession> mpi;
    if (launched_by_mpi()) {
      if (a->info) throw InputError("--info: run it without mpirun");
      mpi = std::make_unique<MpiSession>();
    }
    const bool rank0 = !mpi || mpi->rank() == 0;
    const bool quiet = a->quiet || !rank0;
    if (o_builtin->count() && !a->scene.empty())
      throw InputError(fmt::format("--builtin: a scene file is given too ({}); give one or the other", a->scene));
    if (o_time->count() && !(a->time_limit > 0)) throw InputError(fmt::format("--time: {} is not a positive number of seconds", a->time_limit));
    if (a->info) {
      if (a->scene.empty()) throw InputError("--info: give a scene file");
      fmt::print(std::cout, "{}", scene_info(a->scene, load_scene(a->scene)));
      return 0;
    }
    RenderJob job;
    job.scene_path = a->scene;
    job.builtin = a->builtin;
    job.out = a->out;
    if (o_width->count()) job.width = a->width;
    if (o_height->count()) job.height = a->height;
    if (o_spp->count()) job.spp = a->spp;
    if (o_depth->count()) job.max_depth = a->max_depth;
    if (o_filter->count()) {
      if (a->filter == "box") job.filter = PixelFilter::box;
      else if (a->filter == "gaussian") job.filter = PixelFilter::gaussian;
      else throw InputError(fmt::format("--filter: '{}' is not box or gaussian", a->filter));
    }
    RenderSettings& st = job.settings;
    st.seed = a->seed, st.threads = a->threads;
    if (!a->model.empty()) st.model = model_option(a->model);
    if (a->strategy == "mis") st.strategy = LightStrategy::mis;
    else if (a->strategy == "light") st.strategy = LightStrategy::light;
    else if (a->strategy == "brdf") st.strategy = LightStrategy::brdf;
    else throw InputError(fmt::format("--light-sampling: '{}' is not mis, light or brdf", a->strategy));
    st.glass_walk = a->glass_walk;
    if (a->env_sampling == "importance") st.env_importance = true;
    else if (a->env_sampling == "uniform") st.env_importance = false;
    else throw InputError(fmt::format("--env-sampling: '{}' is not importance or uniform", a->env_sampling));
    if (!a->shadow_caustics.empty()) {
      job.shadow_caustics = shadow_caustics_from_name(a->shadow_caustics);
      if (!job.shadow_caustics) throw InputError(fmt::format("--shadow-caustics: '{}' is not off, delta or all", a->shadow_caustics));
    }
    job.env_path = a->env;
    if (o_envs->count()) job.env_strength = a->env_strength;
    if (o_envr->count()) job.env_rotation = a->env_rotation;
    if (o_aperture->count()) job.aperture_radius = a->aperture_radius;
    if (o_focus->count()) job.focus_distance = a->focus_distance;
    job.exposure = a->exposure;
    if (a->tonemap == "none") job.tonemap = ToneMap::none;
    else if (a->tonemap == "clamp") job.tonemap = ToneMap::clamp;
    else if (a->tonemap == "neutral") job.tonemap = ToneMap::neutral;
    else throw InputError(fmt::format("--tonemap: '{}' is not none, clamp or neutral", a->tonemap));
    job.film_limit_bytes = a->film_limit_gb * 1024.0 * 1024.0 * 1024.0;
    job.force = a->force;
    job.aovs = a->aovs;
    job.checkpoint = a->checkpoint, job.resume = a->resume;
    job.checkpoint_every_s = a->checkpoint_every;
    job.checkpoint_every_passes = a->checkpoint_passes;
    job.mpi = mpi.get();

    if (o_time->count()) {
      job.settings.time_limit_s = a->time_limit;
      if (!o_spp->count()) job.spp = 1 << 24;  // the budget decides
    }
    const auto t_load = std::chrono::steady_clock::now();
    check_writable_destination(job.out);  // before the work, not after it
    // Loading a large glTF takes seconds: on a terminal say so while it lasts (the line is cleared
    // however it ends, so that an error stays one line), and how long it took once done.
    const bool tty = isatty(fileno(stderr)) != 0;
    struct LoadingLine {
      bool shown = false;
      void clear() {
        if (shown) fmt::print(stderr, "\r\033[K"), shown = false;
      }
      ~LoadingLine() { clear(); }
    } loading;
    if (!quiet && !job.scene_path.empty() && tty) {
      fmt::print(stderr, "facet render: loading {} ...", job.scene_path);
      std::fflush(stderr);
      loading.shown = true;
    }
    PreparedRender p;
    if (mpi) {  // every rank loads the scene; one line for the job if any fails
      std::string error;
      try {
        p = prepare(job);
      } catch (const std::exception& e) {
        error = e.what();
      }
      const std::string first = mpi_first_error(*mpi, error);
      if (first == "-") return kMpiQuietStatus;  // rank 0 reports the error, and its status is the job's
      if (!first.empty()) throw InputError(first);
    } else {
      p = prepare(job);
    }
    const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load).count();
    loading.clear();
    if (!quiet && !job.scene_path.empty()) fmt::print(stderr, "facet render: loaded {} in {:.2f} s\n", job.scene_path, load_seconds);
    // What loading lost is said, not silent: an 8-bit environment map in full, the rest counted.
    if (!quiet) {
      size_t others = 0;
      for (const std::string& n : p.notes) {
        if (n.find("approximated: environment ") == 0) fmt::print(stderr, "facet render: warning: {}\n", n.substr(14));
        else ++others;
      }
      if (others > 0)
        fmt::print(stderr, "facet render: {} thing{} in the scene approximated or ignored ('facet render --info {}' lists them)\n", others,
                   others == 1 ? "" : "s", job.scene_path);
    }
    std::atomic<int64_t> done{0};
    p.settings.cancel = &g_interrupted;
    p.settings.progress = &done;
    g_interrupted = false;
    g_signal = 0;
    auto* previous = std::signal(SIGINT, on_signal);
    auto* previous_term = std::signal(SIGTERM, on_signal);
    RenderJobResult r;
    {
      // With a time budget the work is the time.
      std::unique_ptr<ProgressMeter> meter;
      if (!quiet && p.settings.time_limit_s > 0)
        meter = std::make_unique<ProgressMeter>(stderr, p.settings.time_limit_s);
      else if (!quiet)
        meter = std::make_unique<ProgressMeter>(stderr, done, int64_t(p.settings.width) * p.settings.height * p.settings.spp);
      try {
        r = run_render_job(job, p);
      } catch (const MpiQuietExit& e) {
        return e.code;
      }
    }
    std::signal(SIGINT, previous);
    std::signal(SIGTERM, previous_term);
    if (!rank0) return 0;
    const int stopped_code = g_signal.load() == SIGTERM ? 143 : 130;
    const RenderStats& s = r.stats;
    if (s.spp == 0) {
      fmt::print(stderr, "facet render: interrupted before the first pass completed; nothing written\n");
      return stopped_code;
    }
    if (!quiet) {
      std::string files;
      for (const auto& f : r.written) files += (files.empty() ? "" : ", ") + f;
      // The rates are over the passes alone; the setup (BVH, light sampler) is given apart.
      const double tracing = std::max(1e-9, s.seconds - s.setup_seconds);
      fmt::print(std::cout, "facet render: {}x{}, {} spp{}{}{} in {:.2f} s: {:.3g} camera samples/s, {:.3g} rays/s (setup {:.2f} s) -> {}\n",
                 p.settings.width, p.settings.height, s.spp, s.cancelled ? fmt::format(" (interrupted; {} requested)", p.settings.spp) : "",
                 r.resumed_spp > 0 ? fmt::format(" (resumed at {})", r.resumed_spp) : "",
                 mpi ? fmt::format(" on {} processes", mpi->size()) : "", s.seconds, double(s.camera_samples) / tracing,
                 double(s.rays) / tracing, s.setup_seconds, files);
      if (r.checkpoints > 0)
        fmt::print(std::cout, "facet render: {} checkpoint{} of {:.1f} MB to {} ({:.3f} s each)\n", r.checkpoints, r.checkpoints == 1 ? "" : "s",
                   double(r.checkpoint_bytes) / 1e6, job.checkpoint, r.checkpoint_seconds / r.checkpoints);
    }
    if (a->stats)
      fmt::print(std::cout,
                 "facet render: time: load {:.3f} s, set-up (BVH, lights, materials) {:.3f} s, {} passes {:.3f} s "
                 "({:.3f} s/pass, {:.1f} ns per camera sample), write {:.3f} s; {} rays ({:.2f} per camera sample){}\n",
                 load_seconds, s.setup_seconds, s.passes, s.seconds - s.setup_seconds,
                 (s.seconds - s.setup_seconds) / std::max(1, s.passes), 1e9 * (s.seconds - s.setup_seconds) / double(std::max<int64_t>(1, s.camera_samples)),
                 r.write_seconds, s.rays, double(s.rays) / double(std::max<int64_t>(1, s.camera_samples)),
                 s.time_limited ? fmt::format("; stopped by --time {:g} s at {} spp", p.settings.time_limit_s, s.spp) : "");
    return s.cancelled ? stopped_code : 0;
  }});
}

}  // namespace facet::cli
