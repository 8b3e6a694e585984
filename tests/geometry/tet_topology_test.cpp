// tet_signed_volume, tet_mesh_volume, tet_boundary and tet_surface_mesh on meshes whose answers
// are known by hand.
#include "geometry/tet_topology.hpp"

#include <gtest/gtest.h>

#include "geometry/measures.hpp"
#include "geometry/tet_generators.hpp"
#include "geometry/tet_test_support.hpp"

namespace softplan {
namespace {

// Two tets sharing the face (1, 2, 3).
TetMesh two_tets() {
  return TetMesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}},
                 {{0, 1, 2, 3}, {1, 2, 3, 4}}};
}

TEST(TetTopology, SignedVolumeIsASixthOfTheTripleProduct) {
  EXPECT_DOUBLE_EQ(tet_signed_volume({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(tet_signed_volume({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}), -1.0 / 6.0);
  EXPECT_DOUBLE_EQ(tet_mesh_volume(two_tets()), 1.0 / 6.0 + 2.0 / 6.0);
}

TEST(TetTopology, BoundaryOfTwoTetsLeavesTheSharedFaceOut) {
  const TetMesh m = two_tets();
  const TetBoundary b = tet_boundary(m);
  ASSERT_EQ(b.faces.size(), 6u);
  ASSERT_EQ(b.face_tets.size(), 6u);
  for (const Face& f : b.faces) {
    std::array<std::int32_t, 3> sorted = f;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_NE(sorted, (std::array<std::int32_t, 3>{1, 2, 3}));
  }
  // Ordered by tet: three faces of tet 0 first.
  EXPECT_EQ(b.face_tets, (std::vector<std::int32_t>{0, 0, 0, 1, 1, 1}));
  EXPECT_TRUE(tet_test::closed_two_manifold(m));
}

TEST(TetTopology, SurfaceMeshIsOutwardWithTheTetsVolume) {
  const TetMesh box = make_tet_box(Vec3{0.3, 0.2, 0.5}, 5);
  const TriMesh surface = tet_surface_mesh(box);
  EXPECT_EQ(surface.vertices.size(), box.vertices.size());
  // Outward faces: the divergence theorem gives the tets' own volume.
  EXPECT_NEAR(signed_volume(surface), tet_mesh_volume(box), 1e-15);
  EXPECT_NEAR(signed_volume(surface), 0.3 * 0.2 * 0.5, 1e-15);
}

TEST(TetTopology, BoundaryIsDeterministic) {
  const TetMesh ball = make_tet_ball(0.2, 2);
  EXPECT_EQ(tet_boundary(ball).faces, tet_boundary(ball).faces);
  EXPECT_EQ(tet_boundary(ball).face_tets, tet_boundary(ball).face_tets);
}

}  // namespace
}  // namespace softplan
