// import_mesh: every supported format loads the same 1 m cube to the same triangles, and every
// broken file is an error located at the file (and at line:column for the line-based formats).

#include "geometry/mesh_import.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <set>
#include <string>
#include <system_error>
#include <thread>
#include <tuple>
#include <vector>

#include "geometry/measures.hpp"
#include "geometry/mesh_import_helpers.hpp"
#include "geometry/mesh_repair.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using mesh_test::all_messages;
using mesh_test::expect_error;
using mesh_test::expect_error_at;
using mesh_test::fixture;
using mesh_test::import_promptly;
using mesh_test::scratch_dir;
using mesh_test::write_file;

// A triangle as a set element: its three corners rounded to 1e-6 m and sorted, plus the sign of
// a·(b×c) (its orientation about the origin; the cube is centred there, so never zero).
using Corner = std::array<std::int64_t, 3>;
using TriangleKey = std::tuple<Corner, Corner, Corner, int>;

Corner rounded(const Vec3& p) {
  return {std::llround(p.x * 1e6), std::llround(p.y * 1e6), std::llround(p.z * 1e6)};
}

std::multiset<TriangleKey> triangle_set(const TriMesh& mesh) {
  std::multiset<TriangleKey> out;
  for (const Face& f : mesh.faces) {
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(f[0])];
    const Vec3& b = mesh.vertices[static_cast<std::size_t>(f[1])];
    const Vec3& c = mesh.vertices[static_cast<std::size_t>(f[2])];
    std::array<Corner, 3> corners{rounded(a), rounded(b), rounded(c)};
    std::sort(corners.begin(), corners.end());
    const double orientation = dot(a, cross(b, c));
    out.insert(
        {corners[0], corners[1], corners[2], orientation > 0 ? 1 : (orientation < 0 ? -1 : 0)});
  }
  return out;
}

// The cube as the OBJ fixture writes it, built here so the reference does not depend on a loader.
std::multiset<TriangleKey> reference_cube() {
  TriMesh cube;
  cube.vertices = {{-0.5, -0.5, -0.5}, {0.5, -0.5, -0.5}, {0.5, 0.5, -0.5}, {-0.5, 0.5, -0.5},
                   {-0.5, -0.5, 0.5},  {0.5, -0.5, 0.5},  {0.5, 0.5, 0.5},  {-0.5, 0.5, 0.5}};
  cube.faces = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
  return triangle_set(cube);
}

void expect_unit_cube(const std::string& file) {
  SCOPED_TRACE(file);
  Result<TriMesh> r = import_mesh(fixture(file));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  TriMesh mesh = std::move(r).value();
  ASSERT_EQ(mesh.faces.size(), 12u);
  const std::size_t before = mesh.vertices.size();
  const std::size_t welded = weld_vertices(mesh, default_weld_tolerance(mesh));
  EXPECT_EQ(before - welded, mesh.vertices.size()) << "welded count = vertices removed";
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.faces.size(), 12u);
  EXPECT_NEAR(signed_volume(mesh), 1.0, 1e-6);
  const Aabb box = bounding_box(mesh.vertices);
  for (const double lo : {box.min.x, box.min.y, box.min.z}) EXPECT_NEAR(lo, -0.5, 1e-6);
  for (const double hi : {box.max.x, box.max.y, box.max.z}) EXPECT_NEAR(hi, 0.5, 1e-6);
  const std::multiset<TriangleKey> got = triangle_set(mesh);
  EXPECT_EQ(got, reference_cube());
  EXPECT_EQ(got.size(), 12u);
  for (const TriangleKey& key : got) EXPECT_EQ(std::get<3>(key), 1) << "every face wound outward";
}

TEST(MeshImport, SupportedExtensionsAreTheDocumentedOnes) {
  const auto supported = supported_mesh_extensions();
  const std::vector<std::string_view> got(supported.begin(), supported.end());
  EXPECT_EQ(got, (std::vector<std::string_view>{".obj", ".stl", ".ply", ".off", ".dae", ".gltf",
                                                ".glb"}));
}

TEST(MeshImport, ReferenceCubeIsTwelveOutwardTriangles) {
  const std::multiset<TriangleKey> cube = reference_cube();
  EXPECT_EQ(cube.size(), 12u);
  EXPECT_EQ(std::set<TriangleKey>(cube.begin(), cube.end()).size(), 12u);
  for (const TriangleKey& key : cube) EXPECT_EQ(std::get<3>(key), 1);
}

TEST(MeshImport, ObjCube) { expect_unit_cube("cube.obj"); }
TEST(MeshImport, AsciiStlCube) { expect_unit_cube("cube_ascii.stl"); }
TEST(MeshImport, BinaryStlCube) { expect_unit_cube("cube_binary.stl"); }
TEST(MeshImport, PlyCube) { expect_unit_cube("cube.ply"); }
TEST(MeshImport, OffCube) { expect_unit_cube("cube.off"); }
TEST(MeshImport, ColladaCube) { expect_unit_cube("cube.dae"); }
TEST(MeshImport, GltfCube) { expect_unit_cube("cube.gltf"); }
TEST(MeshImport, GlbCube) { expect_unit_cube("cube.glb"); }
TEST(MeshImport, CentimetreZUpColladaCube) { expect_unit_cube("cube_cm_zup.dae"); }

