// facet/bake/ibl.cpp — the real-time IBL assets from facet's own BRDF functions (ibl.h).
#include "facet/bake/ibl.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "facet/bsdf/conversions.h"
#include "facet/bsdf/disney.h"
#include "facet/bsdf/energy.h"
#include "facet/bsdf/fresnel.h"
#include "facet/bsdf/gtr.h"
#include "facet/bsdf/smith.h"
#include "facet/bsdf/vndf.h"
#include "facet/math/frame.h"
#include "facet/math/numeric.h"
#include "facet/math/quadrature.h"
#include "facet/parallel.h"
#include "facet/sampling/sobol.h"
#include "facet/sampling/warp.h"

namespace facet {

// ---- the cube ----------------------------------------------------------------------------------
// OpenGL's table (the GL spec, "Cube Map Texture Selection"): for the major axis ma, the face's
// (sc, tc), and s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2. direction_uv is its inverse.

Vec3 Cubemap::direction_uv(int face, float u, float v) {
  Vec3 d;
  switch (face) {
    case 0: d = {1.0f, -v, -u}; break;
    case 1: d = {-1.0f, -v, u}; break;
    case 2: d = {u, 1.0f, v}; break;
    case 3: d = {u, -1.0f, -v}; break;
    case 4: d = {u, -v, 1.0f}; break;
    default: d = {-u, -v, -1.0f}; break;
  }
  return normalize(d);
}

int Cubemap::face_of(Vec3 d, float* s, float* t) {
  const float ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  int face;
  float ma, sc, tc;
  if (ax >= ay && ax >= az) {
    face = d.x > 0 ? 0 : 1, ma = ax, sc = d.x > 0 ? -d.z : d.z, tc = -d.y;
  } else if (ay >= az) {
    face = d.y > 0 ? 2 : 3, ma = ay, sc = d.x, tc = d.y > 0 ? d.z : -d.z;
  } else {
    face = d.z > 0 ? 4 : 5, ma = az, sc = d.z > 0 ? d.x : -d.x, tc = -d.y;
  }
  const float inv = ma > 0 ? 1.0f / ma : 0.0f;
  *s = 0.5f * (sc * inv + 1.0f), *t = 0.5f * (tc * inv + 1.0f);
  return face;
}

// A texel of the cube by its integer coordinates on `face`, where one step past an edge continues
// on the neighbouring face: the direction through that virtual texel's centre picks the texel it
// lands on; a corner (past two edges) is the mean of its three neighbours, as the GL ES 3 spec
// suggests for seamless filtering.
Rgb Cubemap::texel(int face, int x, int y) const {
  const bool in_x = x >= 0 && x < size, in_y = y >= 0 && y < size;
  if (in_x && in_y) return at(face, x, y);
  if (!in_x && !in_y) {
    const int cx = std::clamp(x, 0, size - 1), cy = std::clamp(y, 0, size - 1);
    return (texel(face, cx, y) + texel(face, x, cy) + at(face, cx, cy)) / 3.0f;
  }
  const float u = (2.0f * (float(x) + 0.5f)) / float(size) - 1.0f, v = (2.0f * (float(y) + 0.5f)) / float(size) - 1.0f;
  float s, t;
  const int f = face_of(direction_uv(face, u, v), &s, &t);
  return at(f, std::clamp(int(s * float(size)), 0, size - 1), std::clamp(int(t * float(size)), 0, size - 1));
}

// Bilinear, seamless across faces (as OpenGL ES 3 and TEXTURE_CUBE_MAP_SEAMLESS filter).
Rgb Cubemap::lookup(Vec3 dir) const {
  float s, t;
  const int face = face_of(dir, &s, &t);
  const float fx = s * float(size) - 0.5f, fy = t * float(size) - 0.5f;
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const int x0 = int(x0f), y0 = int(y0f);
  const float wx = fx - x0f, wy = fy - y0f;
  const Rgb a = mix(texel(face, x0, y0), texel(face, x0 + 1, y0), wx), b = mix(texel(face, x0, y0 + 1), texel(face, x0 + 1, y0 + 1), wx);
  return mix(a, b, wy);
}

namespace {
// ∫∫ du dv / (1 + u² + v²)^{3/2} from (0, 0) to (x, y): the solid angle a face region subtends.
double area_element(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); }

// Radical inverse in base 2 (Hammersley's second coordinate).
float radical_inverse(uint32_t i) { return float(sobol_detail::reverse_bits(i)) * 2.3283064365386963e-10f; }

}  // namespace

