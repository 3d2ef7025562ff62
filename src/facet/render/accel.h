// facet/render/accel.h — ray intersection with Embree 3, the only place facet talks to Embree.
// Every mesh is its own Embree scene, placed in the top-level scene by one instance per
// Scene::instances entry (so repeated meshes share their BVH); all spheres are one sphere-point
// geometry at the top level.
//
//   Accel(scene)                    builds the BVHs
//   intersect(ray, tmin)            the nearest Hit, with its surface attributes in world space
//   occluded(origin, dir, tmin, tmax)
//   bounds_radius()                 the radius of a sphere around everything (infinite lights' power)
#pragma once

#include <memory>

#include "facet/scene/scene.h"

namespace facet {

struct Hit {
  float t = -1;
  Vec3 p;             // position
  Vec3 ng;            // unit geometric normal (the triangle's winding; outward for spheres)
  Vec3 ns;            // unit interpolated shading normal (= ng without vertex normals)
  Vec3 tangent;       // unit, in the surface; bitangent = cross(ns, tangent) · tangent_sign
  float tangent_sign = 1;
  SurfaceUv uv;       // TEXCOORD_0, TEXCOORD_1
  std::array<float, 4> color{1, 1, 1, 1};  // COLOR_0 (linear RGBA); white without
  int material = -1;
  int instance = -1;  // −1: a sphere
  int prim = -1;      // triangle or sphere index
  bool valid() const { return t >= 0; }
};

class Accel {
 public:
  explicit Accel(const Scene& scene);
  ~Accel();
  Accel(const Accel&) = delete;
  Accel& operator=(const Accel&) = delete;

  Hit intersect(const Ray& ray, float tmin) const;
  bool occluded(Vec3 origin, Vec3 dir, float tmin, float tmax) const;
  float bounds_radius() const { return radius_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  float radius_ = 1;
};

}  // namespace facet
