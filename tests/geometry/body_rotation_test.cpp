// best_fit_rotation against known rotations; axis_angle_deg against hand-computed angles.

#include "geometry/body_rotation.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "geometry/generators.hpp"

namespace softplan {
namespace {

double max_entry_difference(const Mat3& a, const Mat3& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < 3; ++i) worst = std::max(worst, norm(a.rows[i] - b.rows[i]));
  return worst;
}

// A rigidly rotated and translated ellipsoid gives back its rotation to 1e-12.
TEST(BodyRotationTest, RecoversARigidRotation) {
  const TriMesh mesh = make_ellipsoid(2, {0.5, 0.3, 0.2});
  const Mat3 r = rotation_from_euler_deg({20.0, -35.0, 70.0});
  std::vector<Vec3> moved;
  for (const Vec3& v : mesh.vertices) moved.push_back(r * v + Vec3{1.0, -2.0, 3.0});
  const std::vector<double> weights(mesh.vertices.size(), 0.25);
  EXPECT_LT(max_entry_difference(best_fit_rotation(mesh.vertices, moved, weights), r), 1e-12);
}

// A mirror image is not a rotation: the result stays proper (determinant +1, never −1).
TEST(BodyRotationTest, NeverReturnsAReflection) {
  const TriMesh mesh = make_ellipsoid(1, {0.5, 0.3, 0.2});
  std::vector<Vec3> mirrored;
  for (const Vec3& v : mesh.vertices) mirrored.push_back({-v.x, v.y, v.z});
  const std::vector<double> weights(mesh.vertices.size(), 1.0);
  const Mat3 r = best_fit_rotation(mesh.vertices, mirrored, weights);
  const double det = dot(r.rows[0], cross(r.rows[1], r.rows[2]));
  EXPECT_NEAR(det, 1.0, 1e-12);
}

// A uniformly stretched body has the identity rotation (the stretch is the symmetric part).
TEST(BodyRotationTest, IgnoresAStretch) {
  const TriMesh mesh = make_icosphere(2, 0.3);
  std::vector<Vec3> stretched;
  for (const Vec3& v : mesh.vertices) stretched.push_back({1.4 * v.x, 0.8 * v.y, v.z});
  const std::vector<double> weights(mesh.vertices.size(), 1.0);
  EXPECT_LT(
      max_entry_difference(best_fit_rotation(mesh.vertices, stretched, weights), Mat3::identity()),
      1e-12);
}

TEST(BodyRotationTest, EmptyOrWeightlessSetsGiveTheIdentity) {
  EXPECT_EQ(max_entry_difference(best_fit_rotation({}, {}, {}), Mat3::identity()), 0.0);
  const std::vector<Vec3> p{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<double> w(3, 0.0);
  EXPECT_EQ(max_entry_difference(best_fit_rotation(p, p, w), Mat3::identity()), 0.0);
}

TEST(BodyRotationTest, AxisAngles) {
  EXPECT_NEAR(axis_angle_deg({1, 0, 0}, {0, 2, 0}, false), 90.0, 1e-12);
  EXPECT_NEAR(axis_angle_deg({1, 0, 0}, {-3, 0, 0}, false), 180.0, 1e-12);
  EXPECT_NEAR(axis_angle_deg({1, 0, 0}, {-3, 0, 0}, true), 0.0, 1e-12);
  EXPECT_NEAR(axis_angle_deg({1, 1, 0}, {-1, 0, 0}, true), 45.0, 1e-12);
  EXPECT_NEAR(axis_angle_deg({1, 1, 0}, {-1, 0, 0}, false), 135.0, 1e-12);
  EXPECT_EQ(axis_angle_deg({0, 0, 0}, {1, 0, 0}, true), 180.0);  // no axis: the worst angle
}

}  // namespace
}  // namespace softplan
