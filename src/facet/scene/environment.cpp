// facet/scene/environment.cpp — Environment (see scene.h): radiance from directions, and the
// equirectangular map's parameterisation. Apart from scene.cpp, which reads files of every image
// format, so that the WebAssembly explorer (web/) shares it.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/math/numeric.h"
#include "facet/scene/scene.h"

namespace facet {

Vec2 Environment::to_uv(Vec3 d) const {
  float u = 0.5f + std::atan2(d.x, -d.z) * (0.5f * kInvPi) - rotation_deg / 360.0f;
  u -= std::floor(u);
  const float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) * kInvPi;
  return {u, v};
}

Vec3 Environment::from_uv(Vec2 uv) const {
  const float phi = (uv.x + rotation_deg / 360.0f - 0.5f) * 2.0f * kPi, theta = uv.y * kPi;
  const float s = std::sin(theta);
  return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

// A smooth sky: horizon colour blending to the zenith colour with √(elevation), a darker ground
// below the horizon, continuous everywhere so that light sampling has low variance.
Rgb Environment::eval(Vec3 d) const {
  switch (kind) {
    case Kind::uniform:
      return color * strength;
    case Kind::sky:
      if (d.y >= 0) return mix(horizon, zenith, std::sqrt(d.y)) * strength;
      return mix(horizon, ground, std::min(1.0f, -8.0f * d.y)) * strength;
    case Kind::map:
    default:
      return eval_uv(to_uv(d));
  }
}

Rgb Environment::eval_uv(Vec2 uv) const {
  if (kind != Kind::map) return eval(from_uv(uv));
  const auto t = map->lookup(uv);
  return Rgb(std::max(0.0f, t[0]), std::max(0.0f, t[1]), std::max(0.0f, t[2])) * strength;
}

Environment environment_from_map(Texture texture, const std::string& path, float rotation_deg, float strength) {
  Environment env;
  env.kind = Environment::Kind::map;
  auto map = std::make_shared<Texture>(std::move(texture));
  if (map->width != 2 * map->height)
    throw InputError(fmt::format("{}: an equirectangular map is 2:1; this one is {} x {}", path, map->width, map->height));
  map->wrap_t = Wrap::clamp_to_edge;
  env.map = std::move(map);
  env.map_path = path;
  env.rotation_deg = rotation_deg;
  env.strength = strength;
  return env;
}

bool Environment::black() const {
  if (!(strength > 0)) return true;
  if (kind == Kind::uniform) return !(max_component(color) > 0);
  if (kind == Kind::sky) return !(max_component(zenith) > 0 || max_component(horizon) > 0 || max_component(ground) > 0);
  const auto a = map->average();
  return !(std::max({a[0], a[1], a[2]}) > 0);
}

}  // namespace facet
