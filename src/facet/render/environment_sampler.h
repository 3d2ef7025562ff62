// facet/render/environment_sampler.h — directions from the environment, for next-event estimation
// and multiple importance sampling; without Embree, so that the explorer's WebAssembly build
// (web/) lights its sphere with the renderer's own sampler.
//
//   EnvironmentSampler   a 2D piecewise-constant distribution over the equirectangular (u, v) of
//                        luminance × sin θ (the Jacobian of the map), pdf_ω = p(u, v) / (2π² sin θ);
//                        a uniform-colour environment is sampled by the cosine about the shading
//                        normal n (its radiance is the same everywhere, so the cosine is the whole
//                        integrand's shape for diffuse reflection and no sample is wasted below the
//                        horizon); or, for tests, uniform on the sphere
#pragma once

#include "facet/sampling/distribution.h"
#include "facet/scene/scene.h"

namespace facet {

class EnvironmentSampler {
 public:
  EnvironmentSampler() = default;
  // `importance` false: uniform directions (for tests and comparisons).
  EnvironmentSampler(const Environment& env, bool importance);
  // n: the shading normal, used by the cosine sampling of a uniform-colour environment.
  // `radiance`, when given, receives the environment's radiance from the sampled direction, read
  // at the sampled (u, v) (one map lookup, no atan2/acos round trip).
  Vec3 sample(Vec2 u, Vec3 n, float* pdf, Rgb* radiance = nullptr) const;
  float pdf(Vec3 dir, Vec3 n) const;
  // pdf(dir, n) and the radiance from dir with one (u, v) computed for both (a BSDF ray's miss).
  float pdf_and_radiance(Vec3 dir, Vec3 n, Rgb* radiance) const;
  bool uniform() const { return uniform_; }
  bool cosine() const { return cosine_; }

 private:
  // The tabulated distribution's density of dir, whose (u, v) is uv (p(u, v) / (2π² sin θ)).
  float tabulated_pdf(Vec3 dir, Vec2 uv) const;
  const Environment* env_ = nullptr;
  bool uniform_ = true;
  bool cosine_ = false;
  Distribution2D dist_;
};

}  // namespace facet