double texel_solid_angle(int n, int x, int y) {
  const double x0 = 2.0 * x / n - 1.0, x1 = 2.0 * (x + 1) / n - 1.0;
  const double y0 = 2.0 * y / n - 1.0, y1 = 2.0 * (y + 1) / n - 1.0;
  return area_element(x0, y0) - area_element(x0, y1) - area_element(x1, y0) + area_element(x1, y1);
}

Cubemap cubemap_from_environment(const Environment& env, int size, int threads) {
  Cubemap c(size);
  parallel_indices(size_t(6) * size, threads, [&](size_t row) {
    const int face = int(row / size), y = int(row % size);
    for (int x = 0; x < size; ++x) {
      Rgb sum(0.0f);
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
          const float u = 2.0f * (float(x) + 0.25f + 0.5f * float(i)) / float(size) - 1.0f;
          const float v = 2.0f * (float(y) + 0.25f + 0.5f * float(j)) / float(size) - 1.0f;
          sum += env.eval(Cubemap::direction_uv(face, u, v));
        }
      c.at(face, x, y) = sum * 0.25f;
    }
  });
  return c;
}

MipCubemap::MipCubemap(Cubemap base) {
  levels.push_back(std::move(base));
  while (levels.back().size > 1) {
    const Cubemap& a = levels.back();
    Cubemap b(std::max(1, a.size / 2));
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < b.size; ++y)
        for (int x = 0; x < b.size; ++x) {
          const int x0 = std::min(2 * x, a.size - 1), x1 = std::min(2 * x + 1, a.size - 1);
          const int y0 = std::min(2 * y, a.size - 1), y1 = std::min(2 * y + 1, a.size - 1);
          b.at(f, x, y) = (a.at(f, x0, y0) + a.at(f, x1, y0) + a.at(f, x0, y1) + a.at(f, x1, y1)) * 0.25f;
        }
    levels.push_back(std::move(b));
  }
}

Rgb MipCubemap::lookup(Vec3 dir, float level) const {
  const float l = std::clamp(level, 0.0f, float(levels.size() - 1));
  const int l0 = std::min(int(l), int(levels.size()) - 1), l1 = std::min(l0 + 1, int(levels.size()) - 1);
  const Rgb a = levels[l0].lookup(dir);
  if (l1 == l0 || l == float(l0)) return a;
  return mix(a, levels[l1].lookup(dir), l - float(l0));
}

// The split-sum's first sum for n = v = r (Karis 2013): Σ L(l) (n·l) / Σ (n·l) over half vectors
// from D(h)(n·h) (facet's visible-normal sampler at normal view), each L read at the mip whose
// texel solid angle 4π/(6 N²) matches the sample's 1/(count · pdf(l)), pdf(l) = D(h)/4
// (Křivánek & Colbert 2008). Their "+ 1 level" blurred the rough levels: bench/bake_accuracy
// measured 2–3× the error of no bias against the exact convolution, so there is none.
Cubemap prefilter_ggx(const MipCubemap& src, int size, float roughness, int samples, int threads, std::atomic<int64_t>* done,
                      bool mip_filtering) {
  Cubemap out(size);
  const float alpha = alpha_from_roughness(roughness);
  const int n0 = src.levels[0].size;
  const float texel_omega = float(4.0 * M_PI / (6.0 * double(n0) * n0));
  // The source level whose texels match the output's: a mirror lobe is a resampling.
  const float match_level = std::max(0.0f, std::log2(float(n0) / float(size)));
  struct Tap {
    Vec3 l;
    float weight, level;
  };
  std::vector<Tap> taps;
  if (roughness > 0) {
    for (int i = 0; i < samples; ++i) {
      const Vec2 u{(float(i) + 0.5f) / float(samples), radical_inverse(uint32_t(i))};
      const Vec3 h = sample_vndf_ggx(Vec3{0, 0, 1}, alpha, alpha, u);
      const Vec3 l{2.0f * h.z * h.x, 2.0f * h.z * h.y, 2.0f * h.z * h.z - 1.0f};
      if (!(l.z > 0)) continue;
      const float pdf = D_gtr2(h, alpha) * 0.25f;
      const float omega = 1.0f / (float(samples) * std::max(pdf, 1e-12f));
      const float level = mip_filtering ? std::max(0.0f, 0.5f * std::log2(omega / texel_omega)) : match_level;
      taps.push_back({l, l.z, level});
    }
  }
  parallel_indices(size_t(6) * size, threads, [&](size_t row) {
    const int face = int(row / size), y = int(row % size);
    for (int x = 0; x < size; ++x) {
      const Vec3 n = out.direction(face, x, y);
      if (taps.empty()) {
        out.at(face, x, y) = src.lookup(n, match_level);
        continue;
      }
      const Frame frame = Frame::from_normal(n);
      Rgb sum(0.0f);
      float wsum = 0;
      for (const Tap& t : taps) {
        sum += src.lookup(frame.to_world(t.l), t.level) * t.weight;
        wsum += t.weight;
      }
      out.at(face, x, y) = wsum > 0 ? sum / wsum : Rgb(0.0f);
    }
    if (done) ++*done;
  });
  return out;
}

