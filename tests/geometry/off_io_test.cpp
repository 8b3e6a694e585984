// read_off: what the format allows is read as written (comments and blank lines anywhere,
// polygons, keyword prefixes), what Assimp 5.2's reader would have misread or aborted on is a
// located error. Volumes and areas are compared with the analytic ones of a unit cube.
#include "geometry/off_io.hpp"

#include <gtest/gtest.h>

#include <string>

#include "geometry/measures.hpp"
#include "geometry/mesh_import.hpp"
#include "geometry/mesh_import_helpers.hpp"

namespace softplan {
namespace {

using mesh_test::expect_error;
using mesh_test::expect_error_at;
using mesh_test::write_file;

const std::string kCubeVertices =
    "-0.5 -0.5 -0.5\n0.5 -0.5 -0.5\n0.5 0.5 -0.5\n-0.5 0.5 -0.5\n"
    "-0.5 -0.5 0.5\n0.5 -0.5 0.5\n0.5 0.5 0.5\n-0.5 0.5 0.5\n";
// The six sides as outward quads.
const std::string kCubeQuads = "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

void expect_unit_cube(const Result<TriMesh>& r) {
  ASSERT_TRUE(r.ok()) << mesh_test::all_messages(r.diagnostics());
  EXPECT_EQ(r.value().vertices.size(), 8u);
  EXPECT_EQ(r.value().faces.size(), 12u);
  EXPECT_NEAR(signed_volume(r.value()), 1.0, 1e-12);  // outward winding kept: +1 m^3
  EXPECT_NEAR(surface_area(r.value()), 6.0, 1e-12);
}

TEST(OffIo, QuadCubeIsTriangulatedWithItsWinding) {
  expect_unit_cube(read_off(write_file("quads.off", "OFF\n8 6 12\n" + kCubeVertices + kCubeQuads)));
}

TEST(OffIo, CommentsAndBlankLinesInsideTheListsAreSkipped) {
  // Assimp 5.2 read each of these lines as a vertex or a face, shifting the rest.
  const std::string text = "# header comment\nOFF\n\n8 6 12  # counts\n# vertices\n" +
                           kCubeVertices.substr(0, 29) + "\n# half way\n\n" +
                           kCubeVertices.substr(29) + "# faces\n" + kCubeQuads;
  expect_unit_cube(read_off(write_file("commented.off", text)));
}

TEST(OffIo, CountsWithoutEdgesOrKeywordAndPrefixedKeywords) {
  expect_unit_cube(read_off(write_file("two_counts.off", "8 6\n" + kCubeVertices + kCubeQuads)));
  // COFF carries a colour after x y z, NOFF a normal: read past, positions kept.
  std::string coloured;
  for (std::size_t at = 0, next = 0; (next = kCubeVertices.find('\n', at)) != std::string::npos;
       at = next + 1) {
    coloured += kCubeVertices.substr(at, next - at) + " 255 0 0 255\n";
  }
  expect_unit_cube(read_off(write_file("colour.off", "COFF 8 6 0\n" + coloured + kCubeQuads)));
}

TEST(OffIo, FaceOfMoreThanNineCornersIsKept) {
  // A decagon (Assimp 5.2 dropped faces over 9 corners without a word).
  std::string text = "OFF\n10 1 0\n";
  for (int k = 0; k < 10; ++k) {
    const double a = 2.0 * 3.141592653589793 * k / 10.0;
    text += std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  text += "10 0 1 2 3 4 5 6 7 8 9\n";
  const Result<TriMesh> r = read_off(write_file("decagon.off", text));
  ASSERT_TRUE(r.ok()) << mesh_test::all_messages(r.diagnostics());
  EXPECT_EQ(r.value().faces.size(), 8u);
}

TEST(OffIo, ControlByteIsLocated) {
  const std::string path =
      write_file("nul.off", std::string("OFF\n3 1 0\n0 0 0\n1 0\0 0\n0 1 0\n3 0 1 2\n", 36));
  expect_error_at(read_off(path), path, 4, 4, "control byte 0x00 in a text mesh file");
  const std::string form_feed =
      write_file("ff.off", "OFF\n3 1 0\n0 0 0\f\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_error_at(read_off(form_feed), form_feed, 3, 6, "control byte 0x0C");
}

TEST(OffIo, CountsAndSizesMustBeWholeNumbers) {
  const std::string counts =
      write_file("fraction.off", "OFF\n3.0 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_error_at(read_off(counts), counts, 2, 1, "OFF count '3.0' is not a whole number");
  const std::string size = write_file("size.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3.0 0 1 2\n");
  expect_error_at(read_off(size), size, 6, 1, "face size '3.0' is not a whole number");
  const std::string fields =
      write_file("fields.off", "OFF\n3 1 0 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_error_at(read_off(fields), fields, 2, 0, "OFF counts line has 4 fields");
}

TEST(OffIo, VariantsItDoesNotReadAreRefusedByName) {
  const std::string binary = write_file("binary.off", "OFF BINARY\n");
  expect_error_at(read_off(binary), binary, 1, 5, "binary OFF files are not read");
  const std::string homogeneous =
      write_file("four.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n");
  expect_error_at(read_off(homogeneous), homogeneous, 1, 1, "homogeneous (4OFF)");
}

TEST(OffIo, FaceWithTooFewIndicesOrFileCutShort) {
  const std::string few = write_file("few.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n");
  expect_error_at(read_off(few), few, 6, 0, "face needs 4 numbers, has 3");
  const std::string cut = write_file("cut.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const Diagnostic d = expect_error(read_off(cut));
  EXPECT_NE(d.message.find("OFF file ends inside its face list"), std::string::npos) << d.message;
}

TEST(OffIo, HugeClaimedCountsDoNotAllocateAhead) {
  // 2^31 - 1 vertices claimed, three present: an error at the end of the list, not a 48 GiB
  // reservation.
  const std::string path = write_file("claims.off", "OFF\n2147483647 1 0\n0 0 0\n1 0 0\n0 1 0\n");
  const Diagnostic d = expect_error(read_off(path));
  EXPECT_NE(d.message.find("OFF file ends inside its vertex list"), std::string::npos) << d.message;
  const std::string beyond = write_file("beyond.off", "OFF\n2147483648 1 0\n");
  expect_error_at(read_off(beyond), beyond, 2, 1, "beyond the 32-bit index range");
}

TEST(OffIo, ImportMeshReadsOffThroughIt) {
  expect_unit_cube(
      import_mesh(write_file("through.off", "OFF\n8 6 12\n" + kCubeVertices + kCubeQuads)));
}

}  // namespace
}  // namespace softplan
