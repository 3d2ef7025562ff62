// facet/math/transform.h — affine transforms of points, vectors and normals (scene graphs,
// instancing). A 3 × 4 row-major matrix [A | t]: p' = A p + t.
//
//   Affine::identity(), translate(t), scale(s), rotate(axis, radians), from_quaternion(q),
//   look_at(...)
//   a * b                        composition (b first)
//   point(p), vector(v)          A p + t, A v
//   normal(n)                    cof(A) n = det · (A⁻¹)ᵀ n, unnormalised
//   inverse()                    the inverse; determinant() tells whether there is one
#pragma once

#include <array>
#include <cmath>

#include "facet/math/vec.h"

namespace facet {

struct Affine {
  std::array<std::array<float, 4>, 3> m{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};

  static Affine identity() { return {}; }
  static Affine translate(Vec3 t) {
    Affine a;
    a.m[0][3] = t.x, a.m[1][3] = t.y, a.m[2][3] = t.z;
    return a;
  }
  static Affine scale(Vec3 s) {
    Affine a;
    a.m[0][0] = s.x, a.m[1][1] = s.y, a.m[2][2] = s.z;
    return a;
  }
  // A unit quaternion (x, y, z, w), as glTF stores rotations.
  static Affine from_quaternion(float x, float y, float z, float w) {
    Affine a;
    a.m[0] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), 0};
    a.m[1] = {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), 0};
    a.m[2] = {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), 0};
    return a;
  }
  static Affine rotate(Vec3 axis, float radians) {
    const Vec3 u = normalize(axis);
    const float s = std::sin(0.5f * radians);
    return from_quaternion(u.x * s, u.y * s, u.z * s, std::cos(0.5f * radians));
  }

  Vec3 point(Vec3 p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3], m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
  }
  Vec3 vector(Vec3 v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  float determinant() const {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }
  // The cofactor matrix, det · (A⁻¹)ᵀ: (A a) × (A b) = cof(A) (a × b), so a normal transformed by
  // it stays on the side of the transformed triangle's winding, mirrors included.
  Vec3 normal(Vec3 n) const {
    const float c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1], c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2],
                c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    const float c10 = m[0][2] * m[2][1] - m[0][1] * m[2][2], c11 = m[0][0] * m[2][2] - m[0][2] * m[2][0],
                c12 = m[0][1] * m[2][0] - m[0][0] * m[2][1];
    const float c20 = m[0][1] * m[1][2] - m[0][2] * m[1][1], c21 = m[0][2] * m[1][0] - m[0][0] * m[1][2],
                c22 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    return {c00 * n.x + c01 * n.y + c02 * n.z, c10 * n.x + c11 * n.y + c12 * n.z, c20 * n.x + c21 * n.y + c22 * n.z};
  }
  Affine inverse() const {
    const float det = determinant();
    Affine r;
    const float id = 1.0f / det;
    r.m[0] = {(m[1][1] * m[2][2] - m[1][2] * m[2][1]) * id, (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * id,
              (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * id, 0};
    r.m[1] = {(m[1][2] * m[2][0] - m[1][0] * m[2][2]) * id, (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * id,
              (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * id, 0};
    r.m[2] = {(m[1][0] * m[2][1] - m[1][1] * m[2][0]) * id, (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * id,
              (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * id, 0};
    const Vec3 t = r.vector({m[0][3], m[1][3], m[2][3]});
    r.m[0][3] = -t.x, r.m[1][3] = -t.y, r.m[2][3] = -t.z;
    return r;
  }
};

inline Affine operator*(const Affine& a, const Affine& b) {
  Affine r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      float s = j == 3 ? a.m[i][3] : 0.0f;
      for (int k = 0; k < 3; ++k) s += a.m[i][k] * b.m[k][j];
      r.m[i][j] = s;
    }
  }
  return r;
}

}  // namespace facet
