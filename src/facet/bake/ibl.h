// facet/bake/ibl.h — image-based lighting for real-time engines, from facet's own BRDF: the
// split-sum approximation (Karis 2013) of the `principled` specular lobe, with the Kulla–Conty
// multiple-scattering energy that `principled` restores (docs/bake.md).
//
//   Cubemap                     six square faces of linear RGB, OpenGL's face order and texel
//                               orientation (+X, −X, +Y, −Y, +Z, −Z; row 0 is t = 0), sampled by a
//                               world direction in facet's frame (y up)
//     direction(face, x, y)     the unit direction through a texel's centre
//     lookup(dir)               bilinear, continuing across face edges (seamless, as GL ES 3)
//   cubemap_from_environment    the environment resampled (2 × 2 samples per texel, its bilinear
//                               lookup)
//   MipCubemap                  a cubemap and its 2 × 2 box mips, sampled trilinearly by level
//   prefilter_ggx(src, r, ...)  one level of prefiltered radiance for roughness r: GGX importance
//                               sampling about n = v = r with each sample read at the source mip
//                               whose texel matches the sample's solid angle (Křivánek & Colbert
//                               2008) — what keeps a small bright sun from leaving fireflies
//   ShIrradiance                9 real spherical-harmonic coefficients of the radiance (l ≤ 2),
//                               and the irradiance they give (Ramamoorthi & Hanrahan 2001)
//   irradiance_cubemap          E(n) by direct cosine convolution of a downsampled map
//   DfgTable                    the split-sum table over (cosθv, roughness): A = E − E_S (the scale
//                               of F0), B = E_S (its bias), E_avg(r) (Kulla–Conty's average), and
//                               disney2012's Burley diffuse albedo
//   shade_split_sum(...)        a principled material shaded from those assets: the formula of
//                               shaders/facet_ibl.glsl, on the CPU (for `facet bake --check`)
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "facet/bsdf/material.h"
#include "facet/math/color.h"
#include "facet/math/vec.h"
#include "facet/scene/scene.h"

namespace facet {

struct Cubemap {
  int size = 0;
  std::array<std::vector<Rgb>, 6> faces;

  Cubemap() = default;
  explicit Cubemap(int n) : size(n) {
    for (auto& f : faces) f.assign(size_t(n) * n, Rgb(0.0f));
  }
  Rgb& at(int face, int x, int y) { return faces[face][size_t(y) * size + x]; }
  const Rgb& at(int face, int x, int y) const { return faces[face][size_t(y) * size + x]; }
  // The direction through face coordinates (u, v) ∈ [−1, 1]² (u = 2s − 1, v = 2t − 1).
  static Vec3 direction_uv(int face, float u, float v);
  Vec3 direction(int face, int x, int y) const {
    return direction_uv(face, (2.0f * (float(x) + 0.5f)) / float(size) - 1.0f, (2.0f * (float(y) + 0.5f)) / float(size) - 1.0f);
  }
  // The face a direction falls on and its (s, t) ∈ [0, 1]² (OpenGL's selection rule).
  static int face_of(Vec3 d, float* s, float* t);
  Rgb lookup(Vec3 dir) const;                // bilinear, seamless across faces
  Rgb texel(int face, int x, int y) const;  // one step past an edge continues on the next face
};

// The solid angle of texel (x, y) of an n × n face (exact: the area of its projection).
double texel_solid_angle(int n, int x, int y);

Cubemap cubemap_from_environment(const Environment& env, int size, int threads);

struct MipCubemap {
  std::vector<Cubemap> levels;  // levels[0] the finest, each half the previous, down to 1 × 1
  explicit MipCubemap(Cubemap base);
  Rgb lookup(Vec3 dir, float level) const;
};

// `done` is advanced by one per face row (for a progress meter).
// `mip_filtering` false reads every sample at the matching level (for measuring what the
// filtering buys: bench/bake_accuracy).
Cubemap prefilter_ggx(const MipCubemap& src, int size, float roughness, int samples, int threads,
                      std::atomic<int64_t>* done = nullptr, bool mip_filtering = true);
// The exact prefiltered value at n: Σ over the map's texels of L (n·l) D(h)/4 ΔΩ / Σ (n·l) D(h)/4 ΔΩ,
// h = normalize(n + l) — what prefilter_ggx estimates (slow: for tests and benchmarks).
Rgb prefilter_reference(const Environment& env, Vec3 n, float roughness);

struct ShIrradiance {
  std::array<Rgb, 9> coeffs{};  // L_lm, order (0,0), (1,−1), (1,0), (1,1), (2,−2), (2,−1), (2,0), (2,1), (2,2)
  static std::array<float, 9> basis(Vec3 n);        // Y_lm(n)
  static constexpr std::array<float, 3> kBand = {3.14159265f, 2.09439510f, 0.785398163f};  // Â_l
  Rgb irradiance(Vec3 n) const;                     // Σ Â_l L_lm Y_lm(n)
};
// Projects the environment's map (or its analytic radiance) texel by texel, weighted by solid angle.
ShIrradiance project_sh(const Environment& env, int width, int height);

Cubemap irradiance_cubemap(const Environment& env, int size, int threads);

struct DfgTable {
  int size = 0;             // size × size, texel (i, j): cosθv = (i + ½)/size, roughness = (j + ½)/size
  std::vector<float> rgba;  // A, B, E_avg, Burley diffuse albedo per texel, row j = roughness
  static DfgTable compute(int size, int threads);
  std::array<float, 4> lookup(float cos_v, float roughness) const;  // bilinear, clamped
};

struct IblAssets {
  std::vector<Cubemap> specular;  // prefiltered, one level per roughness
  std::vector<float> level_roughness;
  Cubemap irradiance;
  ShIrradiance sh;
  DfgTable dfg;
};

// Roughness of level l of n: l/(n − 1), so that level = roughness·(n − 1) (docs/bake.md).
inline float level_roughness(int level, int levels) { return levels > 1 ? float(level) / float(levels - 1) : 0.0f; }

struct SplitSumOptions {
  bool multiple_scattering = true;  // the Kulla–Conty energy term (off: plain split sum)
  bool sh_irradiance = true;        // SH (as the shader does) or the irradiance map
};

// Where the prefiltered map is read: the mirror direction bent towards n as the lobe widens
// (Lagarde & de Rousiers 2014, "Moving Frostbite to PBR", §4.9.3): a rough lobe's f·cos peaks
// nearer the normal than the mirror direction, which the n = v = r prefilter cannot know.
Vec3 specular_direction(Vec3 n, Vec3 v, float roughness);

// Outgoing radiance towards v at a surface with normal n (both unit, world space) — the formula
// of shaders/facet_ibl.glsl. Covers baseColor, metallic, roughness, specular, specularTint.
Rgb shade_split_sum(const IblAssets& ibl, const DisneyMaterial& m, Vec3 n, Vec3 v, const SplitSumOptions& o = {});

}  // namespace facet
