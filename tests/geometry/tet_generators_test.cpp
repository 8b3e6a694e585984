// make_tet_box and make_tet_ball: counts, orientation, quality, volume against the analytic one,
// and a closed boundary.
#include "geometry/tet_generators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/tet_test_support.hpp"
#include "geometry/tet_topology.hpp"
#include "geometry/tet_validation.hpp"

namespace softplan {
namespace {

using tet_test::all_positive;
using tet_test::closed_two_manifold;
using tet_test::mesh_min_dihedral;

TEST(TetBall, CountsPerLevelAreTheDocumentedOnes) {
  constexpr int kVertices[] = {27, 125, 343, 729, 1331, 2197, 3375};
  constexpr int kTets[] = {48, 384, 1296, 3072, 6000, 10368, 16464};
  for (int level = 0; level <= 6; ++level) {
    const TetMesh m = make_tet_ball(0.25, level);
    EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(kVertices[level])) << level;
    EXPECT_EQ(m.tets.size(), static_cast<std::size_t>(kTets[level])) << level;
  }
}

TEST(TetBall, EveryTetIsPositiveAndWellShaped) {
  for (int level = 0; level <= 6; ++level) {
    const TetMesh m = make_tet_ball(0.25, level);
    EXPECT_TRUE(all_positive(m)) << level;
    // Kuhn's tets have 45° at their worst; the ball map lowers it to 24° at level 6.
    EXPECT_GT(mesh_min_dihedral(m) * 180.0 / std::numbers::pi, 22.0) << level;
  }
}

TEST(TetBall, VolumeConvergesToTheBallsFromBelow) {
  const double r = 0.3;
  const double exact = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  double previous_error = exact;
  for (int level = 0; level <= 6; ++level) {
    const double error = exact - tet_mesh_volume(make_tet_ball(r, level));
    EXPECT_GT(error, 0.0) << level;  // a polyhedron inscribed in the sphere
    EXPECT_LT(error, previous_error) << level;
    previous_error = error;
  }
  // Stated tolerances: level 2 within 3.5 %, level 4 within 1.3 %, level 6 within 0.65 %.
  EXPECT_LT(exact - tet_mesh_volume(make_tet_ball(r, 2)), 0.035 * exact);
  EXPECT_LT(exact - tet_mesh_volume(make_tet_ball(r, 4)), 0.013 * exact);
  EXPECT_LT(exact - tet_mesh_volume(make_tet_ball(r, 6)), 0.0065 * exact);
}

TEST(TetBall, BoundaryIsAClosedManifoldOnTheSphere) {
  const double r = 0.25;
  for (int level = 0; level <= 4; ++level) {
    const TetMesh m = make_tet_ball(r, level);
    EXPECT_TRUE(closed_two_manifold(m)) << level;
    const int cells = 2 * (level + 1);
    EXPECT_EQ(tet_boundary(m).faces.size(), static_cast<std::size_t>(12 * cells * cells));
    for (const Face& f : tet_boundary(m).faces) {
      for (const std::int32_t v : f) {
        EXPECT_NEAR(norm(m.vertices[static_cast<std::size_t>(v)]), r, 1e-12);
      }
    }
  }
}

TEST(TetBall, PassesValidationWithoutNotices) {
  const Result<TetMesh> r = validate_tet_mesh(make_tet_ball(0.2, 3), "ball");
  ASSERT_TRUE(r.ok()) << tet_test::all_messages(r.diagnostics());
  EXPECT_TRUE(r.diagnostics().empty()) << tet_test::all_messages(r.diagnostics());
}

TEST(TetBox, CountsVolumeAndBoundary) {
  const TetMesh m = make_tet_box(Vec3{0.4, 0.2, 0.1}, 4);
  // cells 4 x 2 x 1
  EXPECT_EQ(m.vertices.size(), 5u * 3u * 2u);
  EXPECT_EQ(m.tets.size(), 6u * 4u * 2u * 1u);
  EXPECT_TRUE(all_positive(m));
  EXPECT_NEAR(tet_mesh_volume(m), 0.4 * 0.2 * 0.1, 1e-15);
  EXPECT_TRUE(closed_two_manifold(m));
  // Two triangles per boundary square: 2·(4·2 + 4·1 + 2·1)·2
  EXPECT_EQ(tet_boundary(m).faces.size(), 2u * 2u * (8u + 4u + 2u));
  EXPECT_GT(mesh_min_dihedral(m) * 180.0 / std::numbers::pi, 30.0);
  const std::array<int, 3> cells = tet_box_cells(Vec3{0.4, 0.2, 0.1}, 4);
  EXPECT_EQ(cells, (std::array<int, 3>{4, 2, 1}));
}

}  // namespace
}  // namespace softplan
