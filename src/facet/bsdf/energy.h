// facet/bsdf/energy.h — directional-albedo lookups for one material (energy_tables.h holds the
// tables). A material's roughness (or clearcoat gloss) is fixed, so its row is blended once at
// construction; a lookup is then one √μ, two loads and a lerp.
//
//   AlbedoCurve::from_table(table, row)     E(μ) at a fixed parameter's row, as 32 nodes in √μ
//   AlbedoCurve::at(mu)                     E(μ), linear between nodes
//   average                                 2∫E(μ) μ dμ, exact for that interpolant
//   exact_average(nodes)                    that integral for any node values
//   RgbCurve                                the same for three channels, built per material
//   exact_average_product(a, b)             2∫a(μ) b(μ) μ dμ for two such interpolants
//   AnisoAlbedo(r, anisotropic).at(w)       E and E_S of anisotropic GGX at direction w
//                                           (kSpecAniso, linear in r, anisotropic, √μ, cos²φ)
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <iterator>

#include "facet/bsdf/energy_tables.h"

#include "facet/math/color.h"
#include "facet/math/numeric.h"
#include "facet/math/vec.h"

namespace facet {

// Kulla & Conty 2017: the multiple-scattering lobe's colour for Fresnel F0, with Schlick's
// hemispherical mean F_avg = F0 + (1 − F0)/21 at each of the bounces after the first:
// F_ms = F_avg² E_avg / (1 − F_avg (1 − E_avg)). `principled` and the baked IBL share it.
inline Rgb kulla_conty_colour(Rgb f0, float e_avg) {
  Rgb out;
  for (int ch = 0; ch < 3; ++ch) {
    const float fa = f0[ch] + (1.0f - f0[ch]) * (1.0f / 21.0f);
    out[ch] = fa * fa * e_avg / (1.0f - fa * (1.0f - e_avg));
  }
  return out;
}

// 2∫E(μ) μ dμ for E linear in x = √μ between the nodes x_k = k/(n − 1): μ dμ = 2x³ dx, so each
// segment contributes 4∫(a + b x) x³ dx in closed form.
template <typename T>
double exact_average(const T* e, int n = energy::kEnergyMu) {
  double sum = 0;
  for (int k = 0; k + 1 < n; ++k) {
    const double x0 = double(k) / (n - 1), x1 = double(k + 1) / (n - 1);
    const double b = (double(e[k + 1]) - double(e[k])) / (x1 - x0), a = double(e[k]) - b * x0;
    const double x04 = x0 * x0 * x0 * x0, x14 = x1 * x1 * x1 * x1;
    sum += a * (x14 - x04) + 0.8 * b * (x14 * x1 - x04 * x0);
  }
  return sum;
}

// 2∫a(μ) b(μ) μ dμ for a, b linear in x = √μ between the nodes: each segment's integrand
// 4 a(x) b(x) x³ is a polynomial of degree 5, which three-point Gauss–Legendre integrates exactly.
template <typename T>
double exact_average_product(const T* a, const T* b, int n = energy::kEnergyMu) {
  static constexpr double kNode[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
  static constexpr double kWeight[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double sum = 0;
  for (int k = 0; k + 1 < n; ++k) {
    const double h = 1.0 / (n - 1), x0 = k * h;
    for (int q = 0; q < 3; ++q) {
      const double s = 0.5 * (1 + kNode[q]), x = x0 + s * h;
      const double av = double(a[k]) + (double(a[k + 1]) - double(a[k])) * s;
      const double bv = double(b[k]) + (double(b[k + 1]) - double(b[k])) * s;
      sum += kWeight[q] * 0.5 * h * 4 * av * bv * x * x * x;
    }
  }
  return sum;
}

// The node index and weight of μ: x = √μ (n − 1).
inline void curve_position(float mu, int* i, float* t) {
  const float x = std::sqrt(std::clamp(mu, 0.0f, 1.0f)) * float(energy::kEnergyMu - 1);
  *i = std::min(static_cast<int>(x), energy::kEnergyMu - 2);
  *t = x - float(*i);
}

// A direction's place on every curve: computed once, read by each curve's at().
struct CurvePosition {
  int i;
  float t;
  explicit CurvePosition(float mu) { curve_position(mu, &i, &t); }
  // From √μ already computed (μ in [0, 1]).
  static CurvePosition from_root(float root) {
    CurvePosition p;
    const float x = root * float(energy::kEnergyMu - 1);
    p.i = std::min(static_cast<int>(x), energy::kEnergyMu - 2);
    p.t = x - float(p.i);
    return p;
  }

 private:
  CurvePosition() = default;
};

struct RgbCurve {
  Rgb node[energy::kEnergyMu];
  Rgb at(const CurvePosition& p) const { return node[p.i] + (node[p.i + 1] - node[p.i]) * p.t; }
  Rgb at(float mu) const { return at(CurvePosition(mu)); }
};

// Both averages are linear (bilinear) in the node values: their weights, computed once from
// exact_average and exact_average_product on unit vectors. The product's form is tridiagonal.
struct AverageWeights {
  float w[energy::kEnergyMu];                             // exact_average = Σ w_k e_k
  float diag[energy::kEnergyMu], off[energy::kEnergyMu];  // Σ diag_k a_k b_k + off_k (a_k b_k+1 + a_k+1 b_k)
  static const AverageWeights& get() {
    static const AverageWeights weights = [] {
      constexpr int n = energy::kEnergyMu;
      AverageWeights a{};
      double e[n] = {}, f[n] = {};
      for (int k = 0; k < n; ++k) {
        e[k] = 1;
        a.w[k] = float(exact_average(e));
        a.diag[k] = float(exact_average_product(e, e));
        if (k + 1 < n) {
          f[k + 1] = 1;
          a.off[k] = float(exact_average_product(e, f));
          f[k + 1] = 0;
        }
        e[k] = 0;
      }
      return a;
    }();
    return weights;
  }
};

// Per channel: exact_average of an RgbCurve's nodes, and of the product of two.
inline Rgb rgb_average(const Rgb* nodes) {
  const AverageWeights& a = AverageWeights::get();
  Rgb out;
  for (int k = 0; k < energy::kEnergyMu; ++k) out += nodes[k] * a.w[k];
  return out;
}
inline Rgb rgb_average_product(const Rgb* x, const Rgb* y) {
  const AverageWeights& a = AverageWeights::get();
  Rgb out;
  for (int k = 0; k < energy::kEnergyMu; ++k) {
    out += x[k] * y[k] * a.diag[k];
    if (k + 1 < energy::kEnergyMu) out += (x[k] * y[k + 1] + x[k + 1] * y[k]) * a.off[k];
  }
  return out;
}

// Four floats in one vector register (GCC/Clang vector extension): what eval_principled computes
// its colours in, one instruction per operation for three channels (the fourth is padding).
using Float4 = float __attribute__((vector_size(16)));
inline Float4 float4(Rgb c) { return Float4{c.r, c.g, c.b, 0.0f}; }
inline Rgb rgb(Float4 v) { return {v[0], v[1], v[2]}; }
inline Float4 max0(Float4 v) {
  const Float4 zero{};
  return v > zero ? v : zero;
}

// Several curves of one material packed node by node, so that a direction reads all of them with
// one position and one lerp of kWidth floats (five vector operations); each colour curve sits in
// its own group of four floats, so that it loads as one Float4.
struct LayerNodes {
  static constexpr int kSpecE = 0, kCoatG = 1, kCoupleOn = 4, kCoupleG = 8, kDielT = 12, kDielX = 16, kWidth = 20;
  alignas(16) float v[energy::kEnergyMu][kWidth] = {};

  void at(const CurvePosition& p, float* out) const {
    const float* a = v[p.i];
    const float* b = v[p.i + 1];
    for (int j = 0; j < kWidth; ++j) out[j] = a[j] + (b[j] - a[j]) * p.t;
  }
  static Float4 rgb(const float* x, int field) {
    Float4 r;
    std::memcpy(&r, x + field, sizeof r);
    return r;
  }
};

struct AlbedoCurve {
  float node[energy::kEnergyMu] = {};
  float average = 0;

  // `stride` and `offset` select one channel of an interleaved table (kSpec holds two).
  template <typename Table, typename Avg>
  // `row` is a continuous row coordinate: energy::roughness_row(r) or energy::gloss_row(g).
  static AlbedoCurve from_table(const Table& table, const Avg& avg, float row, int channel = -1) {
    const float x = std::clamp(row, 0.0f, float(energy::kEnergyRows - 1));
    const int r0 = std::min(static_cast<int>(x), energy::kEnergyRows - 2);
    const float w = x - float(r0);
    AlbedoCurve c;
    for (int k = 0; k < energy::kEnergyMu; ++k) {
      const float a = value(table[r0][k], channel), b = value(table[r0 + 1][k], channel);
      c.node[k] = a + (b - a) * w;
    }
    const float a = value(avg[r0], channel), b = value(avg[r0 + 1], channel);
    c.average = a + (b - a) * w;
    return c;
  }

  static AlbedoCurve from_nodes(const float (&nodes)[energy::kEnergyMu], float avg) {
    AlbedoCurve c;
    std::copy(std::begin(nodes), std::end(nodes), c.node);
    c.average = avg;
    return c;
  }

  float at(const CurvePosition& p) const { return node[p.i] + (node[p.i + 1] - node[p.i]) * p.t; }
  float at(float mu) const { return at(CurvePosition(mu)); }

 private:
  static float value(float v, int) { return v; }
  static float value(const float (&v)[2], int channel) { return v[channel]; }
  static float value(const float (&v)[3], int channel) { return v[channel]; }
};

// Single-scattering albedos of the GGX specular lobe at one direction: F = 1 and Schlick's weight.
struct SpecAlbedo {
  float e = 1, es = 0;
};

// log2 of each lane (finite, ≥ 1) to 1.6·10⁻⁵ (absolute): the exponent, plus a degree-5 polynomial in the
// mantissa fitted (minimax, exact at 1 and 2 so that it is continuous) to log2 on [1, 2]. Inline
// and short, unlike a call to logf, which clobbers every vector register of its caller.
// The polynomial is evaluated in Estrin's scheme (a shorter dependency chain than Horner's).
inline constexpr float kLog2C[5] = {1.44191691f, -0.709095241f, 0.415602609f, -0.193571785f, 0.0451475099f};
inline Float4 log2_approx(Float4 x) {
  using Int4 = std::int32_t __attribute__((vector_size(16)));
  const Int4 bits = __builtin_bit_cast(Int4, x);  // std::bit_cast's builtin (emscripten 3.1.6's libc++ lacks it)
  const Float4 e = __builtin_convertvector((bits >> 23) - 127, Float4);
  const Float4 t = __builtin_bit_cast(Float4, (bits & 0x007fffff) | 0x3f800000) - 1.0f, t2 = t * t;
  return e + t * ((kLog2C[0] + kLog2C[1] * t) + t2 * ((kLog2C[2] + kLog2C[3] * t) + t2 * kLog2C[4]));
}

// E(wo), E_S(wo) of anisotropic GGX for one material: the four (anisotropic, roughness) corner
// slices of kSpecAniso are blended once into the material's slice (3.3 KB); a lookup is bilinear
// in (√μ, q) on it. The hemispherical averages blend the same way, so they are exact for the
// interpolant the lookups return.
class AnisoAlbedo {
 public:
  AnisoAlbedo() = default;
  AnisoAlbedo(float roughness, float anisotropic) {
    using namespace energy;
    const float xr = roughness_row(roughness);
    const float xa = anisotropic_row(anisotropic);
    const int r0 = std::min(static_cast<int>(xr), kEnergyRows - 2), a0 = std::min(static_cast<int>(xa), kAnisoRows - 2);
    const float wr = xr - float(r0), wa = xa - float(a0);
    rho_ = 1.0f - 0.9f * std::clamp(anisotropic, 0.0f, 1.0f);  // αy/αx = aspect²
    inv_log2_rho_ = rho_ < 1 ? 1.0f / std::log2(1.0f / rho_) : 0.0f;
    inv_rho2_ = 1.0f / (rho_ * rho_);
    // The material's slice, blended once from the four (anisotropic, roughness) corners.
    const float* corner[4];
    float weight[4];
    for (int c = 0; c < 4; ++c) {
      const int a = a0 + (c >> 1), r = r0 + (c & 1);
      corner[c] = &kSpecAniso[a][r][0][0][0];
      weight[c] = ((c >> 1) ? wa : 1 - wa) * ((c & 1) ? wr : 1 - wr);
      for (int j = 0; j < kAnisoT; ++j) {
        const float w = weight[c] * mix(kAnisoColumnWeight[a0][j], kAnisoColumnWeight[a0 + 1][j], wa);
        average_.e += w * kSpecAnisoColumnAvg[a][r][j][0];
        average_.es += w * kSpecAnisoColumnAvg[a][r][j][1];
      }
    }
    constexpr int n = kEnergyMu * kAnisoT * 2;
    for (int i = 0; i < n; ++i)
      slice_[i] = weight[0] * corner[0][i] + weight[1] * corner[1][i] + weight[2] * corner[2][i] + weight[3] * corner[3][i];
  }

  // The column coordinate q of direction w (energy_tables.h): q = ln(A²/ρ²) / (2 ln(1/ρ)) with
  // A² = c² + ρ²(1 − c²).
  float column(Vec3 w) const {
    float q, unused;
    columns(w, w, &q, &unused);
    return q;
  }

  // column() of two directions at once, on two lanes of a Float4 (eval reads both).
  void columns(Vec3 wo, Vec3 wi, float* qo, float* qi) const {
    if (rho_ >= 1) {
      *qo = *qi = 1.0f;
      return;
    }
    const Float4 x2{wo.x * wo.x, wi.x * wi.x, 1.0f, 1.0f}, y2{wo.y * wo.y, wi.y * wi.y, 0.0f, 0.0f};
    const Float4 s2 = x2 + y2, one{1.0f, 1.0f, 1.0f, 1.0f};
    const Float4 ratio = (x2 * inv_rho2_ + y2) / (s2 > 0.0f ? s2 : one);  // A²/ρ² ≥ 1 (w along z: any)
    Float4 q = log2_approx(ratio) * (0.5f * inv_log2_rho_);
    q = q < 0.0f ? Float4{} : q;
    q = q > 1.0f ? one : q;
    q = s2 > 0.0f ? q : one;
    *qo = q[0], *qi = q[1];
  }

  SpecAlbedo at(Vec3 w) const { return at(w, CurvePosition(w.z)); }
  // With the direction's place on the √μ nodes already found (CurvePosition).
  SpecAlbedo at(Vec3 w, const CurvePosition& pos) const { return at_column(column(w), pos); }
  // With the column coordinate q = column(w) too.
  SpecAlbedo at_column(float q, const CurvePosition& pos) const {
    using namespace energy;
    const int i = pos.i;
    const float fx = pos.t;
    const float y = q * float(kAnisoT - 1);
    const int j = std::min(static_cast<int>(y), kAnisoT - 2);
    const float fy = y - float(j);
    const float* p = slice_ + (i * kAnisoT + j) * 2;
    constexpr int row = kAnisoT * 2;
    const float b00 = (1 - fx) * (1 - fy), b01 = (1 - fx) * fy, b10 = fx * (1 - fy), b11 = fx * fy;
    return {b00 * p[0] + b01 * p[2] + b10 * p[row] + b11 * p[row + 2],
            b00 * p[1] + b01 * p[3] + b10 * p[row + 1] + b11 * p[row + 3]};
  }

  // 2∫∫ E μ dμ dφ / π over the hemisphere, and the same for E_S.
  SpecAlbedo average() const { return average_; }

  // The value at node (k, j) of the blended slice: what the lookup returns at that node.
  SpecAlbedo node(int k, int j) const {
    const float* p = slice_ + (k * energy::kAnisoT + j) * 2;
    return {p[0], p[1]};
  }

 private:
  float slice_[energy::kEnergyMu * energy::kAnisoT * 2];  // [x][q][E, E_S]; filled by the constructor
  float rho_ = 1, inv_log2_rho_ = 0, inv_rho2_ = 1;
  SpecAlbedo average_{0, 0};
};

}  // namespace facet
