#include "softplan/scene/obstacle_field.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "softplan/geometry/generators.hpp"

namespace softplan {
namespace {

Obstacle plane_y0() {
  Obstacle o;
  o.kind = ObstacleKind::kPlane;
  o.normal = {0, 1, 0};
  o.offset = 0.0;
  return o;
}

Obstacle box_at(const Vec3& c, const Vec3& h) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.center = c;
  o.half_extents = h;
  return o;
}

Obstacle sphere_at(const Vec3& c, double r) {
  Obstacle o;
  o.kind = ObstacleKind::kSphere;
  o.center = c;
  o.radius = r;
  return o;
}

Obstacle mesh_of(TriMesh m) {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.mesh = std::move(m);
  return o;
}

TEST(ObstacleField, NearestPicksTheClosestSurfaceWithSign) {
  const ObstacleField field(
      {plane_y0(), box_at({3, 1, 0}, {0.5, 0.5, 0.5}), sphere_at({-3, 1, 0}, 0.5)});
  const auto above_plane = field.nearest({0, 0.25, 0}, 1.0);
  ASSERT_TRUE(above_plane);
  EXPECT_EQ(above_plane->obstacle, 0);
  EXPECT_NEAR(above_plane->signed_distance, 0.25, 1e-15);
  const auto near_box = field.nearest({3, 1, 0.7}, 1.0);
  ASSERT_TRUE(near_box);
  EXPECT_EQ(near_box->obstacle, 1);
  EXPECT_NEAR(near_box->signed_distance, 0.2, 1e-12);
  EXPECT_NEAR(near_box->normal.z, 1.0, 1e-12);
  const auto in_sphere = field.nearest({-3, 1.25, 0}, 0.01);
  ASSERT_TRUE(in_sphere);
  EXPECT_NEAR(in_sphere->signed_distance, -0.25, 1e-12);
  EXPECT_FALSE(field.nearest({0, 3, 3}, 0.5));
}

TEST(ObstacleField, OpenMeshIsATwoSidedSheet) {
  // A 2×2 floor of two triangles facing +y: open, so a sheet with no inside.
  TriMesh floor;
  floor.vertices = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
  floor.faces = {{0, 2, 1}, {0, 3, 2}};
  const ObstacleField field({mesh_of(floor)});
  const auto above = field.nearest({0.2, 0.1, 0.3}, 0.5);
  ASSERT_TRUE(above);
  EXPECT_NEAR(above->signed_distance, 0.1, 1e-15);
  EXPECT_NEAR(above->normal.y, 1.0, 1e-15);
  const auto below = field.nearest({0.2, -0.05, 0.3}, 0.5);
  ASSERT_TRUE(below);
  EXPECT_NEAR(below->signed_distance, 0.05, 1e-15) << "unsigned: below a sheet is outside too";
  EXPECT_NEAR(below->normal.y, -1.0, 1e-15) << "pushed back to the side it is on";
  // Sweeps through the sheet from either side are entries, facing the start side.
  const auto down = field.sweep({0.2, 0.1, 0.3}, {0.2, -0.1, 0.3});
  ASSERT_TRUE(down);
  EXPECT_NEAR(down->t, 0.5, 1e-12);
  EXPECT_NEAR(down->normal.y, 1.0, 1e-15);
  const auto up = field.sweep({0.2, -0.1, 0.3}, {0.2, 0.1, 0.3});
  ASSERT_TRUE(up);
  EXPECT_NEAR(up->normal.y, -1.0, 1e-15);
  EXPECT_TRUE(field.is_clear({0.2, -0.5, 0.3}, 0.1)) << "no inside below a sheet";
  std::vector<ObstacleHit> hits;
  field.contacts({0.2, 0.001, 0.3}, 0.01, hits);
  ASSERT_EQ(hits.size(), 1u) << "one hit per mesh obstacle, not one per triangle";
  EXPECT_FALSE(field.is_clear({0.2, 0.05, 0.3}, 0.1));
  EXPECT_TRUE(field.is_clear({0.2, 0.5, 0.3}, 0.1));
}

// A triangle far away that merely has the point behind its plane is no contact (the far side of
// a torus' tube pushed nodes 0.4 m in one step before this was bounded).
TEST(ObstacleField, AFarTriangleWithThePointBehindItIsNoContact) {
  TriMesh sheets;
  sheets.vertices = {{-1, 0, -1},   {1, 0, -1},   {1, 0, 1},   {-1, 0, 1},
                     {-1, 0.3, -1}, {1, 0.3, -1}, {1, 0.3, 1}, {-1, 0.3, 1}};
  sheets.faces = {{0, 2, 1}, {0, 3, 2}, {4, 6, 5}, {4, 7, 6}};  // both facing +y
  const ObstacleField field({mesh_of(sheets)});
  std::vector<ObstacleHit> hits;
  field.contacts({0.1, 0.2, 0.1}, 0.005, hits);
  EXPECT_TRUE(hits.empty()) << "depth " << hits.front().signed_distance;
  EXPECT_FALSE(field.nearest({0.1, 0.2, 0.1}, 0.05));
  field.contacts({0.1, 0.301, 0.1}, 0.005, hits);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].signed_distance, 0.001, 1e-12);
}

