// facet/bsdf/random_walk.h — the microfacet random walk on a rough dielectric interface (Heitz,
// Hanika, d'Eon, Dachsbacher 2016, "Multiple-Scattering Microfacet BSDFs with the Smith Model",
// §3 and §5): the reference that DielectricBsdf's energy compensation is measured against.
//
// The walk follows one particle over the Smith microsurface (GGX normals, uncorrelated heights
// uniform in [−1, 1]; the choice of height distribution does not change the result) until it
// leaves: at each step a height where the ray meets the surface, a normal visible from the ray
// (Dupuy & Benyoub 2023's spherical caps, valid for directions below the horizon too), and
// reflection or refraction chosen by the exact Fresnel factor. Below the interface the same
// construction is used with heights and z mirrored. Every scattering order is simulated, so the
// exit directions are distributed exactly as the multiple-scattering BSDF of the microsurface:
//
//     density of wi = f(wo, wi) |cos θi| (η_i/η_o)²      (the flux a pair carries, dielectric.h)
//
// and its first order alone reproduces the single-scattering BSDF with the height-correlated
// masking of reflection, 1/(1 + Λo + Λi), and of transmission, B(1 + Λo, 1 + Λi) (Heitz 2014).
// The renderer uses it for reference images of clear glass (RenderSettings::glass_walk).
//
//   dielectric_walk(wo, α, η, rng)   one walk from wo (wo.z > 0 on the index-1 side, η below);
//                                    wi, the number of scattering events, whether it crossed
#pragma once

#include "facet/math/vec.h"
#include "facet/sampling/pcg32.h"

namespace facet {

struct DielectricWalk {
  Vec3 wi;          // exit direction (unit); wi.z < 0 when the particle left below
  int order = 0;    // scattering events on the microsurface (1: single scattering)
  bool valid = false;  // false when the walk was cut off at max_order (counts as absorbed)
};

DielectricWalk dielectric_walk(Vec3 wo, float alpha, float eta, Pcg32& rng, int max_order = 1 << 16);

}  // namespace facet
