// facet/scene/load_scene.cpp — see load.h: dispatch by extension, automatic framing.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/math/numeric.h"
#include "facet/scene/load.h"

namespace facet {

void frame_camera(Scene& s) {
  const float inf = std::numeric_limits<float>::infinity();
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  const auto grow = [&](Vec3 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  };
  for (const Instance& in : s.instances)
    for (const Vec3& p : s.meshes[size_t(in.mesh)].positions) grow(in.to_world.point(p));
  for (const Sphere& sp : s.spheres) grow(sp.center - Vec3{sp.radius, sp.radius, sp.radius}), grow(sp.center + Vec3{sp.radius, sp.radius, sp.radius});
  if (!(lo.x <= hi.x)) return;
  const Vec3 c = (lo + hi) * 0.5f;
  const float r = std::max(1e-3f, 0.5f * length(hi - lo));
  s.camera = Camera{};
  s.camera.fov_deg = 40;
  const float d = r / std::sin(0.5f * s.camera.fov_deg * kPi / 180.0f);
  s.camera.look_at = c;
  s.camera.position = c + Vec3{0, 0, d * 1.05f};
}

LoadedScene load_scene(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(fmt::format("{}: no such scene file", path));
  const std::string ext = lower_extension(path);
  LoadedScene out;
  if (ext == ".json") {
    out = load_json_scene(path);
  } else if (ext == ".gltf" || ext == ".glb") {
    out.has_camera = append_gltf(path, Affine::identity(), out.scene, true);
    out.scene.environment.kind = Environment::Kind::sky;
  } else if (ext == ".obj") {
    append_obj(path, Affine::identity(), out.scene);
    out.scene.environment.kind = Environment::Kind::sky;
  } else {
    throw InputError(fmt::format("{}: unknown scene type '{}' (.json, .gltf, .glb or .obj)", path, ext));
  }
  if (out.scene.instances.empty() && out.scene.spheres.empty())
    throw InputError(fmt::format("{}: the scene has no geometry", path));
  if (!out.has_camera) frame_camera(out.scene);
  out.scene.finalize(path);
  return out;
}

}  // namespace facet
