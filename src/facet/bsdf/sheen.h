// facet/bsdf/sheen.h — KHR_materials_sheen's sheen lobe for glTF materials: the "Charlie"
// distribution of fibres (Estevez & Kulla 2017) with its exact Smith masking, layered over the
// rest of the BRDF by albedo scaling. Disney's own sheen (a Schlick-weighted diffuse-side term)
// stays for Disney materials; this one is glTF's.
//
//   D_charlie(sin2_h, α)          (2 + 1/α) sin^(1/α)θh / (2π); ∫ D cosθh dω = 1
//   charlie_alpha(roughness)      α = max(roughness, kCharlieRoughnessMin)²: the spec's
//                                 sheenRoughness is perceptual (the KHR sample viewer squares it)
//   charlie_projected_area(μ, α)  P(μ) = ∫ ⟨w·m⟩ D(m) dm = μ (1 + Λ(μ)), exact (a 1D integral in
//                                 θm; the φm integral in closed form): the tables' source
//   CharlieSheen                  one material's layer: colour, α, and P(μ), E(μ) blended from the
//                                 build-time tables (energy_tables.h: kCharlieArea, kCharlieE)
//
// The lobe, with the height-correlated Smith term G2 = 1/(1 + Λo + Λi) written through P:
//   f_sheen = C D(h) G2 / (4 μo μi) = C D(h) / (4 (P(μo) μi + P(μi) μo − μo μi)),
// symmetric in (wo, wi), ≥ 0, finite at grazing angles (P(μ) ≥ μ). Its albedo E(μ) ≤ 1 (a Smith
// microsurface reflects at most what reaches it). The layer (the spec's albedo scaling):
//   f = f_sheen + f_base · min(1 − c E(μo), 1 − c E(μi)),  c = max(C),
// reciprocal; it never gains (albedo ≤ c E(μo) + (1 − c E(μo)) E_base ≤ 1), and it loses what the
// fibres scatter twice — no closed form restores that, so a white sheen layer reads below 1.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

#include "facet/bsdf/energy.h"
#include "facet/math/color.h"
#include "facet/math/vec.h"

namespace facet {

// Below this the fibres' lobe is a sliver at the horizon (1/α = 400) that the tables' quadrature
// would have to chase; the spec's default sheenRoughness 0 renders as this.
inline constexpr float kCharlieRoughnessMin = 0.05f;

inline float charlie_alpha(float roughness) {
  const float r = std::clamp(roughness, kCharlieRoughnessMin, 1.0f);
  return r * r;
}

template <typename T>
T D_charlie(T sin2_h, T alpha) {
  constexpr T kInv2Pi = T(0.15915494309189535);
  return (T(2) + T(1) / alpha) * std::pow(std::max(sin2_h, T(0)), T(0.5) / alpha) * kInv2Pi;
}

// ∫_0^{2π} max(0, b + a cos φ) dφ for a ≥ 0.
inline double clipped_cosine_integral(double a, double b) {
  if (b >= a) return 2 * M_PI * b;
  if (b <= -a) return 0;
  const double phi0 = std::acos(-b / a);
  return 2 * (b * phi0 + a * std::sin(phi0));
}

// P(μ) = ∫ max(0, w·m) D(m) dm by `integrate(f, 0, π/2)` over θm (the generator passes its
// adaptive Simpson rule; the tests their own).
inline double charlie_projected_area(double mu, double alpha,
                                     const std::function<double(const std::function<double(double)>&, double, double)>& integrate) {
  const double sin_o = std::sqrt(std::max(0.0, 1 - mu * mu));
  return integrate([&](double t) {
    const double s = std::sin(t), c = std::cos(t);
    return D_charlie(s * s, alpha) * s * clipped_cosine_integral(sin_o * s, mu * c);
  }, 0.0, 0.5 * M_PI);
}

// The sheen lobe without its colour, from the two directions' P: D / (4 (Po μi + Pi μo − μo μi)).
inline float charlie_lobe(Vec3 wo, Vec3 wi, float alpha, float p_o, float p_i) {
  const Vec3 s = wo + wi;
  const float len2 = dot(s, s);
  if (!(len2 > 0)) return 0.0f;
  const float sin2_h = (s.x * s.x + s.y * s.y) / len2;
  return D_charlie(sin2_h, alpha) / (4.0f * (p_o * wi.z + p_i * wo.z - wo.z * wi.z));
}

class CharlieSheen {
 public:
  CharlieSheen() = default;
  CharlieSheen(Rgb color, float roughness)
      : color_(color), c_max_(std::max({color.r, color.g, color.b})), alpha_(charlie_alpha(roughness)) {
    const float row = energy::roughness_row(std::clamp(roughness, kCharlieRoughnessMin, 1.0f));
    area_ = AlbedoCurve::from_table(energy::kCharlieArea, energy::kCharlieAreaAvg, row);
    albedo_ = AlbedoCurve::from_table(energy::kCharlieE, energy::kCharlieEAvg, row);
  }

  bool active() const { return c_max_ > 0; }
  Rgb color() const { return color_; }
  float alpha() const { return alpha_; }
  // E(μ): the lobe's directional albedo per unit colour.
  float albedo(float mu) const { return albedo_.at(mu); }
  // 1 − c E(μ): what passes to the base, seen from one direction.
  float pass(float mu) const { return std::max(0.0f, 1.0f - c_max_ * albedo_.at(mu)); }
  // The base's scale for a pair, min(pass(μo), pass(μi)).
  float base_scale(Vec3 wo, Vec3 wi) const { return std::min(pass(wo.z), pass(wi.z)); }
  // f_sheen (both directions above the surface).
  Rgb eval(Vec3 wo, Vec3 wi) const { return color_ * charlie_lobe(wo, wi, alpha_, area_.at(wo.z), area_.at(wi.z)); }
  float projected_area(float mu) const { return area_.at(mu); }

 private:
  Rgb color_{0.0f};
  float c_max_ = 0, alpha_ = 1;
  AlbedoCurve area_, albedo_;
};

}  // namespace facet
