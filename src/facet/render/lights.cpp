// facet/render/lights.cpp — see lights.h.
#include "facet/render/lights.h"

#include <cmath>
#include <limits>

#include "facet/math/frame.h"
#include "facet/math/numeric.h"
#include "facet/sampling/warp.h"

namespace facet {

Rgb surface_emission(const Scene& scene, const Material& m, const SurfaceUv& uv) {
  if (!m.emissive()) return {};
  if (!m.emission_texture.valid()) return m.emission;
  const auto t = lookup(scene, m.emission_texture, uv);
  return m.emission * Rgb(t[0], t[1], t[2]);
}

namespace {

// KHR_lights_punctual's spot: a smooth ramp in cos between the outer and inner cone, squared,
// for light leaving along dir (unit); 1 for the other lights.
float spot_falloff(const Light& l, Vec3 dir) {
  if (l.kind != Light::Kind::spot) return 1.0f;
  const float cd = dot(normalize(l.direction), dir);
  const float scale = 1.0f / std::max(0.001f, l.cos_inner - l.cos_outer);
  const float a = std::clamp((cd - l.cos_outer) * scale, 0.0f, 1.0f);
  return a * a;
}

// A point of the triangle uniform in area for u (the square-root parameterisation) and the
// radiance it emits (its emission texture at the point's UVs).
Vec3 triangle_point(const Scene& scene, const EmissiveTriangle& t, Vec2 u, Rgb* emitted) {
  const float su = std::sqrt(u.x);
  const float b1 = 1.0f - su, b2 = u.y * su, b0 = 1.0f - b1 - b2;
  *emitted = surface_emission(scene, scene.materials[size_t(t.material)], surface_uv(*t.mesh, t.i0, t.i1, t.i2, b0, b1, b2));
  return t.p0 + t.e1 * b1 + t.e2 * b2;
}

}  // namespace

LightSampler::LightSampler(const Scene& scene, const Accel& accel, bool env_importance) : scene_(scene) {
  scene_radius_ = accel.bounds_radius();
  std::vector<float> power;
  const float disk = kPi * scene_radius_ * scene_radius_;
  if (!scene.environment.black()) {
    has_env_ = true;
    env_ = EnvironmentSampler(scene.environment, env_importance);
    env_slot_ = 0;
    // Power through a disk the size of the scene: π r² · ∫ L dω, with the mean radiance.
    float mean = 0;
    if (scene.environment.kind == Environment::Kind::map) {
      const auto a = scene.environment.map->average();
      mean = luminance(Rgb(a[0], a[1], a[2])) * scene.environment.strength;
    } else {
      const int n = 64;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          mean += luminance(scene.environment.eval(square_to_uniform_sphere({(float(i) + 0.5f) / n, (float(j) + 0.5f) / n})));
      mean /= float(n * n);
    }
    power.push_back(disk * 4.0f * kPi * mean);
  }
  tri_begin_ = int(power.size());
  instance_offset_.assign(scene.instances.size(), -1);
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& in = scene.instances[i];
    const Mesh& mesh = scene.meshes[size_t(in.mesh)];
    const Material& mat = scene.materials[size_t(mesh.material)];
    if (!mat.emissive()) continue;
    float tex_mean = 1;
    if (mat.emission_texture.valid()) {
      const auto a = scene.textures[size_t(mat.emission_texture.index)].average();
      tex_mean = luminance(Rgb(a[0], a[1], a[2]));
    }
    const float radiance = luminance(mat.emission) * tex_mean;
    instance_offset_[i] = int(triangles_.size());
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
      EmissiveTriangle tri;
      tri.p0 = in.to_world.point(mesh.positions[i0]);
      tri.e1 = in.to_world.point(mesh.positions[i1]) - tri.p0;
      tri.e2 = in.to_world.point(mesh.positions[i2]) - tri.p0;
      const Vec3 c = cross(tri.e1, tri.e2);
      tri.area = 0.5f * length(c);
      tri.n = tri.area > 0 ? normalize(c) : Vec3{0, 0, 1};
      tri.mesh = &mesh, tri.i0 = i0, tri.i1 = i1, tri.i2 = i2;
      tri.material = mesh.material;
      triangles_.push_back(tri);
      // Two-sided emitters: π L A per side.
      power.push_back(tri.area > 0 ? 2.0f * kPi * tri.area * radiance : 0.0f);
    }
  }
  punctual_begin_ = int(power.size());
  for (const Light& l : scene.lights) {
    const float I = luminance(l.intensity);
    switch (l.kind) {
      case Light::Kind::point: power.push_back(4.0f * kPi * I); break;
      case Light::Kind::spot: power.push_back(2.0f * kPi * (1.0f - 0.5f * (l.cos_inner + l.cos_outer)) * I); break;
      case Light::Kind::directional: power.push_back(disk * I); break;
    }
  }
  // Powers of infinite lights (environment, directional) scale with the scene's bounding disk, so a
  // large floor would starve the local lights of samples. Each group gets half of the samples when
  // both exist; power decides within a group.
  double infinite = 0, local = 0;
  std::vector<bool> is_infinite(power.size(), false);
  if (env_slot_ >= 0) is_infinite[size_t(env_slot_)] = true;
  for (size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].kind == Light::Kind::directional) is_infinite[size_t(punctual_begin_) + i] = true;
  for (size_t i = 0; i < power.size(); ++i) (is_infinite[i] ? infinite : local) += double(power[i]);
  if (infinite > 0 && local > 0)
    for (size_t i = 0; i < power.size(); ++i) power[i] = float(double(power[i]) * 0.5 / (is_infinite[i] ? infinite : local));
  select_ = Distribution1D(std::move(power));
}

