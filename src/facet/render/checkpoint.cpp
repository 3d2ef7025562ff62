// facet/render/checkpoint.cpp — see checkpoint.h.
//
// The file: "facet-checkpoint 1\n", the identity's byte count and text, then width, height, spp,
// passes (int32 each), the AOV flag (uint8) and the film's doubles, little-endian as the machine
// writes them (a checkpoint is resumed where it was written, or on a machine of the same kind).
#include "facet/render/checkpoint.h"

#include <cstring>
#include <sstream>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"

namespace facet {

namespace {

constexpr std::string_view kMagic = "facet-checkpoint 1\n";

template <class T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

std::string file_fingerprint(const std::string& path, std::string_view what) {
  return fmt::format("{:016x}", fnv1a64(read_input_file(path, what)));
}

}  // namespace

uint64_t fnv1a64(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

std::string render_identity(const RenderIdentityInputs& in) {
  const RenderSettings& s = in.settings;
  std::string id;
  const auto line = [&](std::string_view key, const std::string& value) { id += fmt::format("{} {}\n", key, value); };
  line("scene", in.scene_path.empty() ? "built-in " + in.builtin : in.scene_path + " " + file_fingerprint(in.scene_path, "scene file"));
  line("env", in.env_path.empty() ? "the scene's" : in.env_path + " " + file_fingerprint(in.env_path, "environment map"));
  line("env-strength", in.env_strength < 0 ? "the scene's" : fmt::format("{}", in.env_strength));
  line("env-rotation", fmt::format("{}", in.env_rotation));
  if (in.aperture_radius >= 0) line("aperture-radius", fmt::format("{}", in.aperture_radius));
  if (in.focus_distance >= 0) line("focus-distance", fmt::format("{}", in.focus_distance));
  line("size", fmt::format("{}x{}", s.width, s.height));
  line("spp", fmt::format("{}", s.spp));
  line("max-depth", fmt::format("{}", s.max_depth));
  line("seed", fmt::format("{}", s.seed));
  line("filter", s.filter == PixelFilter::gaussian ? "gaussian" : "box");
  line("light-sampling", s.strategy == LightStrategy::mis ? "mis" : s.strategy == LightStrategy::light ? "light" : "brdf");
  line("env-sampling", s.env_importance ? "importance" : "uniform");
  line("model", !s.model ? "the materials'" : *s.model == Model::disney2012 ? "disney2012" : "principled");
  line("glass-walk", s.glass_walk ? "yes" : "no");
  line("shadow-caustics", shadow_caustics_name(s.shadow_caustics));
  line("aovs", in.aovs ? "yes" : "no");
  line("version", FACET_VERSION);
  return id;
}

void write_checkpoint(const std::string& path, const std::string& identity, const Film& film) {
  std::string out(kMagic);
  put(out, uint32_t(identity.size()));
  out += identity;
  put(out, int32_t(film.width)), put(out, int32_t(film.height)), put(out, int32_t(film.spp)), put(out, int32_t(film.passes));
  put(out, uint8_t(film.aov.empty() ? 0 : 1));
  if (!film.beauty.empty()) out.append(reinterpret_cast<const char*>(film.beauty.data()), film.beauty.size() * sizeof(double));
  if (!film.aov.empty()) out.append(reinterpret_cast<const char*>(film.aov.data()), film.aov.size() * sizeof(double));
  write_file_atomic(path, out);
}

Film read_checkpoint(const std::string& path, const std::string& identity) {
  const std::string b = read_input_file(path, "checkpoint");
  const auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: {}", path, what)); };
  if (b.compare(0, kMagic.size(), kMagic) != 0) fail("not a facet render checkpoint (--checkpoint writes them)");
  size_t at = kMagic.size();
  const auto need = [&](size_t n) {
    if (n > b.size() - at) fail("the checkpoint is truncated");
  };
  const auto get32 = [&]() {
    need(4);
    uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    at += 4;
    return v;
  };
  const uint32_t id_size = get32();
  need(id_size);
  const std::string stored = b.substr(at, id_size);
  at += id_size;
  if (stored != identity) {
    // Name the first input that differs, as the user wrote it.
    std::istringstream a(stored), c(identity);
    std::string la, lc;
    while (std::getline(a, la) && std::getline(c, lc))
      if (la != lc) {
        const std::string key = lc.substr(0, lc.find(' '));
        fail(fmt::format("a checkpoint of another render: its {} is '{}', this render's '{}'", key, printable(la.substr(la.find(' ') + 1), 120),
                         printable(lc.substr(lc.find(' ') + 1), 120)));
      }
    fail("a checkpoint of another render");
  }
  const int w = int(get32()), h = int(get32()), spp = int(get32()), passes = int(get32());
  need(1);
  const bool aov = b[at++] != 0;
  if (w <= 0 || h <= 0 || spp < 0 || passes < 0 || spp < passes) fail("the checkpoint's header is corrupt");
  Film film(w, h, aov);
  film.spp = spp, film.passes = passes;
  const size_t bytes = (film.beauty.size() + film.aov.size()) * sizeof(double);
  if (b.size() - at != bytes) fail(fmt::format("the checkpoint holds {} bytes of film, {} expected", b.size() - at, bytes));
  std::memcpy(film.beauty.data(), b.data() + at, film.beauty.size() * sizeof(double));
  if (!film.aov.empty()) std::memcpy(film.aov.data(), b.data() + at + film.beauty.size() * sizeof(double), film.aov.size() * sizeof(double));
  return film;
}

}  // namespace facet