Rgb prefilter_reference(const Environment& env, Vec3 n, float roughness) {
  const float alpha = alpha_from_roughness(roughness);
  const int w = env.map ? env.map->width : 512, h = env.map ? env.map->height : 256;
  double sum[3] = {0, 0, 0}, wsum = 0;
  for (int y = 0; y < h; ++y) {
    const double d_omega = (2.0 * M_PI / w) * (M_PI / h) * std::sin(M_PI * (y + 0.5) / h);
    for (int x = 0; x < w; ++x) {
      const Vec3 l = env.from_uv({(float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h)});
      const float nl = dot(n, l);
      if (!(nl > 0)) continue;
      const Vec3 hv = normalize(n + l);
      const Frame f = Frame::from_normal(n);
      const double wgt = double(nl) * D_gtr2(f.to_local(hv), alpha) * 0.25 * d_omega;
      const Rgb c = env.eval(l);
      for (int k = 0; k < 3; ++k) sum[k] += wgt * c[k];
      wsum += wgt;
    }
  }
  return wsum > 0 ? Rgb(float(sum[0] / wsum), float(sum[1] / wsum), float(sum[2] / wsum)) : Rgb(0.0f);
}

// ---- spherical harmonics -----------------------------------------------------------------------

std::array<float, 9> ShIrradiance::basis(Vec3 n) {
  const float x = n.x, y = n.y, z = n.z;
  return {0.282094792f,
          0.488602512f * y, 0.488602512f * z, 0.488602512f * x,
          1.092548431f * x * y, 1.092548431f * y * z, 0.315391565f * (3.0f * z * z - 1.0f),
          1.092548431f * x * z, 0.546274215f * (x * x - y * y)};
}

Rgb ShIrradiance::irradiance(Vec3 n) const {
  const auto y = basis(n);
  Rgb e(0.0f);
  for (int i = 0; i < 9; ++i) e += coeffs[i] * (kBand[i == 0 ? 0 : i < 4 ? 1 : 2] * y[i]);
  return Rgb(std::max(0.0f, e.r), std::max(0.0f, e.g), std::max(0.0f, e.b));
}

ShIrradiance project_sh(const Environment& env, int width, int height) {
  std::array<double, 27> acc{};
  for (int y = 0; y < height; ++y) {
    const double theta = M_PI * (y + 0.5) / height;
    const double d_omega = (2.0 * M_PI / width) * (M_PI / height) * std::sin(theta);
    for (int x = 0; x < width; ++x) {
      const Vec3 d = env.from_uv({(float(x) + 0.5f) / float(width), (float(y) + 0.5f) / float(height)});
      const Rgb l = env.eval(d);
      const auto b = ShIrradiance::basis(d);
      for (int i = 0; i < 9; ++i)
        for (int c = 0; c < 3; ++c) acc[i * 3 + c] += double(l[c]) * b[i] * d_omega;
    }
  }
  ShIrradiance sh;
  for (int i = 0; i < 9; ++i) sh.coeffs[i] = Rgb(float(acc[i * 3]), float(acc[i * 3 + 1]), float(acc[i * 3 + 2]));
  return sh;
}

