// facet/bsdf/material.cpp — see material.h.
#include "facet/bsdf/material.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

namespace facet {

namespace {

constexpr std::array<std::string_view, kMaterialParamCount> kNames = {
    "baseColor_r", "baseColor_g", "baseColor_b", "metallic",  "subsurface",
    "specular",    "roughness",   "specularTint", "anisotropic", "sheen",
    "sheenTint",   "clearcoat",   "clearcoatGloss",
};

float* param_ptr(DisneyMaterial& m, MaterialParam p) {
  switch (p) {
    case MaterialParam::base_color_r: return &m.base_color.r;
    case MaterialParam::base_color_g: return &m.base_color.g;
    case MaterialParam::base_color_b: return &m.base_color.b;
    case MaterialParam::metallic: return &m.metallic;
    case MaterialParam::subsurface: return &m.subsurface;
    case MaterialParam::specular: return &m.specular;
    case MaterialParam::roughness: return &m.roughness;
    case MaterialParam::specular_tint: return &m.specular_tint;
    case MaterialParam::anisotropic: return &m.anisotropic;
    case MaterialParam::sheen: return &m.sheen;
    case MaterialParam::sheen_tint: return &m.sheen_tint;
    case MaterialParam::clearcoat: return &m.clearcoat;
    case MaterialParam::clearcoat_gloss: return &m.clearcoat_gloss;
  }
  return nullptr;
}

}  // namespace

std::string_view param_name(MaterialParam p) { return kNames[static_cast<size_t>(p)]; }

std::optional<MaterialParam> param_from_name(std::string_view name) {
  for (size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == name) return static_cast<MaterialParam>(i);
  return std::nullopt;
}

float get_param(const DisneyMaterial& m, MaterialParam p) {
  return *param_ptr(const_cast<DisneyMaterial&>(m), p);
}

void set_param(DisneyMaterial& m, MaterialParam p, float value) { *param_ptr(m, p) = value; }

std::array<MaterialParam, kMaterialParamCount> all_params() {
  std::array<MaterialParam, kMaterialParamCount> out{};
  for (int i = 0; i < kMaterialParamCount; ++i) out[i] = static_cast<MaterialParam>(i);
  return out;
}

std::string validate_material(const DisneyMaterial& m) {
  for (MaterialParam p : all_params()) {
    const float v = get_param(m, p);
    if (!std::isfinite(v)) return fmt::format("{} is {} (must be a finite number)", param_name(p), v);
    if (v < 0.0f || v > 1.0f) return fmt::format("{} = {} is out of range [0, 1]", param_name(p), v);
  }
  for (const auto& [name, v] : {std::pair{"specTrans", m.spec_trans}, std::pair{"diffTrans", m.diff_trans}}) {
    if (!std::isfinite(v)) return fmt::format("{} is {} (must be a finite number)", name, v);
    if (v < 0.0f || v > 1.0f) return fmt::format("{} = {} is out of range [0, 1]", name, v);
  }
  for (const auto& [name, v] : {std::pair{"khrSheenColor red", m.khr_sheen_color.r}, std::pair{"khrSheenColor green", m.khr_sheen_color.g},
                                std::pair{"khrSheenColor blue", m.khr_sheen_color.b}, std::pair{"khrSheenRoughness", m.khr_sheen_roughness}}) {
    if (!std::isfinite(v)) return fmt::format("{} is {} (must be a finite number)", name, v);
    if (v < 0.0f || v > 1.0f) return fmt::format("{} = {} is out of range [0, 1]", name, v);
  }
  if (!(m.ior >= 1.0f && m.ior <= 3.0f)) return fmt::format("ior = {} is out of range [1, 3]", m.ior);
  const Vec3 nc = m.coat_normal;
  if (!is_finite(nc) || !(nc.z > 0) || std::abs(length_squared(nc) - 1.0f) > 1e-3f)
    return fmt::format("coat normal ({}, {}, {}) is not a unit vector above the surface", nc.x, nc.y, nc.z);
  return {};
}

}  // namespace facet
