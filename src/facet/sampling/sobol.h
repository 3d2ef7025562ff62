// facet/sampling/sobol.h — the renderer's sample generator: Owen-scrambled, shuffled Sobol points
// in the style of Burley 2020 ("Practical Hash-based Owen Scrambling", JCGT 9(4)). Each 2D
// dimension pair is the first two Sobol dimensions (a (0, 2)-sequence), with the sample index
// shuffled and both coordinates scrambled by a nested uniform (Owen) scramble keyed by the pixel
// and the dimension. Any prefix of 2^m samples of one pair is a (0, m, 2)-net: stratified in every
// elementary interval. Pairs are decorrelated by their keys, so a path can use any number of them.
//
//   SobolSampler(pixel_key, sample_index)   the generator for one sample of one pixel
//   next_1d(), next_2d()                    the next dimension (each call a new one)
#pragma once

#include <cstdint>

#include "facet/math/vec.h"

namespace facet {

namespace sobol_detail {

constexpr uint32_t reverse_bits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// Laine–Karras style hash of a bit-reversed value: a random permutation in which each bit only
// depends on the bits below it, i.e. an Owen scramble of the reversed value (Burley's constants).
constexpr uint32_t laine_karras(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

constexpr uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits(laine_karras(reverse_bits(x), seed));
}

// Sobol's first dimension is the van der Corput sequence; the second uses the direction numbers
// of the polynomial x + 1: v_1 = 2^31, v_k = v_{k−1} ⊕ (v_{k−1} >> 1).
constexpr uint32_t sobol_dim0(uint32_t i) { return reverse_bits(i); }
// The generator matrix is linear over GF(2): the result is the XOR of four byte-indexed tables.
// rev[b][x] holds the same values bit-reversed (bit reversal is linear too), for the sampler.
struct Dim1Tables {
  uint32_t t[4][256];
  uint32_t rev[4][256];
  constexpr Dim1Tables() : t{}, rev{} {
    uint32_t v[32] = {};
    v[0] = 1u << 31;
    for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
    for (int b = 0; b < 4; ++b)
      for (uint32_t x = 0; x < 256; ++x) {
        uint32_t r = 0;
        for (int bit = 0; bit < 8; ++bit)
          if (x & (1u << bit)) r ^= v[8 * b + bit];
        t[b][x] = r;
        rev[b][x] = reverse_bits(r);
      }
  }
};
inline constexpr Dim1Tables kDim1{};
constexpr uint32_t sobol_dim1(uint32_t i) {
  return kDim1.t[0][i & 0xff] ^ kDim1.t[1][(i >> 8) & 0xff] ^ kDim1.t[2][(i >> 16) & 0xff] ^ kDim1.t[3][i >> 24];
}
constexpr uint32_t sobol_dim1_reversed(uint32_t i) {
  return kDim1.rev[0][i & 0xff] ^ kDim1.rev[1][(i >> 8) & 0xff] ^ kDim1.rev[2][(i >> 16) & 0xff] ^ kDim1.rev[3][i >> 24];
}
// The same by the definition, for tests.
constexpr uint32_t sobol_dim1_reference(uint32_t i) {
  uint32_t r = 0, v = 1u << 31;
  for (; i; i >>= 1, v ^= v >> 1)
    if (i & 1u) r ^= v;
  return r;
}

constexpr uint32_t hash_combine(uint32_t seed, uint32_t v) {
  // A 32-bit mix (lowbias32 by C. Wellons) of seed and v.
  uint32_t x = seed ^ (v + 0x9e3779b9u + (seed << 6) + (seed >> 2));
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

constexpr float to_unit(uint32_t x) { return float(x >> 8) * 0x1p-24f; }

}  // namespace sobol_detail

// The definitions, x = nus(sobol_d(nus(index, seed)), seed_d) with nus(v, s) = rev(LK(rev(v), s)),
// are evaluated with the reversals that cancel removed: rev(index) is kept, sobol_0(i) = rev(i), and
// the second dimension's tables come bit-reversed. Three reversals per pair instead of seven.
class SobolSampler {
 public:
  constexpr SobolSampler(uint32_t pixel_key, uint32_t sample_index)
      : key_(pixel_key), reversed_index_(sobol_detail::reverse_bits(sample_index)) {}

  Vec2 next_2d() {
    using namespace sobol_detail;
    const uint32_t seed = hash_combine(key_, dimension_++);
    const uint32_t i = reverse_bits(laine_karras(reversed_index_, seed));  // the shuffled index
    return {to_unit(reverse_bits(laine_karras(i, hash_combine(seed, 1)))),
            to_unit(reverse_bits(laine_karras(sobol_dim1_reversed(i), hash_combine(seed, 2))))};
  }
  float next_1d() {
    using namespace sobol_detail;
    const uint32_t seed = hash_combine(key_, dimension_++);
    const uint32_t i = reverse_bits(laine_karras(reversed_index_, seed));
    return to_unit(reverse_bits(laine_karras(i, hash_combine(seed, 3))));
  }
  uint32_t dimension() const { return dimension_; }

  // The same points by the definition (tests).
  static Vec2 reference_2d(uint32_t key, uint32_t index, uint32_t dimension) {
    using namespace sobol_detail;
    const uint32_t seed = hash_combine(key, dimension);
    const uint32_t i = nested_uniform_scramble(index, seed);
    return {to_unit(nested_uniform_scramble(sobol_dim0(i), hash_combine(seed, 1))),
            to_unit(nested_uniform_scramble(sobol_dim1(i), hash_combine(seed, 2)))};
  }

 private:
  uint32_t key_, reversed_index_;
  uint32_t dimension_ = 0;
};

}  // namespace facet
