#include "geometry/closest_point.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>

namespace softplan {
namespace {

TEST(ClosestPointTriangle, EachVoronoiRegion) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  const Vec3 on_face = closest_point_on_triangle({0.2, 0.2, 3}, a, b, c);
  EXPECT_NEAR(norm(on_face - Vec3{0.2, 0.2, 0}), 0.0, 1e-15);
  EXPECT_EQ(closest_point_on_triangle({-1, -1, 0}, a, b, c), a);  // vertex
  EXPECT_EQ(closest_point_on_triangle({2, -1, 0}, a, b, c), b);
  EXPECT_EQ(closest_point_on_triangle({-1, 2, 0}, a, b, c), c);
  const Vec3 on_ab = closest_point_on_triangle({0.5, -2, 1}, a, b, c);  // edge ab
  EXPECT_NEAR(on_ab.x, 0.5, 1e-15);
  EXPECT_NEAR(on_ab.y, 0.0, 1e-15);
  const Vec3 on_bc = closest_point_on_triangle({1, 1, 0}, a, b, c);  // edge bc
  EXPECT_NEAR(on_bc.x, 0.5, 1e-15);
  EXPECT_NEAR(on_bc.y, 0.5, 1e-15);
}

// The closest point must beat every sampled point of the triangle.
TEST(ClosestPointTriangle, NoSampledPointIsCloser) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const Vec3 a{0.1, -0.3, 0.2}, b{1.2, 0.4, -0.1}, c{-0.5, 0.9, 0.6};
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    const double best = norm(closest_point_on_triangle(p, a, b, c) - p);
    for (int i = 0; i <= 20; ++i)
      for (int j = 0; i + j <= 20; ++j) {
        const Vec3 q = a + (b - a) * (i / 20.0) + (c - a) * (j / 20.0);
        EXPECT_LE(best, norm(q - p) + 1e-12);
      }
  }
}

TEST(Segments, CrossingAndParallel) {
  const SegmentPair cross =
      closest_points_between_segments({-1, 0, 0}, {1, 0, 0}, {0, -1, 1}, {0, 1, 1});
  EXPECT_NEAR(cross.s, 0.5, 1e-15);
  EXPECT_NEAR(cross.t, 0.5, 1e-15);
  EXPECT_NEAR(norm(cross.on_first - cross.on_second), 1.0, 1e-15);
  const SegmentPair parallel =
      closest_points_between_segments({0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {1, 2, 0});
  EXPECT_NEAR(norm(parallel.on_first - parallel.on_second), 2.0, 1e-15);
  const SegmentPair point =
      closest_points_between_segments({0, 0, 0}, {0, 0, 0}, {-1, 1, 0}, {1, 1, 0});
  EXPECT_NEAR(norm(point.on_second - Vec3{0, 1, 0}), 0.0, 1e-15);
}

TEST(SegmentTriangle, HitsFromEitherSideAndMisses) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  const auto down = segment_triangle_intersection({0.2, 0.2, 1}, {0.2, 0.2, -1}, a, b, c);
  ASSERT_TRUE(down.has_value());
  EXPECT_NEAR(*down, 0.5, 1e-15);
  EXPECT_TRUE(segment_triangle_intersection({0.2, 0.2, -1}, {0.2, 0.2, 3}, a, b, c).has_value());
  EXPECT_FALSE(segment_triangle_intersection({0.9, 0.9, 1}, {0.9, 0.9, -1}, a, b, c).has_value());
  EXPECT_FALSE(segment_triangle_intersection({0.2, 0.2, 2}, {0.2, 0.2, 1}, a, b, c).has_value());
}

TEST(Box, OutsideInsideAndRotated) {
  const OrientedBox box{{0, 0, 0}, {1, 2, 3}, Mat3::identity()};
  const SurfacePoint out = closest_point_on_box({3, 0, 0}, box);
  EXPECT_NEAR(out.signed_distance, 2.0, 1e-15);
  EXPECT_EQ(out.normal, (Vec3{1, 0, 0}));
  const SurfacePoint in = closest_point_on_box({0.9, 0, 0}, box);
  EXPECT_NEAR(in.signed_distance, -0.1, 1e-15);
  EXPECT_EQ(in.normal, (Vec3{1, 0, 0}));
  const SurfacePoint corner = closest_point_on_box({2, 3, 4}, box);
  EXPECT_NEAR(corner.signed_distance, std::sqrt(3.0), 1e-15);
  // Rotated 90° about z: the box's x half extent now lies along y.
  const OrientedBox turned{{0, 0, 0}, {1, 2, 3}, rotation_from_euler_deg({0, 0, 90})};
  EXPECT_NEAR(closest_point_on_box({0, 3, 0}, turned).signed_distance, 2.0, 1e-12);
  EXPECT_NEAR(closest_point_on_box({3, 0, 0}, turned).signed_distance, 1.0, 1e-12);
}

TEST(Rotation, EulerOrderIsXThenYThenZ) {
  const Mat3 r = rotation_from_euler_deg({90, 90, 0});
  // x first maps y to z; then y maps z to x.
  const Vec3 v = r * Vec3{0, 1, 0};
  EXPECT_NEAR(v.x, 1.0, 1e-15);
  EXPECT_NEAR(v.y, 0.0, 1e-15);
  EXPECT_NEAR(v.z, 0.0, 1e-15);
}

// The weights reproduce the projection (Σ w_i · corner_i = p minus its normal offset), sum to 1,
// are all ≥ 0 inside the triangle and not outside; a degenerate triangle is refused.
TEST(PlaneBarycentric, WeightsOfTheProjectionOntoTheTrianglePlane) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  std::array<double, 3> w{};
  ASSERT_TRUE(plane_barycentric({0.25, 0.5, 0.7}, a, b, c, w));
  EXPECT_NEAR(w[0], 0.25, 1e-15);
  EXPECT_NEAR(w[1], 0.25, 1e-15);
  EXPECT_NEAR(w[2], 0.5, 1e-15);
  ASSERT_TRUE(plane_barycentric({1.0, 1.0, -0.3}, a, b, c, w));
  EXPECT_LT(w[0], 0.0);  // beyond the hypotenuse
  EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-15);
  EXPECT_FALSE(plane_barycentric({0, 0, 1}, a, b, {2, 0, 0}, w));  // collinear corners
}

}  // namespace
}  // namespace softplan