bool LightSampler::sample(Vec3 p, Vec3 n, float u_select, Vec2 u, LightSample* out) const {
  if (select_.empty()) return false;
  const int k = int(select_.sample_discrete(u_select));
  const float sel = select_.probability(size_t(k));
  if (!(sel > 0)) return false;
  out->selection = sel;
  if (k == env_slot_) {
    float pdf = 0;
    out->wi = env_.sample(u, n, &pdf, &out->L);  // the radiance read at the sampled (u, v)
    if (!(pdf > 0)) return false;
    out->pdf = pdf * sel;
    out->distance = std::numeric_limits<float>::infinity();
    out->environment = true;
    return true;
  }
  if (k < punctual_begin_) {
    const EmissiveTriangle& t = triangles_[size_t(k - tri_begin_)];
    Rgb emitted;
    const Vec3 q = triangle_point(scene_, t, u, &emitted);
    const Vec3 d = q - p;
    const float d2 = length_squared(d);
    if (!(d2 > 0)) return false;
    const float dist = std::sqrt(d2);
    out->wi = d / dist;
    const float cos_l = std::abs(dot(t.n, out->wi));
    if (!(cos_l > 0) || !(t.area > 0)) return false;
    out->distance = dist;
    out->pdf = sel * d2 / (cos_l * t.area);
    out->L = emitted;
    return std::isfinite(out->pdf);
  }
  const Light& l = scene_.lights[size_t(k - punctual_begin_)];
  out->pdf = 0;
  if (l.kind == Light::Kind::directional) {
    out->wi = -normalize(l.direction);
    out->distance = std::numeric_limits<float>::infinity();
    out->L = l.intensity / sel;
    return true;
  }
  const Vec3 d = l.position - p;
  const float d2 = length_squared(d);
  if (!(d2 > 0)) return false;
  out->distance = std::sqrt(d2);
  out->wi = d / out->distance;
  const float falloff = spot_falloff(l, -out->wi);
  if (!(falloff > 0)) return false;
  out->L = l.intensity * (falloff / (d2 * sel));
  return true;
}

float LightPoint::falloff(Vec3 dir) const { return light ? spot_falloff(*light, dir) : 1.0f; }

bool LightSampler::sample_point(float u_select, Vec2 u, LightPoint* out) const {
  if (select_.empty()) return false;
  const int k = int(select_.sample_discrete(u_select));
  const float sel = select_.probability(size_t(k));
  if (!(sel > 0)) return false;
  *out = {};
  if (k == env_slot_) {
    out->kind = LightPoint::Kind::environment;
    return true;
  }
  if (k < punctual_begin_) {
    const EmissiveTriangle& t = triangles_[size_t(k - tri_begin_)];
    if (!(t.area > 0)) return false;
    Rgb Le;
    out->kind = LightPoint::Kind::triangle;
    out->position = triangle_point(scene_, t, u, &Le);
    out->normal = t.n;
    out->emission = Le * (t.area / sel);
    out->pdf_area = sel / t.area;
    return true;
  }
  const Light& l = scene_.lights[size_t(k - punctual_begin_)];
  out->light = &l;
  out->emission = l.intensity / sel;
  if (l.kind == Light::Kind::directional) {
    out->kind = LightPoint::Kind::directional;
    out->towards = -normalize(l.direction);
  } else {
    out->kind = l.kind == Light::Kind::spot ? LightPoint::Kind::spot : LightPoint::Kind::point;
    out->position = l.position;
  }
  return true;
}

float LightSampler::pdf_environment(Vec3 dir, Vec3 n) const {
  if (!has_env_) return 0;
  return select_.probability(size_t(env_slot_)) * env_.pdf(dir, n);
}

float LightSampler::pdf_environment(Vec3 dir, Vec3 n, Rgb* radiance) const {
  if (!has_env_) {
    *radiance = scene_.environment.eval(dir);
    return 0;
  }
  return select_.probability(size_t(env_slot_)) * env_.pdf_and_radiance(dir, n, radiance);
}

float LightSampler::pdf_triangle_area(int k) const {
  const EmissiveTriangle& t = triangles_[size_t(k)];
  return t.area > 0 ? select_.probability(size_t(tri_begin_ + k)) / t.area : 0.0f;
}

float LightSampler::pdf_triangle(int k, Vec3 p, Vec3 q, Vec3 n_q) const {
  const EmissiveTriangle& t = triangles_[size_t(k)];
  const Vec3 d = q - p;
  const float d2 = length_squared(d);
  const float cos_l = std::abs(dot(n_q, d)) / std::sqrt(d2);
  if (!(cos_l > 0) || !(t.area > 0)) return 0;
  return select_.probability(size_t(tri_begin_ + k)) * d2 / (cos_l * t.area);
}

}  // namespace facet
