// validate_tet_mesh: each check has a mesh that trips it and the message names the element.
#include "geometry/tet_validation.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "geometry/tet_generators.hpp"
#include "geometry/tet_test_support.hpp"
#include "geometry/tet_topology.hpp"

namespace softplan {
namespace {

using tet_test::first_error;
using tet_test::has_notice;

TetMesh two_tets() {
  return TetMesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}},
                 {{0, 1, 2, 3}, {1, 2, 3, 4}}};
}

void expect_error_naming(const Result<TetMesh>& r, const std::string& fragment) {
  const Diagnostic d = first_error(r);
  EXPECT_EQ(d.where.file, "m.node");
  EXPECT_NE(d.message.find(fragment), std::string::npos) << d.message;
}

TEST(TetValidation, AGoodMeshPassesUnchanged) {
  const Result<TetMesh> r = validate_tet_mesh(two_tets(), "m.node");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.diagnostics().empty());
  EXPECT_EQ(r->tets, two_tets().tets);
}

TEST(TetValidation, NoTetsIsAnError) {
  TetMesh m = two_tets();
  m.tets.clear();
  expect_error_naming(validate_tet_mesh(m, "m.node"), "no tetrahedra");
}

TEST(TetValidation, IndexOutOfRangeAndRepeatedCornerAreErrors) {
  TetMesh m = two_tets();
  m.tets[1][3] = 5;
  expect_error_naming(validate_tet_mesh(m, "m.node"), "tetrahedron 1 (vertices 1 2 3 5)");
  m.tets[1] = {1, 2, 2, 4};
  expect_error_naming(validate_tet_mesh(m, "m.node"), "names a vertex twice");
}

TEST(TetValidation, NonFiniteCoordinateIsAnError) {
  TetMesh m = two_tets();
  m.vertices[4].y = std::numeric_limits<double>::quiet_NaN();
  expect_error_naming(validate_tet_mesh(m, "m.node"), "vertex 4");
}

TEST(TetValidation, DuplicateTetIsAnError) {
  TetMesh m = two_tets();
  m.tets.push_back({2, 1, 3, 4});
  expect_error_naming(validate_tet_mesh(m, "m.node"), "tetrahedra 1 and 2 have the same");
}

TEST(TetValidation, AFaceInThreeTetsIsAnError) {
  TetMesh m = two_tets();
  m.vertices.push_back({0.9, 0.9, 0.8});
  m.tets.push_back({1, 2, 3, 5});
  expect_error_naming(validate_tet_mesh(m, "m.node"), "face of three or more");
}

TEST(TetValidation, FlatTetIsAnErrorRelativeToItsSize) {
  TetMesh m = two_tets();
  m.vertices[4] = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0 + 1e-11};  // on the plane of 1, 2, 3
  expect_error_naming(validate_tet_mesh(m, "m.node"), "tetrahedron 1 (vertices 1 2 3 4) is flat");
  // The same shapes at a millimetre scale are fine: the test is relative.
  TetMesh small = two_tets();
  for (Vec3& v : small.vertices) v = v * 1e-3;
  EXPECT_TRUE(validate_tet_mesh(small, "m.node").ok());
}

TEST(TetValidation, AllNegativeIsFlippedWithANotice) {
  TetMesh m = two_tets();
  for (Tet& t : m.tets) std::swap(t[0], t[1]);
  const Result<TetMesh> r = validate_tet_mesh(m, "m.node");
  ASSERT_TRUE(r.ok()) << tet_test::all_messages(r.diagnostics());
  EXPECT_TRUE(has_notice(r, "every one was flipped"));
  EXPECT_TRUE(tet_test::all_positive(r.value()));
  EXPECT_NEAR(tet_mesh_volume(r.value()), 0.5, 1e-15);
}

TEST(TetValidation, MixedOrientationNamesTheFirstInvertedTet) {
  TetMesh m = make_tet_box(Vec3{1, 1, 1}, 2);
  std::swap(m.tets[7][0], m.tets[7][1]);
  std::swap(m.tets[9][0], m.tets[9][1]);
  expect_error_naming(validate_tet_mesh(m, "m.node"), "tetrahedron 7 ");
  expect_error_naming(validate_tet_mesh(m, "m.node"), "is inverted");
}

TEST(TetValidation, UnusedVerticesAreDroppedAndTheRestRenumbered) {
  TetMesh m = two_tets();
  m.vertices.insert(m.vertices.begin() + 2, Vec3{5, 5, 5});
  for (Tet& t : m.tets) {
    for (std::int32_t& v : t) v += v >= 2 ? 1 : 0;
  }
  const Result<TetMesh> r = validate_tet_mesh(m, "m.node");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(has_notice(r, "1 of 6 vertices belong to no tetrahedron"));
  EXPECT_EQ(r->vertices, two_tets().vertices);
  EXPECT_EQ(r->tets, two_tets().tets);
}

TEST(TetValidation, TwoTetsTouchingAtAnEdgeGiveANonManifoldNotice) {
  TetMesh m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {1, -1, -1}}, {{0, 1, 2, 3}}};
  // A second tet on the edge (0, 1) only.
  m.tets.push_back({0, 1, 5, 4});
  if (tet_signed_volume(m.vertices[0], m.vertices[1], m.vertices[5], m.vertices[4]) < 0) {
    std::swap(m.tets[1][2], m.tets[1][3]);
  }
  const Result<TetMesh> r = validate_tet_mesh(m, "m.node");
  ASSERT_TRUE(r.ok()) << tet_test::all_messages(r.diagnostics());
  EXPECT_TRUE(has_notice(r, "not a closed 2-manifold")) << tet_test::all_messages(r.diagnostics());
}

}  // namespace
}  // namespace softplan
