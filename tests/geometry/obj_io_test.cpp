#include "geometry/obj_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "geometry/measures.hpp"
#include "geometry/mesh_validation.hpp"

namespace softplan {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("softplan_obj_" + name);
  std::ofstream(path) << text;
  return path.string();
}

constexpr const char* kCubeQuads =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";

TEST(ObjIo, LoadsAndTriangulatesQuads) {
  const Result<TriMesh> r = load_obj(write_temp("cube.obj", kCubeQuads));
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].to_string();
  EXPECT_EQ(r->vertices.size(), 8u);
  EXPECT_EQ(r->faces.size(), 12u);
  EXPECT_NEAR(signed_volume(r.value()), 1.0, 1e-12);
  EXPECT_TRUE(validate_soft_body_mesh(r.value(), "cube.obj").ok());
}

TEST(ObjIo, MissingFileIsALocatedError) {
  const Result<TriMesh> r = load_obj("/nonexistent/dir/ball.obj");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics()[0].where.file, "/nonexistent/dir/ball.obj");
  EXPECT_NE(r.diagnostics()[0].message.find("cannot open"), std::string::npos);
}

TEST(ObjIo, FileWithoutFacesIsAnError) {
  const Result<TriMesh> r = load_obj(write_temp("points.obj", "v 0 0 0\nv 1 0 0\n"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics()[0].message.find("no faces"), std::string::npos);
}

TEST(ObjIo, EmptyFileIsAnError) { EXPECT_FALSE(load_obj(write_temp("empty.obj", "")).ok()); }

TEST(ObjIo, OutOfRangeIndexIsAnError) {
  const Result<TriMesh> r =
      load_obj(write_temp("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"));
  EXPECT_FALSE(r.ok());
}

// load_obj itself is strict (not only import_mesh): tinyobjloader would drop the line face and
// wrap the index.
TEST(ObjIo, FaceWithTwoVerticesIsALocatedError) {
  const std::string path =
      write_temp("line_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n");
  const Result<TriMesh> r = load_obj(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics()[0].where.line, 5);
  EXPECT_EQ(r.diagnostics()[0].where.column, 1);
  EXPECT_NE(r.diagnostics()[0].message.find("face has 2 vertices"), std::string::npos);
}

TEST(ObjIo, IndexThatWouldWrapIsALocatedError) {
  const std::string path = write_temp("wrap.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967299\n");
  const Result<TriMesh> r = load_obj(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics()[0].where.line, 4);
  EXPECT_NE(r.diagnostics()[0].message.find("beyond the 32-bit range"), std::string::npos);
}

TEST(ObjIo, DeviceIsRefused) {
  const Result<TriMesh> r = load_obj("/dev/zero");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics()[0].message, "is a character device, not a regular file");
}

}  // namespace
}  // namespace softplan