TEST(ObstacleField, ClosedMeshInteriorIsNotClear) {
  TriMesh ball = make_icosphere(2, 1.0);
  translate_mesh(ball, {5, 5, 5});
  const ObstacleField field({mesh_of(ball)});
  EXPECT_FALSE(field.is_clear({5, 5, 5}, 0.1)) << "centre of a closed mesh, far from its surface";
  EXPECT_TRUE(field.is_clear({5, 5, 7}, 0.1));
  EXPECT_FALSE(field.is_clear({5, 5, 6.05}, 0.1));
}

TEST(ObstacleField, SweepCatchesAThinSlabCrossedInOneStep) {
  // A slab 1 cm thick; a point moving 1 m in one step passes through it entirely.
  const ObstacleField field({box_at({0, 0, 0}, {1, 0.005, 1})});
  const auto hit = field.sweep({0.1, 0.5, 0.1}, {0.1, -0.5, 0.1});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, (0.5 - 0.005) / 1.0, 1e-12);
  EXPECT_NEAR(hit->normal.y, 1.0, 1e-12);
  EXPECT_FALSE(field.sweep({0.1, 0.5, 0.1}, {0.1, 0.2, 0.1}));
  // Planes and spheres too.
  const ObstacleField other({plane_y0(), sphere_at({5, 1, 0}, 0.5)});
  const auto through_plane = other.sweep({0, 1, 0}, {0, -1, 0});
  ASSERT_TRUE(through_plane);
  EXPECT_NEAR(through_plane->t, 0.5, 1e-15);
  const auto through_sphere = other.sweep({3, 1, 0}, {7, 1, 0});
  ASSERT_TRUE(through_sphere);
  EXPECT_NEAR(through_sphere->t, (2.0 - 0.5) / 4.0, 1e-12);
}

TEST(ObstacleField, BoxesAreTriangulatedForEdgeQueries) {
  const ObstacleField field({box_at({0, 0, 0}, {1, 1, 1}), sphere_at({4, 0, 0}, 1)});
  EXPECT_EQ(field.mesh_faces().size(), 12u);
  EXPECT_EQ(field.mesh_face_obstacle().front(), 0);
  EXPECT_FALSE(field.bvh().empty());
}

TEST(ObstacleField, GridAndBruteForceAgree) {
  TriMesh bumpy = make_icosphere(3, 1.0);
  for (std::size_t i = 0; i < bumpy.vertices.size(); ++i)
    bumpy.vertices[i] *= 1.0 + 0.05 * static_cast<double>(i % 3);
  const std::vector<Obstacle> obstacles{mesh_of(bumpy)};
  const ObstacleField grid(obstacles, Broadphase::kBvh);
  const ObstacleField brute(obstacles, Broadphase::kBruteForce);
  for (int i = 0; i < 200; ++i) {
    const double a = 0.1 * i;
    const Vec3 p{1.2 * std::cos(a), 0.9 * std::sin(1.3 * a), 1.1 * std::sin(a)};
    const auto g = grid.nearest(p, 0.3);
    const auto b = brute.nearest(p, 0.3);
    ASSERT_EQ(g.has_value(), b.has_value()) << i;
    if (g) {
      EXPECT_EQ(g->signed_distance, b->signed_distance);
    }
    const auto gs = grid.sweep(p, p * 0.5);
    const auto bs = brute.sweep(p, p * 0.5);
    ASSERT_EQ(gs.has_value(), bs.has_value()) << i;
    if (gs) {
      EXPECT_EQ(gs->t, bs->t);
    }
  }
}

}  // namespace
}  // namespace softplan
