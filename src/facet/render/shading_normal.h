// facet/render/shading_normal.h — keeping a shading normal (interpolated or normal-mapped) usable.
//
//   bend_shading_normal(ns, ng, wo)   ns itself when the mirror reflection of wo about it lies above
//                                     the geometric surface; otherwise the normal, bent towards ng,
//                                     whose mirror reflection of wo lies just above it.
//
// A shading normal tilted away from the viewer reflects the view direction into the surface. A
// renderer that drops such directions (light must not leak through the geometric surface) turns
// the rim of every normal-mapped glossy object black: a normal-mapped gold tile lost 44 % of its
// radiance against Cycles. Bending the normal is what Cycles (ensure_valid_reflection) and
// pbrt-v4 do in spirit; this construction is facet's own: keep the reflection's azimuth about ng,
// lift its elevation to the threshold τ = min(0.01, 0.9 cosθo), and take the bisector of wo and
// that direction, whose mirror reflection of wo is exactly it. The map from ns is continuous (it
// is the identity up to the threshold) and never puts the viewer below the shading horizon.
#pragma once

#include <algorithm>
#include <cmath>

#include "facet/math/vec.h"

namespace facet {

// ns, ng, wo unit; ng on the side of wo (dot(ng, wo) > 0).
inline Vec3 bend_shading_normal(Vec3 ns, Vec3 ng, Vec3 wo) {
  const float cos_o = dot(ng, wo);
  if (!(cos_o > 0)) return ng;
  const float tau = std::min(0.01f, 0.9f * cos_o);
  const Vec3 r = ns * (2.0f * dot(ns, wo)) - wo;  // mirror reflection of wo about ns
  const float r_up = dot(r, ng);
  if (r_up >= tau && dot(ns, wo) > 0) return ns;
  // The reflection's direction along the surface: its own, or (straight down) that of −wo.
  Vec3 along = r - ng * r_up;
  if (!(length_squared(along) > 1e-12f)) along = ng * cos_o - wo;
  if (!(length_squared(along) > 1e-12f)) return ng;
  const Vec3 target = normalize(along) * std::sqrt(1.0f - tau * tau) + ng * tau;
  const Vec3 n = wo + target;
  return length_squared(n) > 1e-12f ? normalize(n) : ng;
}

}  // namespace facet
