// triangulate_polygon: n - 2 triangles that keep the winding and tile the polygon exactly (their
// vector areas sum to the polygon's Newell normal, an identity for any planar polygon), with no
// triangle outside a concave polygon.
#include "geometry/polygon_triangulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace softplan {
namespace {

using Triangles = std::vector<std::array<std::int32_t, 3>>;

Vec3 vector_area_twice(const std::vector<Vec3>& p, const std::array<std::int32_t, 3>& t) {
  const Vec3& a = p[static_cast<std::size_t>(t[0])];
  return cross(p[static_cast<std::size_t>(t[1])] - a, p[static_cast<std::size_t>(t[2])] - a);
}

// Every triangle faces the polygon's way, and the unsigned areas add up to the polygon's: an
// overlapping or outside triangle would make the sum exceed it.
void expect_tiles(const std::vector<Vec3>& polygon, const Triangles& triangles) {
  ASSERT_EQ(triangles.size(), polygon.size() - 2);
  const Vec3 normal = newell_normal(polygon);
  double unsigned_sum = 0.0;
  for (const auto& t : triangles) {
    const Vec3 a = vector_area_twice(polygon, t);
    EXPECT_GE(dot(a, normal), 0.0) << "a triangle is wound against the polygon";
    unsigned_sum += norm(a);
  }
  EXPECT_NEAR(unsigned_sum, norm(normal), 1e-12 * norm(normal));
}

TEST(PolygonTriangulation, TriangleIsItself) {
  const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(triangulate_polygon(p), (Triangles{{0, 1, 2}}));
}

TEST(PolygonTriangulation, ConvexQuadIsAFanFromTheFirstCorner) {
  const std::vector<Vec3> p{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  EXPECT_EQ(triangulate_polygon(p), (Triangles{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_NEAR(norm(newell_normal(p)), 4.0, 1e-15);  // twice the area of a 2 x 1 rectangle
}

TEST(PolygonTriangulation, DartQuadIsCutAtItsReflexCorner) {
  // Corner 0 is reflex (the notch): a fan from it would cover the outside of the dart.
  const std::vector<Vec3> p{{0, 0.5, 0}, {-1, -1, 0}, {0, 2, 0}, {1, -1, 0}};
  const Triangles t = triangulate_polygon(p);
  expect_tiles(p, t);
  for (const auto& tri : t) {
    const bool uses_both_ends =
        (tri[0] == 0 || tri[1] == 0 || tri[2] == 0) && (tri[0] == 2 || tri[1] == 2 || tri[2] == 2);
    EXPECT_TRUE(uses_both_ends) << "the only inside diagonal is 0-2";
  }
}

TEST(PolygonTriangulation, ConcaveLShapeTilesExactlyInAnyPlane) {
  std::vector<Vec3> flat{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  expect_tiles(flat, triangulate_polygon(flat));
  // The same L tilted out of every axis plane and far from the origin.
  const double c = std::cos(0.7);
  const double s = std::sin(0.7);
  std::vector<Vec3> tilted;
  for (const Vec3& q : flat)
    tilted.push_back({1e4 + q.x, 2e4 + c * q.y - s * q.z, s * q.y + c * q.z});
  const Triangles t = triangulate_polygon(tilted);
  expect_tiles(tilted, t);
  EXPECT_NEAR(norm(newell_normal(tilted)), 6.0, 1e-9);  // twice the L's area of 3
}

TEST(PolygonTriangulation, ClockwiseConcavePolygonKeepsItsWinding) {
  std::vector<Vec3> p{{0, 0, 0}, {0, 2, 0}, {1, 2, 0}, {1, 1, 0}, {2, 1, 0}, {2, 0, 0}};
  EXPECT_LT(newell_normal(p).z, 0.0);
  expect_tiles(p, triangulate_polygon(p));
}

TEST(PolygonTriangulation, LargeConvexPolygonIsFanned) {
  std::vector<Vec3> circle;
  for (int k = 0; k < 1000; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 1000.0;
    circle.push_back({std::cos(a), std::sin(a), 0});
  }
  expect_tiles(circle, triangulate_polygon(circle));
}

TEST(PolygonTriangulation, LargeConcavePolygonIsRefused) {
  // A comb: many notches, more corners than ear clipping is allowed.
  std::vector<Vec3> comb;
  const int teeth = static_cast<int>(kMaxConcavePolygonCorners);
  for (int k = 0; k < teeth; ++k) {
    comb.push_back({2.0 * k, 0, 0});
    comb.push_back({2.0 * k + 1, 1, 0});
  }
  comb.push_back({2.0 * teeth, -1, 0});
  comb.push_back({0, -1, 0});
  EXPECT_TRUE(triangulate_polygon(comb).empty());
}

TEST(PolygonTriangulation, CollinearPolygonIsFanned) {
  const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_EQ(triangulate_polygon(p), (Triangles{{0, 1, 2}, {0, 2, 3}}));
}

TEST(PolygonTriangulation, PentagramIsNotTakenForConvex) {
  // Every corner turns left, but the outline winds twice around: it is not convex.
  std::vector<Vec3> star;
  for (int k = 0; k < 5; ++k) {
    const double a = 2.0 * std::numbers::pi * (2 * k) / 5.0;
    star.push_back({std::cos(a), std::sin(a), 0});
  }
  const Triangles t = triangulate_polygon(star);
  EXPECT_EQ(t.size(), 3u);  // cut anyway (it is no simple polygon), and the loop ends
}

}  // namespace
}  // namespace softplan
