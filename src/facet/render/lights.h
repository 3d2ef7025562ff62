// facet/render/lights.h — the lights that next-event estimation samples, and their densities for
// multiple importance sampling.
//
//   EnvironmentSampler   (environment_sampler.h) directions from the environment
//   EmissiveTriangle     one world-space triangle of an emissive mesh (an area light)
//   LightSampler         picks one light in proportion to an estimate of its power (pbrt's power
//                        light sampler), then a point or direction on it
//     sample(p, n, u)    a LightSample seen from p with shading normal n: direction, distance,
//                        incident radiance (for a delta light I/d² or E, divided by its
//                        selection probability), density in solid angle (0 for delta lights)
//     sample_point(u)    the light point itself (LightPoint), for connections through glass
//     pdf_environment(ω, n), pdf_triangle(k, p, q, n_q)   the densities sample() would have had
//   surface_emission(scene, material, uv)   emitted radiance of a material at a point
#pragma once

#include <vector>

#include "facet/render/accel.h"
#include "facet/render/environment_sampler.h"
#include "facet/sampling/distribution.h"
#include "facet/scene/scene.h"

namespace facet {

struct EmissiveTriangle {
  Vec3 p0, e1, e2;      // p0 and the two edges, world space
  Vec3 n;               // unit normal
  float area = 0;
  uint32_t i0 = 0, i1 = 0, i2 = 0;  // its vertices in its mesh (for the emission texture's UVs)
  const Mesh* mesh = nullptr;
  int material = 0;
};

struct LightSample {
  Vec3 wi;               // unit, towards the light
  float distance = 0;    // to the light point; infinity for the environment and directional lights
  Rgb L;                 // radiance arriving along −wi (delta lights: I/d², or E)
  float pdf = 0;         // solid-angle density, selection included; 0 for a delta light
  float selection = 0;   // the probability of the chosen light
  bool environment = false;  // the environment was chosen
  bool delta() const { return pdf == 0; }
};

Rgb surface_emission(const Scene& scene, const Material& m, const SurfaceUv& uv);

// A point (or a direction) on one light, for connections that do not go straight to it (the
// caustic paths of mnee.h): what sample() draws, before it is seen from anywhere.
struct LightPoint {
  enum class Kind { environment, triangle, point, spot, directional } kind = Kind::environment;
  Vec3 position;           // triangle, point, spot
  Vec3 normal;             // triangle: unit (the emitter is two-sided)
  Vec3 towards;            // directional: unit, towards the light
  // triangle: radiance / pdf_A (area / selection); point, spot: intensity (W/sr) / selection;
  // directional: irradiance / selection. Environment: nothing (not drawn as a point).
  Rgb emission;
  float pdf_area = 0;      // triangle: selection / area, the density of the point
  const Light* light = nullptr;  // point, spot, directional
  // The spot's cone falloff for light leaving towards `dir` (unit); 1 for the others.
  float falloff(Vec3 dir) const;
};

class LightSampler {
 public:
  LightSampler(const Scene& scene, const Accel& accel, bool env_importance);
  bool empty() const { return select_.empty(); }  // no light, or none with power
  // Point p sees the light; u in [0, 1)³ (select, then two for the point). False: no sample.
  bool sample(Vec3 p, Vec3 n, float u_select, Vec2 u, LightSample* out) const;
  // The same choice of light from u_select and the same point for u as sample(): false where
  // the light has no power.
  bool sample_point(float u_select, Vec2 u, LightPoint* out) const;
  float pdf_environment(Vec3 dir, Vec3 n) const;
  // The same, and the environment's radiance from dir, with one (u, v) for both.
  float pdf_environment(Vec3 dir, Vec3 n, Rgb* radiance) const;
  float pdf_triangle(int k, Vec3 p, Vec3 q, Vec3 n_q) const;
  // Area-light k's density per unit area of its points, selection included.
  float pdf_triangle_area(int k) const;
  // The area-light index of a mesh triangle, or −1 if it is not sampled as a light.
  int triangle_light(int instance, int prim) const {
    if (instance < 0 || instance_offset_[size_t(instance)] < 0) return -1;
    return instance_offset_[size_t(instance)] + prim;
  }
  const EnvironmentSampler& environment() const { return env_; }
  size_t triangle_count() const { return triangles_.size(); }

 private:
  const Scene& scene_;
  EnvironmentSampler env_;
  bool has_env_ = false;
  std::vector<EmissiveTriangle> triangles_;
  std::vector<int> instance_offset_;  // first triangle light of each instance, −1 if none
  // Light order in the selection distribution: [environment], triangles, punctual lights.
  Distribution1D select_;
  int env_slot_ = -1, tri_begin_ = 0, punctual_begin_ = 0;
  float scene_radius_ = 1;
};

}  // namespace facet
