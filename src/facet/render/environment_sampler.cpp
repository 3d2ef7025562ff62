// facet/render/environment_sampler.cpp — see environment_sampler.h.
#include "facet/render/environment_sampler.h"

#include <algorithm>
#include <cmath>

#include "facet/math/frame.h"
#include "facet/math/numeric.h"
#include "facet/sampling/warp.h"

namespace facet {

EnvironmentSampler::EnvironmentSampler(const Environment& env, bool importance) : env_(&env) {
  cosine_ = importance && env.kind == Environment::Kind::uniform;
  uniform_ = !importance || env.kind == Environment::Kind::uniform;
  if (uniform_) return;
  // The map's own resolution; the procedural sky is tabulated at 256 × 128, enough for a
  // function that varies this slowly.
  const int nx = env.kind == Environment::Kind::map ? env.map->width : 256;
  const int ny = env.kind == Environment::Kind::map ? env.map->height : 128;
  std::vector<float> lum(size_t(nx) * size_t(ny));
  for (int y = 0; y < ny; ++y) {
    const float v = (float(y) + 0.5f) / float(ny);
    for (int x = 0; x < nx; ++x) {
      Rgb L;
      if (env.kind == Environment::Kind::map) {
        const auto t = env.map->texel(x, y);
        L = Rgb(std::max(0.0f, t[0]), std::max(0.0f, t[1]), std::max(0.0f, t[2]));
      } else {
        L = env.eval(env.from_uv({(float(x) + 0.5f) / float(nx), v}));
      }
      lum[size_t(y) * size_t(nx) + size_t(x)] = luminance(L);
    }
  }
  // The map is looked up bilinearly, so over texel (x, y) radiance is not the texel's value: its
  // mean over the cell is the [1 6 1]/8 ⊗ [1 6 1]/8 filter of the texels (u wraps, v clamps).
  // Sampling by that mean keeps the estimator's weights bounded next to bright, small sources.
  const auto L = [&](int x, int y) { return lum[size_t(std::clamp(y, 0, ny - 1)) * size_t(nx) + size_t((x + nx) % nx)]; };
  std::vector<float> w(size_t(nx) * size_t(ny));
  for (int y = 0; y < ny; ++y) {
    const float sin_theta = std::sin(kPi * (float(y) + 0.5f) / float(ny));
    for (int x = 0; x < nx; ++x) {
      float m = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) m += (dx == 0 ? 6.0f : 1.0f) * (dy == 0 ? 6.0f : 1.0f) * L(x + dx, y + dy);
      w[size_t(y) * size_t(nx) + size_t(x)] = m / 64.0f * sin_theta;
    }
  }
  dist_ = Distribution2D(w, nx, ny);
  if (dist_.empty()) uniform_ = true;
}

// For a map, the distribution's cells are the map's texels, in the map's (u, v) — the rotation is
// applied by to_uv / from_uv.
Vec3 EnvironmentSampler::sample(Vec2 u, Vec3 n, float* pdf, Rgb* radiance) const {
  if (cosine_) {
    const Vec3 local = square_to_cosine_hemisphere(u);
    *pdf = local.z * kInvPi;
    const Vec3 d = Frame::from_normal(n).to_world(local);
    if (radiance) *radiance = env_->eval(d);
    return d;
  }
  if (uniform_) {
    *pdf = 0.25f * kInvPi;
    const Vec3 d = square_to_uniform_sphere(u);
    if (radiance) *radiance = env_->eval(d);
    return d;
  }
  float p_uv = 0;
  const Vec2 uv = dist_.sample(u, &p_uv);
  const float theta = uv.y * kPi;
  const float s = std::sin(theta);
  if (!(s > 0) || !(p_uv > 0)) {
    *pdf = 0;
    return {0, 1, 0};
  }
  *pdf = p_uv / (2.0f * kPi * kPi * s);
  if (radiance) *radiance = env_->eval_uv(uv);
  return env_->from_uv(uv);
}

float EnvironmentSampler::tabulated_pdf(Vec3 dir, Vec2 uv) const {
  const float s = std::sqrt(std::max(0.0f, 1.0f - dir.y * dir.y));
  if (!(s > 0)) return 0;
  return dist_.density(uv) / (2.0f * kPi * kPi * s);
}

float EnvironmentSampler::pdf(Vec3 dir, Vec3 n) const {
  if (cosine_) return std::max(0.0f, dot(dir, n)) * kInvPi;
  if (uniform_) return 0.25f * kInvPi;
  return tabulated_pdf(dir, env_->to_uv(dir));
}

float EnvironmentSampler::pdf_and_radiance(Vec3 dir, Vec3 n, Rgb* radiance) const {
  if (cosine_ || uniform_ || env_->kind != Environment::Kind::map) {
    *radiance = env_->eval(dir);
    return pdf(dir, n);
  }
  const Vec2 uv = env_->to_uv(dir);
  *radiance = env_->eval_uv(uv);
  return tabulated_pdf(dir, uv);
}

}  // namespace facet