// E(n) = Σ_j L_j max(0, n·d_j) ΔΩ_j over a 128 × 64 equirectangular grid, each cell the mean of
// 4 × 4 lookups of the environment.
Cubemap irradiance_cubemap(const Environment& env, int size, int threads) {
  constexpr int kW = 128, kH = 64, kSub = 4;
  std::vector<Vec3> dirs(size_t(kW) * kH);
  std::vector<Rgb> weighted(dirs.size());
  parallel_indices(kH, threads, [&](size_t y) {
    const double d_omega = (2.0 * M_PI / kW) * (M_PI / kH) * std::sin(M_PI * (double(y) + 0.5) / kH);
    for (int x = 0; x < kW; ++x) {
      Rgb sum(0.0f);
      for (int j = 0; j < kSub; ++j)
        for (int i = 0; i < kSub; ++i)
          sum += env.eval(env.from_uv({(float(x) + (float(i) + 0.5f) / kSub) / kW, (float(y) + (float(j) + 0.5f) / kSub) / kH}));
      const size_t k = y * kW + x;
      dirs[k] = env.from_uv({(float(x) + 0.5f) / kW, (float(y) + 0.5f) / kH});
      weighted[k] = sum * float(d_omega / (kSub * kSub));
    }
  });
  Cubemap out(size);
  parallel_indices(size_t(6) * size, threads, [&](size_t row) {
    const int face = int(row / size), y = int(row % size);
    for (int x = 0; x < size; ++x) {
      const Vec3 n = out.direction(face, x, y);
      Rgb e(0.0f);
      for (size_t k = 0; k < dirs.size(); ++k) {
        const float c = dot(n, dirs[k]);
        if (c > 0) e += weighted[k] * c;
      }
      out.at(face, x, y) = e;
    }
  });
  return out;
}

// ---- the DFG table -----------------------------------------------------------------------------
// E(μ) and E_S(μ) of height-correlated GGX (the principled specular, F = 1 and F = (1 − cosθd)⁵)
// by E = ∫ G2(wo, wi)/G1(wo) dD_wo(m) over the unit square of sample_vndf_ggx's inputs, a bounded
// continuous integrand, with 64² Gauss–Legendre nodes; E_avg is the principled model's own
// (energy tables), so that the shader's Kulla–Conty colour is the BRDF's; Burley's diffuse albedo
// with C = 1 by 32² nodes over the cosine-weighted square.
DfgTable DfgTable::compute(int size, int threads) {
  DfgTable t;
  t.size = size;
  t.rgba.assign(size_t(size) * size * 4, 0.0f);
  const GaussLegendre q(64), qd(32);
  parallel_indices(size_t(size), threads, [&](size_t j) {
    const float r = (float(j) + 0.5f) / float(size);
    const float alpha = alpha_from_roughness(r);
    const float e_avg = AlbedoCurve::from_table(energy::kSpec, energy::kSpecAvg, energy::roughness_row(r), 0).average;
    DiffuseLobe burley;
    burley.base_color = Rgb(1.0f), burley.roughness = r;
    for (int i = 0; i < size; ++i) {
      const float mu = (float(i) + 0.5f) / float(size);
      const Vec3 wo{std::sqrt(1.0f - mu * mu), 0.0f, mu};
      const float g1o = G1_ggx(wo, alpha, alpha);
      double e = 0, es = 0, d = 0;
      for (size_t a = 0; a < q.x.size(); ++a)
        for (size_t b = 0; b < q.x.size(); ++b) {
          const Vec3 m = sample_vndf_ggx(wo, alpha, alpha, Vec2{float(q.x[a]), float(q.x[b])});
          const float wo_m = dot(wo, m);
          const Vec3 wi = m * (2.0f * wo_m) - wo;
          if (!(wi.z > 0)) continue;
          const double w = q.w[a] * q.w[b] * G2_correlated(wo, wi, alpha, alpha) / g1o;
          e += w;
          es += w * schlick_weight(wo_m);
        }
      for (size_t a = 0; a < qd.x.size(); ++a)
        for (size_t b = 0; b < qd.x.size(); ++b) {
          const Vec3 wi = square_to_cosine_hemisphere(Vec2{float(qd.x[a]), float(qd.x[b])});
          if (!(wi.z > 0)) continue;
          d += qd.w[a] * qd.w[b] * double(burley.eval(wo, wi, half_vector(wo, wi)).r) * kPi;
        }
      float* px = &t.rgba[(j * size + i) * 4];
      px[0] = float(e - es), px[1] = float(es), px[2] = e_avg, px[3] = float(d);
    }
  });
  return t;
}

