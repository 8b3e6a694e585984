// The CPU side of the renderer: what it uploads, checked without GL.

#include "scene_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/generators.hpp"
#include "geometry/measures.hpp"

namespace softplan::render::detail {
namespace {

TEST(SceneGeometry, GridSpacingIsANiceNumber) {
  EXPECT_DOUBLE_EQ(grid_spacing(10.0, 20), 0.5);
  EXPECT_DOUBLE_EQ(grid_spacing(4.0, 20), 0.2);
  EXPECT_DOUBLE_EQ(grid_spacing(3.0, 20), 0.2);  // 0.15 rounds up to 0.2
  EXPECT_DOUBLE_EQ(grid_spacing(100.0, 20), 5.0);
  EXPECT_DOUBLE_EQ(grid_spacing(0.0, 20), 1.0);  // degenerate: a sane default
}

TEST(SceneGeometry, UnitSphereIsClosedOutwardAndUnit) {
  const UnitSphere s = make_unit_sphere(8, 12);
  TriMesh mesh;
  for (std::size_t i = 0; i < s.positions.size(); i += 3) {
    mesh.vertices.push_back({s.positions[i], s.positions[i + 1], s.positions[i + 2]});
    EXPECT_NEAR(norm(mesh.vertices.back()), 1.0, 1e-6);
  }
  for (std::size_t i = 0; i < s.indices.size(); i += 3) {
    mesh.faces.push_back({static_cast<std::int32_t>(s.indices[i]),
                          static_cast<std::int32_t>(s.indices[i + 1]),
                          static_cast<std::int32_t>(s.indices[i + 2])});
  }
  // Outward winding gives a positive volume, a bit below 4π/3 for a coarse polyhedron.
  const double v = signed_volume(mesh);
  EXPECT_GT(v, 0.85 * 4.0 / 3.0 * std::numbers::pi);
  EXPECT_LT(v, 4.0 / 3.0 * std::numbers::pi);
}

TEST(SceneGeometry, BoxTrianglesFaceOutwardAndSpanTheRotatedBox) {
  Scene scene;
  Obstacle box;
  box.kind = ObstacleKind::kBox;
  box.center = {1, 2, 3};
  box.half_extents = {0.5, 1.0, 1.5};
  box.rotation = rotation_from_euler_deg({0, 0, 90});
  scene.obstacles = {box};
  const StaticScene s = build_static_scene(scene);
  ASSERT_EQ(s.solid_triangles.size(), 36U);
  for (const LitVertex& v : s.solid_triangles) {
    const Vec3 p{v.position[0], v.position[1], v.position[2]};
    const Vec3 n{v.normal[0], v.normal[1], v.normal[2]};
    // The normal points away from the centre, and the rotated extents (x <-> y) hold.
    EXPECT_GT(dot(p - box.center, n), 0.0);
    EXPECT_NEAR(std::abs(p.x - 1), 1.0, 1e-6);
    EXPECT_NEAR(std::abs(p.y - 2), 0.5, 1e-6);
    EXPECT_NEAR(std::abs(p.z - 3), 1.5, 1e-6);
  }
  EXPECT_EQ(s.bounds_lines.size(), 24U);  // 12 edges
  EXPECT_FALSE(s.grid_lines.empty());
}

TEST(SceneGeometry, BodyNormalsPointOutOfAClosedBody) {
  const TriMesh ball = make_icosphere(2, 0.5);
  std::vector<LitVertex> out;
  const std::vector<double> strain(ball.vertices.size(), 0.0);
  build_body_vertices(ball.vertices, ball.faces, strain, 0.5, out);
  ASSERT_EQ(out.size(), ball.vertices.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Vec3 n{out[i].normal[0], out[i].normal[1], out[i].normal[2]};
    EXPECT_GT(dot(n, normalized(ball.vertices[i])), 0.99) << i;
  }
}

TEST(OverlaySelection, KeepsWhatIsNearThePathAndEveryRemovedLink) {
  RoadmapOverlay overlay;
  overlay.milestones = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 5, 0}, {1, 0.2, 0}};
  overlay.links = {{0, 1}, {1, 2}, {1, 3}, {3, 4}, {1, 4}, {9, 1}};
  overlay.path = {{0, 0, 0}, {2, 0, 0}};
  overlay.active = Vec3{2, 0, 0};
  const OverlaySelection near = select_overlay(overlay, 0.5);
  EXPECT_EQ(near.milestone_shown, (std::vector<bool>{true, true, true, false, true}));
  EXPECT_EQ(near.links, (std::vector<Edge>{{0, 1}, {1, 2}, {1, 4}}))
      << "links to a hidden milestone, and invalid ones, are left out";
  EXPECT_EQ(near.active_segment, 1);
  const OverlaySelection all = select_overlay(overlay, -1.0);
  EXPECT_EQ(all.milestone_shown, std::vector<bool>(5, true));
  EXPECT_EQ(all.links.size(), 5U);
  overlay.path.clear();
  EXPECT_EQ(select_overlay(overlay, 0.5).milestone_shown, std::vector<bool>(5, true))
      << "without a path there is nothing to be near: everything";
}

}  // namespace
}  // namespace softplan::render::detail