TEST(MeshImport, ObjKeepsTheFileNumberingAndHasNoNotice) {
  const Result<TriMesh> r = import_mesh(fixture("cube.obj"));
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.diagnostics().empty()) << all_messages(r.diagnostics());
  ASSERT_EQ(r->vertices.size(), 8u);
  EXPECT_EQ(r->vertices[0].x, -0.5);
  EXPECT_EQ(r->vertices[6].z, 0.5);
  EXPECT_EQ(r->faces[0], (Face{0, 3, 2}));
  EXPECT_EQ(r->faces[11], (Face{1, 6, 5}));
}

TEST(MeshImport, StlSoupIsNotWeldedByTheImporter) {
  // "Nothing is welded or repaired here": 12 facets = 36 corners.
  for (const char* file : {"cube_ascii.stl", "cube_binary.stl"}) {
    const Result<TriMesh> r = import_mesh(fixture(file));
    ASSERT_TRUE(r.ok()) << file;
    EXPECT_EQ(r->vertices.size(), 36u) << file;
  }
}

TEST(MeshImport, UnitAndUpAxisOfColladaAreReportedAsANotice) {
  const std::string path = fixture("cube_cm_zup.dae");
  const Result<TriMesh> r = import_mesh(path);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_EQ(r.diagnostics().size(), 1u) << all_messages(r.diagnostics());
  const Diagnostic& notice = r.diagnostics()[0];
  EXPECT_EQ(notice.severity, Severity::kNotice);
  EXPECT_EQ(notice.where.file, path);
  EXPECT_NE(notice.message.find("root transform"), std::string::npos) << notice.message;
  EXPECT_NE(notice.message.find("scales by 0.01"), std::string::npos) << notice.message;
  EXPECT_NE(notice.message.find("up axis to +y"), std::string::npos) << notice.message;
  // The metre cube.dae needs no transform: no notice.
  const Result<TriMesh> plain = import_mesh(fixture("cube.dae"));
  ASSERT_TRUE(plain.ok());
  EXPECT_TRUE(plain.diagnostics().empty()) << all_messages(plain.diagnostics());
}

TEST(MeshImport, ExtensionIsCaseInsensitive) {
  const std::string path = (scratch_dir() / "UPPER.OBJ").string();
  fs::copy_file(fixture("cube.obj"), path, fs::copy_options::overwrite_existing);
  const Result<TriMesh> r = import_mesh(path);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->faces.size(), 12u);
}

TEST(MeshImport, ObjFaceCornerFormsAndRelativeIndices) {
  const std::string path = write_file("corners.obj",
                                      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\n"
                                      "f 1/1 2/1 3/1\nf 1//1 2//1 4//1\nf 1/1/1 3/1/1 4/1/1\n"
                                      "f -3 -2 -1\n");
  const Result<TriMesh> r = import_mesh(path);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_EQ(r->faces.size(), 4u);
  EXPECT_EQ(r->faces[3], (Face{1, 2, 3}));
}

TEST(MeshImport, CrlfAndTabsKeepColumnsRight) {
  const std::string path =
      write_file("crlf.obj", "v 0 0 0\r\nv\t1\t0\t0\r\nv 0 1 0\r\nf 1 2 3\r\nv 0\tqq 0\r\n");
  expect_error_at(import_mesh(path), path, 5, 5, "vertex: 'qq' is not a number");
  const std::string good =
      write_file("crlf_good.obj", "v 0 0 0\r\nv\t1\t0\t0\r\nv 0 1 0\r\nf 1 2 3\r\n");
  const Result<TriMesh> r = import_mesh(good);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->vertices[1].x, 1.0);
}

// ---- errors -------------------------------------------------------------------------------

TEST(MeshImport, MissingFile) {
  const std::string path = (scratch_dir() / "does_not_exist.stl").string();
  expect_error_at(import_mesh(path), path, 0, 0, "cannot open mesh file (missing or unreadable)");
}

TEST(MeshImport, UnknownExtensionListsTheSupportedOnes) {
  const std::string path = write_file("points.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  expect_error_at(import_mesh(path), path, 0, 0,
                  "unknown mesh format '.xyz' (supported: .obj, .stl, .ply, .off, .dae, .gltf, "
                  ".glb)");
}

TEST(MeshImport, FileWithoutExtension) {
  const std::string path = write_file("no_extension", "v 0 0 0\n");
  expect_error_at(import_mesh(path), path, 0, 0, "unknown mesh format '' (supported: .obj");
}

