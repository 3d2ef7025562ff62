// facet/bsdf/material.h — the eleven Disney 2012 material parameters (Burley 2012, §5.1), and
// the parameter table the CSV reader, `facet verify` and later the scene loaders share.
//
//   DisneyMaterial                  the parameters, with the Disney defaults; base_color linear
//   kDisneyDefaultBaseColor         the BRDF Explorer default (.82, .67, .16), linearised by x^2.2
//   disney_luminance(c)             0.3 R + 0.6 G + 0.1 B: the notes' luminance for tints
//   MaterialParam, param_name, param_from_name, get_param, set_param
//   validate_material(m)            "" when every parameter is finite and in [0, 1], else a
//                                   one-line message naming the parameter
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "facet/math/color.h"
#include "facet/math/vec.h"

namespace facet {

// 0.82^2.2, 0.67^2.2, 0.16^2.2 (tests/bsdf/material_test.cpp recomputes them).
inline constexpr Rgb kDisneyDefaultBaseColor{0.646234999f, 0.41434735f, 0.017744508f};

struct DisneyMaterial {
  Rgb base_color = kDisneyDefaultBaseColor;  // linear RGB
  float metallic = 0.0f;
  float subsurface = 0.0f;
  float specular = 0.5f;
  float roughness = 0.5f;  // perceptual roughness; alpha = roughness² (alpha_from_roughness)
  float specular_tint = 0.0f;
  float anisotropic = 0.0f;
  float sheen = 0.0f;
  float sheen_tint = 0.5f;
  float clearcoat = 0.0f;
  float clearcoat_gloss = 1.0f;
  // Transmission (Burley 2015; `principled` only, transmissive.h). Not among the MaterialParams:
  // the CSV contract and the fits are about the opaque BRDF.
  float spec_trans = 0.0f;  // weight of the rough dielectric against the opaque base
  float diff_trans = 0.0f;  // thin sheets: Lambertian transmission in place of diffuse
  float ior = 1.5f;         // [1, 3]; the dielectric's index (its F0 replaces `specular`'s there)
  bool thin = false;        // thin-walled: transmission without refraction or volume
  // KHR_materials_sheen (glTF materials; sheen.h): the fibre layer's colour (linear; 0: no layer)
  // and perceptual roughness, albedo-scaled over everything above. Not among the MaterialParams:
  // Disney's own sheen is `sheen` / `sheen_tint`.
  Rgb khr_sheen_color{0.0f};
  float khr_sheen_roughness = 0.0f;
  // The clearcoat's own normal in the shading frame (+z: the base's), from a coat normal map
  // (glTF clearcoatNormalTexture). Per shading point, not a parameter of the CSV contract or the
  // fits; unit, z > 0.
  Vec3 coat_normal{0.0f, 0.0f, 1.0f};
};

inline float disney_luminance(Rgb c) { return 0.3f * c.r + 0.6f * c.g + 0.1f * c.b; }

// Every scalar parameter, base colour as three channels. Names are the CSV column names.
enum class MaterialParam {
  base_color_r, base_color_g, base_color_b, metallic, subsurface, specular, roughness,
  specular_tint, anisotropic, sheen, sheen_tint, clearcoat, clearcoat_gloss,
};
inline constexpr int kMaterialParamCount = 13;

std::string_view param_name(MaterialParam p);
std::optional<MaterialParam> param_from_name(std::string_view name);
float get_param(const DisneyMaterial& m, MaterialParam p);
void set_param(DisneyMaterial& m, MaterialParam p, float value);
std::array<MaterialParam, kMaterialParamCount> all_params();

std::string validate_material(const DisneyMaterial& m);

}  // namespace facet
