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
  const Vec3 c = (lo + hi) * 0.5f, e = hi - lo;
  // From the front (+z, glTF's front) unless that sees the model nearly edge-on: then from
  // 60° above the front (a model lying in the xz plane) or from +x (one standing in the yz plane),
  // whichever shows the largest projected area of the bounds.
  const float front = e.x * e.y, top = e.x * e.z, side = e.y * e.z;
  Vec3 dir{0, 0, 1};
  if (front < 0.25f * std::max(top, side)) dir = top >= side ? Vec3{0, std::sin(kPi / 3), std::cos(kPi / 3)} : Vec3{1, 0, 0};
  s.camera = Camera{};
  s.camera.fov_deg = 40;
  // The distance at which all eight corners of the bounds fit the view: vertically in the field
  // of view, horizontally for a 4:3 image (wider images have room to spare), with a 10 % margin.
  const Vec3 up{0, 1, 0};
  const Vec3 right = normalize(cross(up, dir)), cam_up = cross(dir, right);
  const float tan_v = std::tan(0.5f * s.camera.fov_deg * kPi / 180.0f), tan_h = tan_v * 4.0f / 3.0f;
  float d = 1e-3f;
  for (int k = 0; k < 8; ++k) {
    const Vec3 p = Vec3{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z} - c;
    const float z = dot(p, dir);  // towards the camera
    d = std::max({d, z + std::abs(dot(p, cam_up)) / tan_v, z + std::abs(dot(p, right)) / tan_h});
  }
  s.camera.look_at = c;
  s.camera.position = c + dir * (d * 1.1f);
}

std::string scene_info(const std::string& name, const LoadedScene& ls) {
  const Scene& s = ls.scene;
  size_t triangles = 0, texels = 0, emissive = 0, unlit = 0, masked = 0, blended = 0, measured = 0;
  for (const Instance& in : s.instances) triangles += s.meshes[size_t(in.mesh)].triangle_count();
  for (const Texture& t : s.textures) texels += size_t(t.width) * size_t(t.height);
  for (const Material& m : s.materials) {
    emissive += m.emissive(), unlit += m.unlit, measured += bool(m.measured) || bool(m.spec.rgl) || bool(m.spec.brdf_file);
    masked += m.alpha_mode == AlphaMode::mask, blended += m.alpha_mode == AlphaMode::blend;
  }
  const Camera& c = s.camera;
  std::string out = fmt::format("scene: {}\n", name);
  // Full precision: scripts (bench/compare_gltf.py) read the camera from here.
  out += fmt::format("camera: {} ({}), position {} {} {}, lookAt {} {} {}, up {} {} {}\n",
                     c.kind == Camera::Kind::orthographic ? fmt::format("orthographic, height {}", c.ortho_height)
                                                          : c.aperture_radius > 0
                                                                ? fmt::format("perspective, fov {}, thin lens radius {} focused at {}", c.fov_deg,
                                                                              c.aperture_radius, c.focus_distance > 0 ? fmt::format("{}", c.focus_distance) : std::string("lookAt"))
                                                                : fmt::format("perspective, fov {}", c.fov_deg),
                     ls.has_camera ? "the file's" : "framed on the bounds", c.position.x, c.position.y, c.position.z, c.look_at.x,
                     c.look_at.y, c.look_at.z, c.up.x, c.up.y, c.up.z);
  out += fmt::format("geometry: {} meshes, {} instances, {} triangles, {} spheres\n", s.meshes.size(), s.instances.size(), triangles,
                     s.spheres.size());
  out += fmt::format("materials: {} ({} emissive, {} unlit, {} alpha mask, {} alpha blend, {} measured)\n", s.materials.size(), emissive,
                     unlit, masked, blended, measured);
  out += fmt::format("textures: {} ({:.3g} Mtexels)\n", s.textures.size(), double(texels) / 1e6);
  const char* env = s.environment.kind == Environment::Kind::map ? "map" : s.environment.kind == Environment::Kind::sky ? "sky" : "uniform";
  out += fmt::format("lights: {} punctual; environment: {}\n", s.lights.size(), env);
  for (const std::string& n : ls.notes) out += n + "\n";
  if (ls.notes.empty()) out += "nothing approximated or ignored\n";
  return out;
}

LoadedScene load_scene(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    // One wording with the other readers (file.h): a folder is not a regular file, a typo is missing.
    if (std::filesystem::exists(path, ec)) throw InputError(fmt::format("{}: not a regular file (a scene file must be one)", path));
    throw InputError(fmt::format("{}: no such scene file", path));
  }
  const std::string ext = lower_extension(path);
  LoadedScene out;
  if (ext == ".json") {
    out = load_json_scene(path);
  } else if (ext == ".gltf" || ext == ".glb") {
    out.has_camera = append_gltf(path, Affine::identity(), out.scene, true, &out.notes);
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