std::array<float, 4> DfgTable::lookup(float cos_v, float roughness) const {
  const float fx = std::clamp(cos_v * float(size) - 0.5f, 0.0f, float(size - 1));
  const float fy = std::clamp(roughness * float(size) - 0.5f, 0.0f, float(size - 1));
  const int x0 = std::min(int(fx), size - 1), y0 = std::min(int(fy), size - 1);
  const int x1 = std::min(x0 + 1, size - 1), y1 = std::min(y0 + 1, size - 1);
  const float wx = fx - float(x0), wy = fy - float(y0);
  std::array<float, 4> out{};
  for (int c = 0; c < 4; ++c) {
    auto v = [&](int x, int y) { return rgba[(size_t(y) * size + x) * 4 + c]; };
    out[c] = mix(mix(v(x0, y0), v(x1, y0), wx), mix(v(x0, y1), v(x1, y1), wx), wy);
  }
  return out;
}

// ---- shading -------------------------------------------------------------------------------------
// The principled material from the assets, as shaders/facet_ibl.glsl computes it:
//   specular   pre(r, R)·(F0 A + B) + irr·F_ms(F0)·(1 − E)      E = A + B, F_ms Kulla–Conty's colour
//   dielectric + irr·C·(1 − E_s),  E_s = F0 A + B + F_ms(F0)(1 − E)  (what the specular layer passes)
//   metal      the specular part with F0 = C
// irr = E(n)/π; the multiple-scattering term is cosine-distributed, so it takes the irradiance
// (Fdez-Agüera 2019), and the dielectric's diffuse albedo is what the specular layer transmits,
// which makes a white material's albedo exactly 1 (docs/bake.md).
Vec3 specular_direction(Vec3 n, Vec3 v, float roughness) {
  const Vec3 refl = n * (2.0f * dot(n, v)) - v;
  const float alpha = alpha_from_roughness(roughness);
  const float t = (1.0f - alpha) * (std::sqrt(1.0f - alpha) + alpha);
  return normalize(n + (refl - n) * t);
}

Rgb shade_split_sum(const IblAssets& ibl, const DisneyMaterial& m, Vec3 n, Vec3 v, const SplitSumOptions& o) {
  const float nv = std::max(dot(n, v), 1e-4f);
  const float r = std::clamp(m.roughness, 0.0f, 1.0f);
  const Vec3 refl = specular_direction(n, v, r);
  const auto dfg = ibl.dfg.lookup(nv, r);
  const float a = dfg[0], b = dfg[1], e_avg = dfg[2], e = a + b;
  const int levels = int(ibl.specular.size());
  const float level = r * float(levels - 1);
  const int l0 = std::min(int(level), levels - 1), l1 = std::min(l0 + 1, levels - 1);
  Rgb pre = ibl.specular[l0].lookup(refl);
  if (l1 != l0) pre = mix(pre, ibl.specular[l1].lookup(refl), level - float(l0));
  if (!o.sh_irradiance && ibl.irradiance.size == 0)
    throw std::invalid_argument("shade_split_sum: no irradiance cube was baked (BakeJob::irradiance_cube)");
  const Rgb irr = (o.sh_irradiance ? ibl.sh.irradiance(n) : ibl.irradiance.lookup(n)) * kInvPi;
  const Rgb c = m.base_color;
  const float lum = disney_luminance(c);
  const Rgb tint = lum > 0 ? c / lum : Rgb(1.0f);
  const Rgb f0d = f0_from_specular(m.specular) * mix(Rgb(1.0f), tint, m.specular_tint);
  auto specular = [&](Rgb f0, Rgb* albedo) {
    const Rgb ms = o.multiple_scattering ? kulla_conty_colour(f0, e_avg) * (1.0f - e) : Rgb(0.0f);
    *albedo = f0 * a + Rgb(b) + ms;
    return pre * (f0 * a + Rgb(b)) + irr * ms;
  };
  Rgb es_d, es_m;
  const Rgb spec_d = specular(f0d, &es_d);  // before es_d is read: + does not sequence its operands
  const Rgb dielectric = spec_d + irr * c * (1.0f - es_d);
  const Rgb metal = specular(c, &es_m);
  return mix(dielectric, metal, m.metallic);
}

}  // namespace facet
