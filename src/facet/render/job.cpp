// facet/render/job.cpp — see job.h.
#include "facet/render/job.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/render/checkpoint.h"

namespace facet {

PreparedRender prepare(const RenderJob& job) {
  PreparedRender p;
  const std::string ext = lower_extension(job.out);
  if (ext != ".png" && ext != ".exr" && ext != ".pfm")
    throw InputError(fmt::format("{}: the output must be .png (a .exr is written beside it), .exr or .pfm", job.out));
  RenderHints hints;
  if (!job.scene_text.empty() || !job.scene_path.empty()) {
    LoadedScene ls = !job.scene_text.empty()
                         ? load_json_scene_text(job.scene_text, job.scene_path.empty() ? "<scene>" : job.scene_path, ".")
                         : load_scene(job.scene_path);
    p.scene = std::move(ls.scene);
    hints = ls.hints;
    p.notes = std::move(ls.notes);
    p.scene_name = job.scene_path.empty() ? "<scene>" : job.scene_path;
    if (!job.scene_text.empty() && !ls.has_camera) frame_camera(p.scene);
  } else if (job.builtin == "default") {
    p.scene = default_scene();
    p.scene_name = "built-in default";
  } else if (job.builtin == "grid") {
    p.scene = grid_scene();
    p.scene_name = "built-in grid";
  } else if (job.builtin == "furnace") {
    p.scene = furnace_grid_scene();
    p.scene_name = "built-in furnace";
  } else {
    throw InputError(fmt::format("--builtin: '{}' is not default, grid or furnace", job.builtin));
  }
  Environment& env = p.scene.environment;
  if (!job.env_path.empty()) {
    env.kind = Environment::Kind::map;
    std::string note;
    env.map = std::make_shared<Texture>(read_environment_image(job.env_path, &note));
    if (!note.empty()) p.notes.push_back(note);
    env.map_path = job.env_path;
  }
  if (job.env_strength) {
    if (!std::isfinite(*job.env_strength) || *job.env_strength < 0) throw InputError("--env-strength: must be a finite number ≥ 0");
    env.strength = *job.env_strength;
  }
  if (job.env_rotation) {
    if (!std::isfinite(*job.env_rotation)) throw InputError("--env-rotation: must be finite");
    env.rotation_deg = *job.env_rotation;
  }
  Camera& cam = p.scene.camera;
  if (job.aperture_radius) {
    if (!(*job.aperture_radius >= 0 && *job.aperture_radius <= 1e9f))
      throw InputError(fmt::format("--aperture-radius: {} is not a radius in [0, 1e9] scene units", *job.aperture_radius));
    if (cam.kind == Camera::Kind::orthographic && *job.aperture_radius > 0)
      throw InputError("--aperture-radius: the scene's camera is orthographic; a thin lens needs a perspective one");
    cam.aperture_radius = *job.aperture_radius;
  }
  if (job.focus_distance) {
    if (!(*job.focus_distance > 0 && *job.focus_distance <= 1e9f))
      throw InputError(fmt::format("--focus-distance: {} is not a distance in (0, 1e9] scene units", *job.focus_distance));
    cam.focus_distance = *job.focus_distance;
  }

  if (!(std::abs(job.exposure) <= 20)) throw InputError(fmt::format("--exposure: {} is not a finite number in [-20, 20]", job.exposure));
  if (!(job.film_limit_bytes >= 0)) throw InputError("--film-limit-gb: must be a number ≥ 0");
  RenderSettings& st = p.settings;
  st = job.settings;
  st.width = job.width.value_or(hints.width > 0 ? hints.width : 800);
  st.height = job.height.value_or(hints.height > 0 ? hints.height : 450);
  st.spp = job.spp.value_or(hints.spp > 0 ? hints.spp : 64);
  st.max_depth = job.max_depth.value_or(hints.max_depth >= 0 ? hints.max_depth : 16);
  if (job.shadow_caustics) st.shadow_caustics = *job.shadow_caustics;
  else if (const auto named = shadow_caustics_from_name(hints.shadow_caustics)) st.shadow_caustics = *named;  // checked by the loader
  if (job.filter) st.filter = *job.filter;
  else if (hints.filter == "gaussian") st.filter = PixelFilter::gaussian;
  if (st.width < 1 || st.height < 1 || st.width > 65536 || st.height > 65536)
    throw InputError(fmt::format("--width/--height: {}x{} is not a valid image size", st.width, st.height));
  if (st.spp < 1) throw InputError(fmt::format("--spp: {} is not a positive sample count", st.spp));
  if (!(std::isfinite(st.time_limit_s) && st.time_limit_s >= 0))
    throw InputError(fmt::format("--time: {} is not a finite number of seconds >= 0", st.time_limit_s));
  for (const std::string& a : job.aovs)
    if (a != "albedo" && a != "normal" && a != "depth")
      throw InputError(fmt::format("--aov: '{}' is not albedo, normal or depth", a));
  if (!job.aovs.empty() && ext == ".pfm")
    throw InputError(fmt::format("--aov: {} is a PFM, which has no layers: write .exr (or .png, with its .exr)", job.out));
  const double bytes = double(st.width) * double(st.height) * (kFilmBytesPerPixel + (job.aovs.empty() ? 0.0 : kAovBytesPerPixel));
  if (bytes > job.film_limit_bytes && !job.force)
    throw InputError(fmt::format("--width/--height: a {}x{} film needs {:.2f} GiB, over the {:.2f} GiB limit (--film-limit-gb, or --force)",
                                 st.width, st.height, bytes / (1024.0 * 1024 * 1024), job.film_limit_bytes / (1024.0 * 1024 * 1024)));
  return p;
}

RenderJobResult run_render_job(const RenderJob& job, const PreparedRender& p) {
  RenderJobResult r;
  const RenderSettings& st = p.settings;
  const bool rank0 = !job.mpi || job.mpi->rank() == 0;
  const bool with_aovs = !job.aovs.empty();
  // The checkpoint first: a wrong one is refused before the set-up, not after.
  std::string identity;
  if (!job.checkpoint.empty() || !job.resume.empty()) {
    if (!(job.checkpoint_every_s > 0)) throw InputError(fmt::format("--checkpoint-every: {} is not a positive number of seconds", job.checkpoint_every_s));
    RenderIdentityInputs in;
    in.scene_path = job.scene_path, in.builtin = job.builtin, in.env_path = job.env_path;
    in.env_strength = job.env_strength.value_or(-1.0f), in.env_rotation = job.env_rotation.value_or(0.0f);
    in.aperture_radius = job.aperture_radius.value_or(-1.0f), in.focus_distance = job.focus_distance.value_or(-1.0f);
    in.settings = st, in.aovs = with_aovs;
    identity = render_identity(in);
    if (!job.checkpoint.empty()) check_writable_destination(job.checkpoint);
  }
  Film film(st.width, st.height, with_aovs);
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<Renderer> renderer_slot;
  std::string setup_error;
  try {
    if (!job.resume.empty() && rank0) {
      film = read_checkpoint(job.resume, identity);
      r.resumed_spp = film.spp;
    }
    renderer_slot.emplace(p.scene, st);
  } catch (const std::exception& e) {
    if (!job.mpi) throw;
    setup_error = e.what();
  }
  if (job.mpi) {  // every rank set up, or the job ends with the first failing rank's one line
    const std::string first = mpi_first_error(*job.mpi, setup_error);
    if (first == "-") throw MpiQuietExit{};
    if (!first.empty()) throw InputError(first);
  }
  const Renderer& renderer = *renderer_slot;
  auto last = std::chrono::steady_clock::now();
  int since_last = 0;
  const auto checkpoint = [&](const Film& f) {
    const auto t = std::chrono::steady_clock::now();
    write_checkpoint(job.checkpoint, identity, f);
    r.checkpoint_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    r.checkpoint_bytes = f.beauty.size() * sizeof(double) + f.aov.size() * sizeof(double) + identity.size();
    ++r.checkpoints;
    last = std::chrono::steady_clock::now(), since_last = 0;
  };
  const auto after_pass = [&](const Film& f) {
    if (job.checkpoint.empty() || f.spp >= st.spp) return;  // the last pass: the image says it
    ++since_last;
    if ((job.checkpoint_every_passes > 0 && since_last >= job.checkpoint_every_passes) ||
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count() >= job.checkpoint_every_s)
      checkpoint(f);
  };
  if (job.mpi) render_passes_mpi(*job.mpi, renderer, film, &r.stats, after_pass, job.distributed);
  else render_passes(renderer, film, &r.stats, after_pass);
  if (!rank0) return r;  // the other ranks write nothing
  r.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.stats.setup_seconds = renderer.setup_seconds();
  // Stopped early (a signal, the budget): the film so far, to continue with --resume.
  if (!job.checkpoint.empty() && film.spp < st.spp && film.spp > r.resumed_spp) checkpoint(film);
  r.stats.spp = film.spp;
  r.stats.cancelled = film.spp < st.spp && !r.stats.time_limited;
  if (r.stats.spp == 0) return r;  // cancelled before the first pass: nothing to write
  RenderAovs& aovs = r.aovs;
  if (with_aovs) film.fill_aovs(&aovs);
  r.image = film.image();
  const Image& img = r.image;
  if (!job.write) return r;
  // One id for the files of one run: the PNG, written last, carries the id of the EXR beside it,
  // so a reader can tell a matched pair from one a killed run left half-replaced.
  const std::string run_id = fmt::format("{}-{}", static_cast<long long>(std::time(nullptr)), static_cast<long>(getpid()));
  using T = MetaEntry::Type;
  const Metadata meta = {{"facet:runId", run_id},
                         {"facet:spp", std::to_string(r.stats.spp), T::int32},
                         {"facet:sppRequested", std::to_string(st.spp), T::int32},
                         {"facet:seed", std::to_string(st.seed)},  // 64 bits: text
                         {"facet:maxDepth", std::to_string(st.max_depth), T::int32},
                         {"facet:filter", st.filter == PixelFilter::gaussian ? "gaussian" : "box"},
                         {"facet:shadowCaustics", shadow_caustics_name(st.shadow_caustics)},
                         {"facet:renderTimeSeconds", fmt::format("{:.3f}", r.stats.seconds), T::float32},
                         {"facet:interrupted", r.stats.cancelled ? "true" : "false"},
                         {"facet:timeLimitSeconds", fmt::format("{:g}", st.time_limit_s), T::float32},
                         {"facet:timeLimited", r.stats.time_limited ? "true" : "false"},
                         {"facet:version", FACET_VERSION},
                         {"facet:scene", p.scene_name}};
  std::vector<ExrChannel> layers;
  const auto wants = [&](const char* name) { return std::find(job.aovs.begin(), job.aovs.end(), name) != job.aovs.end(); };
  if (wants("albedo"))
    for (int c = 0; c < 3; ++c) layers.push_back({std::string("albedo.") + "RGB"[c], &aovs.albedo.pixels[0][c], 3});
  if (wants("normal"))
    for (int c = 0; c < 3; ++c) layers.push_back({std::string("N.") + "XYZ"[c], &aovs.normal.pixels[0][c], 3});
  if (wants("depth")) layers.push_back({"Z", aovs.depth.data(), 1});
  const auto t_write = std::chrono::steady_clock::now();
  const std::string ext = lower_extension(job.out);
  if (ext == ".png") {
    const std::string exr = job.out.substr(0, job.out.size() - 4) + ".exr";
    write_exr(exr, img, meta, layers);
    write_png(job.out, img, job.exposure, job.tonemap, {{"facet:runId", run_id}});
    r.written = {job.out, exr};
  } else if (ext == ".exr") {
    write_exr(job.out, img, meta, layers);
    r.written = {job.out};
  } else {
    write_pfm(job.out, img);
    r.written = {job.out};
  }
  r.write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_write).count();
  return r;
}

}  // namespace facet
