// Affine transforms: composition, inverse, normals stay perpendicular to transformed tangents,
// quaternions are rotations.
#include <gtest/gtest.h>

#include "facet/math/numeric.h"
#include "facet/math/transform.h"

namespace facet {
namespace {

void expect_near(Vec3 a, Vec3 b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

Affine sample_transform() {
  return Affine::translate({1, -2, 3}) * Affine::rotate({1, 2, 0.5f}, 0.7f) * Affine::scale({2, 0.5f, -3});
}

TEST(Affine, InverseUndoesTheTransform) {
  const Affine a = sample_transform();
  const Affine i = a.inverse();
  for (const Vec3 p : {Vec3{0, 0, 0}, Vec3{1, 2, 3}, Vec3{-4, 0.5f, 7}}) {
    expect_near(i.point(a.point(p)), p, 1e-4f);
    expect_near(a.vector(i.vector(p)), p, 1e-4f);
  }
  EXPECT_NEAR((a * i).determinant(), 1.0f, 1e-5f);
}

TEST(Affine, NormalsStayPerpendicularAndKeepTheirSideUnderMirroring) {
  const Affine a = sample_transform();  // det < 0: the scale mirrors
  ASSERT_LT(a.determinant(), 0);
  const Vec3 t1{1, 0, 0}, t2{0, 1, 0};
  const Vec3 n = cross(t1, t2);
  const Vec3 tn = a.normal(n);
  EXPECT_NEAR(dot(tn, a.vector(t1)), 0.0f, 1e-5f);
  EXPECT_NEAR(dot(tn, a.vector(t2)), 0.0f, 1e-5f);
  // It is the winding normal of the transformed triangle, mirrors included.
  const Vec3 w = cross(a.vector(t1), a.vector(t2));
  EXPECT_NEAR(dot(tn, w), length(tn) * length(w), 1e-4f * length(tn) * length(w));
}

TEST(Affine, QuaternionRotatesAboutItsAxis) {
  const Affine r = Affine::rotate({0, 1, 0}, kPi / 2);
  expect_near(r.point({1, 0, 0}), {0, 0, -1});  // right-handed: +x → −z about +y
  expect_near(r.point({0, 1, 0}), {0, 1, 0});
  EXPECT_NEAR(r.determinant(), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace facet
