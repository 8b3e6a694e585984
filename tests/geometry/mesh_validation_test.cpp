#include "geometry/mesh_validation.hpp"

#include <gtest/gtest.h>

#include "geometry/generators.hpp"
#include "geometry/measures.hpp"

namespace softplan {
namespace {

std::string all_messages(const std::vector<Diagnostic>& ds) {
  std::string s;
  for (const Diagnostic& d : ds) s += d.to_string() + "\n";
  return s;
}

TEST(SoftBodyValidation, AcceptsGeneratedMeshes) {
  for (const TriMesh& m :
       {make_icosphere(2, 1.0), make_box({1, 2, 3}), make_ellipsoid(3, {1.0, 0.5, 0.2})}) {
    const Result<TriMesh> r = validate_soft_body_mesh(m, "gen");
    ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
    EXPECT_TRUE(r.diagnostics().empty());
  }
}

TEST(SoftBodyValidation, FlipsAnInwardMeshWithANotice) {
  TriMesh m = make_icosphere(2, 1.0);
  for (Face& f : m.faces) std::swap(f[1], f[2]);
  const Result<TriMesh> r = validate_soft_body_mesh(m, "inward.obj");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.diagnostics().size(), 1u);
  EXPECT_EQ(r.diagnostics()[0].severity, Severity::kNotice);
  EXPECT_NE(r.diagnostics()[0].message.find("flipped"), std::string::npos);
  EXPECT_GT(signed_volume(r.value()), 0.0);
}

TEST(SoftBodyValidation, RejectsAnOpenMesh) {
  TriMesh m = make_box({1, 1, 1});
  m.faces.pop_back();
  const Result<TriMesh> r = validate_soft_body_mesh(m, "open.obj");
  ASSERT_FALSE(r.ok());
  const std::string text = all_messages(r.diagnostics());
  EXPECT_NE(text.find("open.obj: error: edge ("), std::string::npos) << text;
  EXPECT_NE(text.find("the mesh is open"), std::string::npos) << text;
}

TEST(SoftBodyValidation, RejectsAnEdgeSharedByThreeFaces) {
  TriMesh m = make_box({1, 1, 1});
  m.vertices.push_back({0, 0, 5});
  m.faces.push_back({0, 2, 8});  // (0,2) is already the diagonal of two faces
  const Result<TriMesh> r = validate_soft_body_mesh(m, "fin.obj");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(all_messages(r.diagnostics()).find("edge (0,2) is shared by 3 faces"),
            std::string::npos)
      << all_messages(r.diagnostics());
}

TEST(SoftBodyValidation, RejectsInconsistentWinding) {
  TriMesh m = make_box({1, 1, 1});
  std::swap(m.faces[3][1], m.faces[3][2]);
  const Result<TriMesh> r = validate_soft_body_mesh(m, "twist.obj");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(all_messages(r.diagnostics()).find("inconsistent winding"), std::string::npos);
}

TEST(SoftBodyValidation, RejectsDegenerateAndDuplicateFaces) {
  TriMesh degenerate = make_box({1, 1, 1});
  degenerate.faces[0] = {0, 0, 1};
  EXPECT_NE(all_messages(validate_soft_body_mesh(degenerate, "d").diagnostics()).find("degenerate"),
            std::string::npos);
  TriMesh duplicate = make_box({1, 1, 1});
  duplicate.faces.push_back(duplicate.faces[0]);
  EXPECT_NE(all_messages(validate_soft_body_mesh(duplicate, "d").diagnostics()).find("duplicates"),
            std::string::npos);
}

TEST(SoftBodyValidation, RejectsTwoComponentsAndEmptyMeshes) {
  TriMesh two = make_box({1, 1, 1});
  TriMesh other = make_box({1, 1, 1});
  translate_mesh(other, {5, 0, 0});
  const auto offset = static_cast<std::int32_t>(two.vertices.size());
  for (const Vec3& v : other.vertices) two.vertices.push_back(v);
  for (Face f : other.faces) two.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  EXPECT_NE(all_messages(validate_soft_body_mesh(two, "two").diagnostics())
                .find("2 connected components"),
            std::string::npos);
  EXPECT_NE(all_messages(validate_soft_body_mesh(TriMesh{}, "empty").diagnostics()).find("empty"),
            std::string::npos);
}

TEST(SoftBodyValidation, RejectsOutOfRangeIndices) {
  TriMesh m = make_box({1, 1, 1});
  m.faces[0][2] = 99;
  EXPECT_FALSE(validate_soft_body_mesh(m, "idx").ok());
}

}  // namespace
}  // namespace softplan