constexpr const char* kTriangleObjHead = "v 0 0 0\n";

TEST(MeshImport, ObjNanCoordinateAtLineAndColumn) {
  const std::string path =
      write_file("nan.obj", std::string(kTriangleObjHead) + "v 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  expect_error_at(import_mesh(path), path, 2, 5, "vertex: 'nan' is not finite");
}

TEST(MeshImport, ObjInfinityAtLineAndColumn) {
  const std::string path =
      write_file("inf.obj", "# comment\nv 0 0 0\nv 1 0 0\nv 0 1 -inf\nf 1 2 3\n");
  expect_error_at(import_mesh(path), path, 4, 7, "vertex: '-inf' is not finite");
}

TEST(MeshImport, ObjWordCoordinateAtLineAndColumn) {
  const std::string path =
      write_file("word.obj", std::string(kTriangleObjHead) + "v 0 abc 0\nv 0 1 0\nf 1 2 3\n");
  expect_error_at(import_mesh(path), path, 2, 5, "vertex: 'abc' is not a number");
}

TEST(MeshImport, ObjNumberWithTrailingGarbage) {
  // A parser reading a prefix would take 1.5 and carry on; the strict scan refuses the token.
  const std::string path = write_file("trailing.obj", "v 0 0 0\nv 1.5x 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_error_at(import_mesh(path), path, 2, 3, "vertex: '1.5x' is not a number");
}

TEST(MeshImport, ObjOverflowingCoordinate) {
  const std::string path =
      write_file("overflow.obj", std::string(kTriangleObjHead) + "v 1e400 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_error_at(import_mesh(path), path, 2, 3, "vertex: '1e400' overflows a double");
}

TEST(MeshImport, ObjHugeCoordinate) {
  const std::string path =
      write_file("huge.obj", std::string(kTriangleObjHead) + "v 0 0 2e15\nv 0 1 0\nf 1 2 3\n");
  expect_error_at(import_mesh(path), path, 2, 7, "vertex: '2e15' exceeds 1e15 in magnitude");
}

TEST(MeshImport, ObjUnderflowingCoordinateIsZeroNotAnOverflow) {
  // 1e-400 is below the smallest subnormal: it rounds to 0, a perfectly finite coordinate.
  // Rejecting it as "overflows a double" would be wrong (and misleading).
  const std::string path = write_file("underflow.obj", "v 0 0 0\nv 1 1e-400 0\nv 0 1 0\nf 1 2 3\n");
  const Result<TriMesh> r = import_mesh(path);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->vertices[1].y, 0.0);
}

TEST(MeshImport, ObjTooFewCoordinates) {
  const std::string path = write_file("short_vertex.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n");
  const Diagnostic d = expect_error(import_mesh(path));
  EXPECT_EQ(d.where.file, path);
  EXPECT_EQ(d.where.line, 2);
  EXPECT_NE(d.message.find("vertex needs 3 numbers, has 2"), std::string::npos) << d.message;
}

TEST(MeshImport, ObjFaceWithTwoVertices) {
  const std::string path =
      write_file("line_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n");
  expect_error_at(import_mesh(path), path, 5, 1, "face has 2 vertices; a face needs at least 3");
}

TEST(MeshImport, ObjFaceWithAWordIndex) {
  const std::string path = write_file("word_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 two 3\n");
  expect_error_at(import_mesh(path), path, 4, 5, "face: 'two' is not a vertex index");
}

TEST(MeshImport, ObjFaceWithIndexZero) {
  const std::string path = write_file("zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  expect_error_at(import_mesh(path), path, 4, 3, "face: '0' is not a vertex index");
}

TEST(MeshImport, ObjIndexOutOfRangeIsAnErrorAtTheFile) {
  const std::string path =
      write_file("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  const Diagnostic d = expect_error(import_mesh(path));
  EXPECT_EQ(d.where.file, path);
  EXPECT_NE(d.message.find("uses vertex"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("3 vertices"), std::string::npos) << d.message;
}

TEST(MeshImport, ObjNegativeIndexOutOfRange) {
  const std::string path =
      write_file("bad_relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
  const Diagnostic d = expect_error(import_mesh(path));
  EXPECT_EQ(d.where.file, path);
  EXPECT_NE(d.message.find("uses vertex"), std::string::npos) << d.message;
}

TEST(MeshImport, ObjIndexOutOfRangeIsLocatedAtItsLineAndColumn) {
  // docs/scene-format.md, "Meshes from files": for OBJ, ASCII STL, OFF and ASCII PLY the errors
  // (the list includes "an index out of range") are located at the line and column.
  const std::string path =
      write_file("bad_index_located.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  const Diagnostic d = expect_error(import_mesh(path));
  EXPECT_EQ(d.where.file, path);
  EXPECT_EQ(d.where.line, 5) << d.to_string();
  EXPECT_EQ(d.where.column, 7) << d.to_string();
}

TEST(MeshImport, ObjWithoutFaces) {
  const std::string path = write_file("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  expect_error_at(import_mesh(path), path, 0, 0, "no faces");
}

TEST(MeshImport, EmptyObj) {
  const std::string path = write_file("empty.obj", "");
  expect_error_at(import_mesh(path), path, 0, 0, "no faces");
}

TEST(MeshImport, AsciiStlWordInAVertex) {
  const std::string path = write_file("word.stl",
                                      "solid broken\n"
                                      "  facet normal 0 0 1\n"
                                      "    outer loop\n"
                                      "      vertex 0 0 0\n"
                                      "      vertex 1 zero 0\n"
                                      "      vertex 0 1 0\n"
                                      "    endloop\n"
                                      "  endfacet\n"
                                      "endsolid broken\n");
  expect_error_at(import_mesh(path), path, 5, 16, "vertex: 'zero' is not a number");
}

TEST(MeshImport, AsciiStlNanInANormal) {
  const std::string path = write_file("nan_normal.stl",
                                      "solid broken\n"
                                      "facet normal 0 nan 1\n"
                                      "outer loop\n"
                                      "vertex 0 0 0\n"
                                      "vertex 1 0 0\n"
                                      "vertex 0 1 0\n"
                                      "endloop\n"
                                      "endfacet\n"
                                      "endsolid broken\n");
  expect_error_at(import_mesh(path), path, 2, 16, "facet normal: 'nan' is not finite");
}

TEST(MeshImport, OffFaceWithTwoVertices) {
  const std::string path = write_file("line_face.off",
                                      "OFF\n"
                                      "3 2 0\n"
                                      "0 0 0\n"
                                      "1 0 0\n"
                                      "0 1 0\n"
                                      "3 0 1 2\n"
                                      "2 0 1\n");
  expect_error_at(import_mesh(path), path, 7, 1, "face has 2 vertices; a face needs at least 3");
}

TEST(MeshImport, OffWordCoordinate) {
  const std::string path = write_file("word.off",
                                      "OFF\n"
                                      "# a comment line is skipped, but counted\n"
                                      "3 1 0\n"
                                      "0 0 0\n"
                                      "1 0 x\n"
                                      "0 1 0\n"
                                      "3 0 1 2\n");
  expect_error_at(import_mesh(path), path, 5, 5, "vertex: 'x' is not a number");
}

TEST(MeshImport, OffCountsOnTheHeaderLine) {
  const std::string path = write_file("inline_counts.off",
                                      "OFF 3 1 0\n"
                                      "0 0 0\n"
                                      "1 0 0\n"
                                      "0 1 nan\n"
                                      "3 0 1 2\n");
  expect_error_at(import_mesh(path), path, 4, 5, "vertex: 'nan' is not finite");
}

TEST(MeshImport, OffEndsInsideItsVertexList) {
  const std::string path = write_file("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  const Diagnostic d = expect_error(import_mesh(path));
  EXPECT_EQ(d.where.file, path);
  EXPECT_NE(d.message.find("OFF file ends inside its vertex list"), std::string::npos) << d.message;
}

TEST(MeshImport, AsciiPlyNanInAVertex) {
  const std::string path = write_file("nan.ply",
                                      "ply\n"
                                      "format ascii 1.0\n"
                                      "element vertex 3\n"
                                      "property float x\n"
                                      "property float y\n"
                                      "property float z\n"
                                      "element face 1\n"
                                      "property list uchar int vertex_indices\n"
                                      "end_header\n"
                                      "0 0 0\n"
                                      "1 0 0\n"
                                      "0 nan 0\n"
                                      "3 0 1 2\n");
  expect_error_at(import_mesh(path), path, 12, 3, "vertex: 'nan' is not finite");
}

// Found by fuzz_obj: a garbled property line made Assimp read the body with two coordinates a
// vertex and abort inside its triangulation (an ai_assert). The header is checked first now.
TEST(MeshImport, AsciiPlyGarbledHeaderLineIsLocated) {
  const std::string path = write_file("garbled.ply",
                                      "ply\n"
                                      "format ascii 1.0\n"
                                      "element vertex 3\n"
                                      "property float x\n"
                                      "propexty float y\n"
                                      "property float z\n"
                                      "element face 1\n"
                                      "property list uchar int vertex_indices\n"
                                      "end_header\n"
                                      "0 0 0\n"
                                      "1 0 0\n"
                                      "0 1 0\n"
                                      "3 0 1 2\n");
  expect_error_at(import_mesh(path), path, 5, 1, "unexpected PLY header line 'propexty...'");
}

TEST(MeshImport, AsciiPlyRowLongerThanItsHeaderSays) {
  const std::string path = write_file("long_row.ply",
                                      "ply\n"
                                      "format ascii 1.0\n"
                                      "element vertex 3\n"
                                      "property float x\n"
                                      "property float y\n"
                                      "property float z\n"
                                      "element face 1\n"
                                      "property list uchar int vertex_indices\n"
                                      "end_header\n"
                                      "0 0 0\n"
                                      "1 0 0 7\n"
                                      "0 1 0\n"
                                      "3 0 1 2\n");
  expect_error_at(import_mesh(path), path, 11, 7,
                  "vertex row has 4 numbers; the header describes 3");
}

TEST(MeshImport, AsciiPlyFaceWithTwoVertices) {
  const std::string path = write_file("line_face.ply",
                                      "ply\n"
                                      "format ascii 1.0\n"
                                      "element vertex 3\n"
                                      "property float x\n"
                                      "property float y\n"
                                      "property float z\n"
                                      "element face 1\n"
                                      "property list uchar int vertex_indices\n"
                                      "end_header\n"
                                      "0 0 0\n"
                                      "1 0 0\n"
                                      "0 1 0\n"
                                      "2 0 1\n");
  expect_error_at(import_mesh(path), path, 13, 1, "face has 2 vertices; a face needs at least 3");
}

// Binary STL: 80-byte header (not starting with "solid"), uint32 count, then per facet a normal,
// three vertices (12 little-endian float32) and a 2-byte attribute.
std::string binary_stl(const std::vector<std::array<float, 12>>& facets) {
  std::string bytes(80, '\0');
  std::memcpy(bytes.data(), "binary test file", 16);
  const auto count = static_cast<std::uint32_t>(facets.size());
  for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((count >> (8 * k)) & 0xffU));
  for (const auto& facet : facets) {
    for (const float value : facet) {
      std::uint32_t bits = 0;
      std::memcpy(&bits, &value, sizeof bits);
      for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((bits >> (8 * k)) & 0xffU));
    }
    bytes.append(2, '\0');
  }
  return bytes;
}

TEST(MeshImport, BinaryStlTriangleLoads) {
  // The writer above is right: a clean facet loads as one triangle at the given corners.
  const std::string path =
      write_file("one_facet.stl", binary_stl({{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}}));
  const Result<TriMesh> r = import_mesh(path);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_EQ(r->faces.size(), 1u);
  ASSERT_EQ(r->vertices.size(), 3u);
  EXPECT_EQ(r->vertices[1].x, 1.0);
  EXPECT_EQ(r->vertices[2].y, 1.0);
}

TEST(MeshImport, BinaryStlNanCoordinate) {
  const float nan = std::nanf("");
  const std::string path = write_file(
      "nan_binary.stl",
      binary_stl({{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 0, 0, 0, 1, nan, 0, 0, 1, 0}}));
  const Diagnostic d = expect_error(import_mesh(path));
  EXPECT_EQ(d.where.file, path);
  EXPECT_NE(d.message.find("vertex 4 has a non-finite coordinate"), std::string::npos) << d.message;
}

TEST(MeshImport, BinaryStlStartingWithSolidIsStillBinary) {
  // Some exporters put "solid" in the binary header; the size (84 + 50·count) tells them apart.
  std::string bytes = binary_stl({{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}});
  std::memcpy(bytes.data(), "solid exported", 14);
  const std::string path = write_file("solid_binary.stl", bytes);
  const Result<TriMesh> r = import_mesh(path);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->faces.size(), 1u);
}

TEST(MeshImport, TruncatedBinaryStl) {
  std::string bytes =
      binary_stl({{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 1, 0}});
  bytes.resize(84 + 50 + 20);  // the second facet cut short
  const std::string path = write_file("truncated.stl", bytes);
  expect_error_at(import_mesh(path), path, 0, 0,
                  "binary STL header counts 2 triangles, so the file should be 84 + 50·2 = 184 "
                  "bytes; it is 154 (30 bytes short: truncated?)");
}

TEST(MeshImport, BinaryStlCountingBillionsOfTrianglesIsRefusedWithoutReadingThem) {
  std::string bytes = binary_stl({{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}});
  for (int k = 0; k < 4; ++k) bytes[80 + k] = '\xff';
  const std::string path = write_file("count_4g.stl", bytes);
  expect_error_at(import_mesh(path), path, 0, 0,
                  "counts 4294967295 triangles, so the file should be 84 + 50·4294967295 = "
                  "214748364834 bytes; it is 134 (214748364700 bytes short");
}

TEST(MeshImport, BinaryStlWithBytesPastItsTrianglesOrShorterThanItsHeader) {
  const std::string path =
      write_file("long.stl", binary_stl({{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}}) + "junk");
  expect_error_at(import_mesh(path), path, 0, 0, "it is 138 (4 bytes too many)");
  const std::string tiny = write_file("tiny.stl", std::string(40, '\0'));
  expect_error_at(import_mesh(tiny), tiny, 0, 0,
                  "binary STL is 40 bytes, shorter than its 84-byte header");
}

TEST(MeshImport, AsciiStlWithoutFacets) {
  const std::string path = write_file("no_facets.stl", "solid nothing\nendsolid nothing\n");
  const Diagnostic d = expect_error(import_mesh(path));
  EXPECT_EQ(d.where.file, path);
  EXPECT_EQ(d.where.line, 0);
}

TEST(MeshImport, OffWithoutFaces) {
  const std::string path = write_file("no_faces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  const Diagnostic d = expect_error(import_mesh(path));
  EXPECT_EQ(d.where.file, path);
}

// ---- input bounds: files that are no regular file, indices that would wrap -------

TEST(MeshImport, FifoIsRefusedWithoutOpeningIt) {
  for (const std::string name : {"fifo.obj", "fifo.stl", "fifo.ply", "fifo.xyz"}) {
    const std::string path = (scratch_dir() / name).string();
    ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0) << path;
    expect_error_at(import_promptly(path, path), path, 0, 0, "is a FIFO, not a regular file");
  }
}

TEST(MeshImport, DevicesAndDirectoriesAreRefused) {
  expect_error_at(import_promptly("/dev/zero"), "/dev/zero", 0, 0,
                  "is a character device, not a regular file");
  expect_error_at(import_promptly("/dev/urandom"), "/dev/urandom", 0, 0,
                  "is a character device, not a regular file");
  const std::string dir = (scratch_dir() / "folder.obj").string();
  fs::create_directories(dir);
  expect_error_at(import_promptly(dir), dir, 0, 0, "is a directory, not a regular file");
}

TEST(MeshImport, OversizeFileIsRefused) {
  const std::string path = write_file("over_limit.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ::setenv("SOFTPLAN_MAX_MESH_BYTES", "16", 1);
  const Result<TriMesh> r = import_mesh(path);
  ::unsetenv("SOFTPLAN_MAX_MESH_BYTES");
  expect_error_at(r, path, 0, 0, "more than the 16 bytes limit for a mesh");
}

TEST(MeshImport, ObjIndexBeyond32BitsIsAnErrorNotAWrap) {
  // 2^32 + 1 wraps to 1 in 32 bits; 2^31 to a negative index.
  for (const std::string index :
       {"4294967297", "2147483648", "-2147483649", "99999999999999999999"}) {
    const std::string path =
        write_file("wrap.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 " + index + "\n");
    expect_error_at(import_mesh(path), path, 4, 7, "holds an index beyond the 32-bit range");
  }
}

TEST(MeshImport, ObjTextureAndNormalIndicesAreChecked) {
  const std::string path =
      write_file("normal_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n");
  expect_error_at(import_mesh(path), path, 5, 13, "face uses normal 2 but 1 normal is defined");
  const std::string word = write_file("vt_word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2 3\n");
  expect_error_at(import_mesh(word), word, 4, 3, "face: '1/x' is not a vertex index");
}

TEST(MeshImport, OffIndexOutOfRangeIsAnErrorNotClamped) {
  const std::string path =
      write_file("off_index.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  expect_error_at(import_mesh(path), path, 7, 7,
                  "face uses vertex 3 but 3 vertices are defined (indices count from 0)");
  const std::string negative =
      write_file("off_negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n");
  expect_error_at(import_mesh(negative), negative, 6, 5, "face uses vertex -1");
}

TEST(MeshImport, PlyIndexThatWouldWrapOrTruncate) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  const std::string wraps = write_file("wraps.ply", head + "3 0 1 4294967298\n");
  expect_error_at(import_mesh(wraps), wraps, 13, 7, "face uses vertex 4294967298");
  const std::string fraction = write_file("fraction.ply", head + "3 0 1 1.5\n");
  expect_error_at(import_mesh(fraction), fraction, 13, 7, "face: '1.5' is not a vertex index");
  // However the format line is spaced, the file is checked as ASCII.
  std::string spaced = head;
  spaced.replace(spaced.find("format ascii"), 12, "format\tascii");
  const std::string nan_path =
      write_file("spaced.ply", spaced.substr(0, spaced.size() - 6) + "0 nan 0\n3 0 1 2\n");
  expect_error_at(import_mesh(nan_path), nan_path, 12, 3, "vertex: 'nan' is not finite");
}

TEST(MeshImport, AsciiStlFacetWithoutThreeVertices) {
  const std::string path = write_file("four.stl",
                                      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                      "vertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\nendloop\n"
                                      "endfacet\nendsolid s\n");
  expect_error_at(import_mesh(path), path, 9, 1,
                  "facet has 4 vertices; an STL facet needs exactly 3");
}

TEST(MeshImport, AsciiStlLineThatIsNoStlIsLocated) {
  // Found by fuzz_obj: Assimp skipped the unknown first word, read "vertex 5 q 0" as a fourth
  // vertex (q as 0) and leaked its face list when it then gave up on the facet.
  const std::string path =
      write_file("stray_word.stl",
                 "solid s\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 0\n"
                 "\xe8   vertex 5 q 0\n   vertex 1 1 0\n  endloop\n endfacet\nendsolid s\n");
  expect_error_at(import_mesh(path), path, 6, 1, "unexpected '\xe8' in an ASCII STL file");
  const std::string extra =
      write_file("extra_field.stl",
                 "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0 endloop\nvertex 1 0 0\n"
                 "vertex 0 1 0\nendloop\nendfacet\nendsolid s\n");
  expect_error_at(import_mesh(extra), extra, 4, 1, "'vertex' line has 5 fields; expected 4");
  const std::string outer =
      write_file("outer.stl",
                 "solid s\nfacet normal 0 0 1\nouter space\nvertex 0 0 0\nvertex 1 0 0\n"
                 "vertex 0 1 0\nendloop\nendfacet\nendsolid s\n");
  expect_error_at(import_mesh(outer), outer, 3, 1, "expected 'outer loop'");
}

TEST(MeshImport, IndentedAsciiStlIsCheckedToo) {
  // Assimp skips blanks before `solid`: such a file is ASCII, and its words are errors at their
  // line and column.
  const std::string path = write_file("indented.stl",
                                      "   solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                      "vertex 1 0 0\nvertex 0 one 0\nendloop\nendfacet\n"
                                      "endsolid s\n");
  expect_error_at(import_mesh(path), path, 6, 10, "vertex: 'one' is not a number");
}

TEST(MeshImport, GarbageColladaIsAParseError) {
  // The tag is never closed: the COLLADA scanner (collada_check.hpp) finds it before Assimp.
  const std::string path = write_file("garbage.dae", "<COLLADA><unclosed");
  expect_error_at(import_mesh(path), path, 1, 10, "COLLADA: a malformed tag");
  const std::string unparsable = write_file("unparsable.dae", "<COLLADA><a></b></COLLADA>");
  const Diagnostic d = expect_error(import_mesh(unparsable));
  EXPECT_EQ(d.where.file, unparsable);
  EXPECT_NE(d.message.find("cannot parse mesh"), std::string::npos) << d.message;
}

// ---- PLY held to its format before Assimp reads it (ply_check.hpp) --------------------------

// A tetrahedron as binary PLY: float32 x y z per vertex (plus a double and a uchar Assimp must
// step over), uchar count and int32 indices per face, in the given byte order.
constexpr std::array<std::array<float, 3>, 4> kTetraVertices{
    {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
constexpr std::array<std::array<std::int32_t, 3>, 4> kTetraFaces{
    {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};

void append_bytes(std::string& out, std::uint64_t bits, int size, bool big_endian) {
  for (int k = 0; k < size; ++k) {
    const int shift = 8 * (big_endian ? size - 1 - k : k);
    out.push_back(static_cast<char>((bits >> shift) & 0xffU));
  }
}

std::string binary_ply(bool big_endian,
                       const std::array<std::array<std::int32_t, 3>, 4>& faces = kTetraFaces) {
  std::string out = std::string("ply\nformat ") +
                    (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nproperty double quality\nproperty uchar red\n"
                    "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : kTetraVertices) {
    for (const float c : v) {
      std::uint32_t bits = 0;
      std::memcpy(&bits, &c, sizeof bits);
      append_bytes(out, bits, 4, big_endian);
    }
    append_bytes(out, 0x3ff0000000000000U, 8, big_endian);  // quality 1.0
    out.push_back('\x7f');
  }
  for (const auto& f : faces) {
    out.push_back('\x03');
    for (const std::int32_t i : f) append_bytes(out, static_cast<std::uint32_t>(i), 4, big_endian);
  }
  return out;
}

TEST(MeshImport, BinaryPlyLoadsInBothByteOrders) {
  for (const bool big : {false, true}) {
    const std::string path = write_file(big ? "big.ply" : "little.ply", binary_ply(big));
    const Result<TriMesh> r = import_mesh(path);
    ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
    ASSERT_EQ(r->faces.size(), 4u);
    ASSERT_EQ(r->vertices.size(), 4u);
    EXPECT_EQ(r->vertices[3].z, 1.0);
    EXPECT_NEAR(signed_volume(r.value()), 1.0 / 6.0, 1e-12);
  }
}

TEST(MeshImport, BinaryPlyWithWindowsLineEndsInItsHeader) {
  std::string bytes = binary_ply(false);
  const std::size_t body = bytes.find("end_header\n") + 11;
  std::string header = bytes.substr(0, body);
  for (std::size_t at = header.find('\n'); at != std::string::npos; at = header.find('\n', at + 2))
    header.insert(at, "\r");
  const std::string path = write_file("crlf_binary.ply", header + bytes.substr(body));
  const Result<TriMesh> r = import_mesh(path);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_EQ(r->vertices.size(), 4u);
  EXPECT_EQ(r->vertices[3].z, 1.0);
  EXPECT_NEAR(signed_volume(r.value()), 1.0 / 6.0, 1e-12);
}

TEST(MeshImport, TruncatedBinaryPlyNamesTheRow) {
  std::string bytes = binary_ply(false);
  bytes.resize(bytes.size() - 7);  // the last face loses its last index and part of another
  const std::string path = write_file("cut.ply", bytes);
  const std::size_t last_face = bytes.find("end_header\n") + 11 + 4 * 21 + 3 * 13;
  expect_error_at(import_mesh(path), path, 0, 0,
                  "binary PLY element 'face' row 3 of 4 (from byte " + std::to_string(last_face) +
                      "): the file ends inside this row");
}

TEST(MeshImport, BinaryPlyIndexPastTheVertexList) {
  auto faces = kTetraFaces;
  faces[2][1] = 7;
  const std::string path = write_file("wild.ply", binary_ply(true, faces));
  expect_error_at(import_mesh(path), path, 0, 0, "face uses vertex 7 of a file with 4");
  faces[2][1] = -1;
  const std::string negative = write_file("negative.ply", binary_ply(false, faces));
  expect_error_at(import_mesh(negative), negative, 0, 0, "face uses vertex -1 of a file with 4");
}

TEST(MeshImport, BinaryPlyNonFiniteCoordinate) {
  std::string bytes = binary_ply(false);
  const std::size_t body = bytes.find("end_header\n") + 11;
  const std::size_t vertex_2 = body + 2 * 21;  // 21 bytes a vertex
  for (std::size_t k = 0; k < 4; ++k) bytes[vertex_2 + 4 + k] = "\x00\x00\xc0\x7f"[k];  // y: NaN
  const std::string path = write_file("nan_binary.ply", bytes);
  expect_error_at(import_mesh(path), path, 0, 0,
                  "element 'vertex' row 2 of 4 (from byte " + std::to_string(vertex_2) +
                      "): coordinate y is not finite or exceeds 1e15");
}

// Found by fuzz_obj (scripts/fuzz.sh): a NUL inside the format line sent Assimp 5.2's PLY reader
// into an endless loop. The bytes are the fuzzer's, less its format byte.
TEST(MeshImport, PlyHeaderWithAControlByteIsRefusedPromptly) {
  using namespace std::string_literals;
  const std::string bytes = "ply\nformat ascii\0 1.0\nelement vertex 4\nproperty float x\n"s +
                            "property float y\nproperty float z\nelement face 1\n";
  const std::string path = write_file("nul.ply", bytes);
  expect_error_at(import_promptly(path), path, 2, 13,
                  "PLY header holds the byte 0x00, which is not text");
}

TEST(MeshImport, PlyHeaderProblemsAreLocated) {
  const std::string start = "ply\nformat binary_little_endian 1.0\n";
  struct Case {
    std::string text;
    int line;
    int column;
    std::string fragment;
  };
  const std::vector<Case> cases{
      {"plyx\n", 1, 1, "a PLY file starts with a line 'ply'"},
      {"ply\nformat utf8 1.0\nend_header\n", 2, 8, "unknown PLY encoding 'utf8'"},
      {"ply\nformat ascii 2.0\nend_header\n", 2, 14, "PLY version '2.0' (only 1.0 exists)"},
      {"ply\nelement vertex 0\nend_header\n", 3, 1, "PLY header has no format line"},
      {start + "property float x\n", 3, 1, "a PLY property line before any element line"},
      {start + "element vertex -4\n", 3, 16, "bad element count '-4'"},
      {start + "element vertex 3000000000\n", 3, 16, "bad element count '3000000000'"},
      {start + "element vertex 1\nproperty real x\n", 4, 10, "unknown PLY type 'real'"},
      {start + "element face 1\nproperty list float int vertex_indices\n", 4, 15,
       "a PLY list count needs an integer type, not 'float'"},
      {start + "element vertex 1\nproperty float x\n", 4, 0,
       "PLY header has no end_header line in its first 64 KiB"},
      {start + "element vertex 1\nproperty float x\nend_header\n", 0, 0,
       "PLY vertex element has no property y"},
      // Assimp would write the second vertex element past the array sized by the first.
      {start + "element vertex 1\nproperty float x\nelement vertex 9\n", 5, 9,
       "a second PLY element 'vertex'"},
      {start + "element tristrips 1\n", 3, 9, "PLY triangle strips are not supported"},
      // 2^31 − 1 rows of nothing: free for the file, a long loop for the reader.
      {start + "element pad 2147483647\nelement vertex 1\n", 4, 1,
       "PLY element 'pad' has no properties"},
      {start + "element pad 5\nend_header\n", 4, 1, "PLY element 'pad' has no properties"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string path = write_file("header_" + std::to_string(k) + ".ply", cases[k].text);
    SCOPED_TRACE(cases[k].text);
    expect_error_at(import_mesh(path), path, cases[k].line, cases[k].column, cases[k].fragment);
  }
}

}  // namespace
}  // namespace softplan
