// read_tet_file: each format loads a mesh made by its own tool (shipped under data/tet, made
// again here when the tool is installed), and a corrupted file gives a located error.
#include "geometry/tet_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "geometry/mesh_import_helpers.hpp"
#include "geometry/tet_test_support.hpp"
#include "geometry/tet_topology.hpp"

namespace softplan {
namespace {

using mesh_test::scratch_dir;
using mesh_test::write_file;
using tet_test::all_messages;
using tet_test::first_error;

std::string tet_fixture(const std::string& name) {
  return std::string(SOFTPLAN_SOURCE_DIR) + "/tests/geometry/data/tet/" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The Gmsh ball of data/tet/gmsh_ball.geo: 201 nodes, 648 tets, radius 0.25 m.
constexpr std::size_t kBallNodes = 201;
constexpr std::size_t kBallTets = 648;

void expect_ball(const Result<TetMesh>& r) {
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  // Gmsh's tets are positively oriented and use every node: nothing to flip or drop.
  EXPECT_TRUE(r.diagnostics().empty()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->vertices.size(), kBallNodes);
  EXPECT_EQ(r->tets.size(), kBallTets);
  EXPECT_TRUE(tet_test::all_positive(r.value()));
  EXPECT_TRUE(tet_test::closed_two_manifold(r.value()));
  const double ball = 4.0 / 3.0 * std::numbers::pi * std::pow(0.25, 3);
  const double v = tet_mesh_volume(r.value());
  EXPECT_LT(v, ball);
  EXPECT_GT(v, 0.9 * ball);
}

void expect_error_at(const Result<TetMesh>& r, const std::string& path, int line, int column,
                     const std::string& fragment) {
  const Diagnostic d = first_error(r);
  EXPECT_EQ(d.where.file, path) << d.to_string();
  EXPECT_EQ(d.where.line, line) << d.to_string();
  EXPECT_EQ(d.where.column, column) << d.to_string();
  EXPECT_NE(d.message.find(fragment), std::string::npos)
      << "message: " << d.message << "\nwanted: " << fragment;
}

void expect_error_with(const Result<TetMesh>& r, const std::string& fragment) {
  const Diagnostic d = first_error(r);
  EXPECT_NE(d.message.find(fragment), std::string::npos)
      << "message: " << d.message << "\nwanted: " << fragment;
}

// --- the shipped files, made by each format's own tool --------------------------------------

TEST(TetIo, EveryShippedBallFileGivesTheSameMesh) {
  const Result<TetMesh> reference = read_tet_file(tet_fixture("gmsh_ball.msh"));
  expect_ball(reference);
  for (const char* name :
       {"gmsh_ball_bin.msh", "gmsh_ball.vtk", "gmsh_ball_bin.vtk", "meshio_ball.vtk",
        "meshio_ball_ascii.vtu", "meshio_ball_binary.vtu", "ball_appended_raw.vtu",
        "ball_appended_base64.vtu", "vtk9_ball_appended_raw.vtu", "vtk9_ball_appended_base64.vtu",
        "vtk9_ball_binary.vtu", "vtk9_ball_bin.vtk"}) {
    SCOPED_TRACE(name);
    const Result<TetMesh> r = read_tet_file(tet_fixture(name));
    expect_ball(r);
    if (!r.ok() || !reference.ok()) continue;
    EXPECT_EQ(r->tets, reference->tets);
    for (std::size_t v = 0; v < kBallNodes; ++v) {
      // meshio's ASCII writes 12 significant digits.
      EXPECT_NEAR(norm(r->vertices[v] - reference->vertices[v]), 0.0, 1e-12);
    }
  }
}

TEST(TetIo, TetgenCubeFromEitherFileOfThePair) {
  for (const char* name : {"tetgen_cube.node", "tetgen_cube.ele"}) {
    const Result<TetMesh> r = read_tet_file(tet_fixture(name));
    ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
    EXPECT_EQ(r->vertices.size(), 75u);
    EXPECT_EQ(r->tets.size(), 144u);
    // TetGen's .ele is positively oriented in softplan's sense: nothing is flipped.
    EXPECT_TRUE(r.diagnostics().empty()) << all_messages(r.diagnostics());
    EXPECT_NEAR(tet_mesh_volume(r.value()), 0.3 * 0.3 * 0.3, 1e-12);
  }
}

TEST(TetIo, TetgenNumberedFromOne) {
  const Result<TetMesh> r = read_tet_file(tet_fixture("tetgen_box1.ele"));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->vertices.size(), 9u);
  EXPECT_EQ(r->tets.size(), 12u);
  EXPECT_NEAR(tet_mesh_volume(r.value()), 0.2 * 0.2 * 0.2, 1e-12);
}

TEST(TetIo, SceneMeshGmshBallLoads) {
  const Result<TetMesh> r =
      read_tet_file(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/meshes/gmsh_ball.msh");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->vertices.size(), 470u);
  EXPECT_EQ(r->tets.size(), 1812u);
  EXPECT_TRUE(tet_test::closed_two_manifold(r.value()));
}

TEST(TetIo, UnknownExtensionAndMissingFile) {
  expect_error_with(read_tet_file(write_file("a.tet", "x")), "unknown tetrahedral mesh extension");
  expect_error_with(read_tet_file((scratch_dir() / "missing.msh").string()), "cannot open");
  expect_error_with(read_tet_file("/dev/zero.msh"), "cannot open");
  const std::filesystem::path folder = scratch_dir() / "folder.vtu";
  std::filesystem::create_directories(folder);
  expect_error_with(read_tet_file(folder.string()), "not a regular file");
  // A .node without its .ele.
  expect_error_with(read_tet_file(write_file("lonely.node", "1 3 0 0\n0 0 0 0\n")), "cannot open");
}

// --- the tools themselves, when installed -----------------------------------------------------

bool on_path(const char* tool) {
  return std::system(("command -v " + std::string(tool) + " >/dev/null 2>&1").c_str()) == 0;
}

TEST(TetIo, TetgenMadeHereLoads) {
  if (!on_path("tetgen")) GTEST_SKIP() << "tetgen is not installed (apt-get install tetgen)";
  const std::filesystem::path dir = scratch_dir() / "tetgen_run";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(tet_fixture("tetgen_cube.off"), dir / "cube.off",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string command =
      "cd '" + dir.string() + "' && tetgen -pq1.5a0.0005Q cube.off >/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const Result<TetMesh> r = read_tet_file((dir / "cube.1.ele").string());
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_GT(r->tets.size(), 50u);
  EXPECT_NEAR(tet_mesh_volume(r.value()), 0.027, 1e-12);
}

TEST(TetIo, GmshMadeHereLoadsInEveryFormItWrites) {
  if (!on_path("gmsh")) GTEST_SKIP() << "gmsh is not installed (apt-get install gmsh)";
  const std::filesystem::path dir = scratch_dir() / "gmsh_run";
  std::filesystem::create_directories(dir);
  const std::string geo = (dir / "ball.geo").string();
  std::filesystem::copy_file(tet_fixture("gmsh_ball.geo"), geo,
                             std::filesystem::copy_options::overwrite_existing);
  for (const char* options : {"-format msh4 -o ball.msh", "-format msh4 -bin -o ball_bin.msh",
                              "-format vtk -o ball.vtk", "-format vtk -bin -o ball_bin.vtk"}) {
    const std::string command =
        "cd '" + dir.string() + "' && gmsh -3 ball.geo " + options + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  const Result<TetMesh> reference = read_tet_file((dir / "ball.msh").string());
  ASSERT_TRUE(reference.ok()) << all_messages(reference.diagnostics());
  EXPECT_GT(reference->tets.size(), 200u);
  for (const char* name : {"ball_bin.msh", "ball.vtk", "ball_bin.vtk"}) {
    const Result<TetMesh> r = read_tet_file((dir / name).string());
    ASSERT_TRUE(r.ok()) << name << ": " << all_messages(r.diagnostics());
    EXPECT_EQ(r->tets, reference->tets) << name;
  }
}

// --- TetGen: corrupted files --------------------------------------------------------------------

const std::string kNodes = "# five corners\n5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 1 1 1\n";
const std::string kEles = "2 4 0\n0 0 1 2 3\n1 1 2 3 4\n";

std::string tetgen_pair(const std::string& name, const std::string& nodes,
                        const std::string& eles) {
  write_file(name + ".node", nodes);
  return write_file(name + ".ele", eles);
}

TEST(TetIoTetgen, HandWrittenPairLoadsWithCommentsAndAttributes) {
  const std::string nodes =
      "5 3 1 1 # header\n0 0 0 0 7 1\n1 1 0 0 7 1\n2 0 1 0 7 1\n"
      "3 0 0 1 7 1\n\n4 1 1 1 7 0\n";
  const Result<TetMesh> r = read_tet_file(tetgen_pair("attrs", nodes,
                                                      "2 4 1\n0 0 1 2 3 9\n"
                                                      "1 1 2 3 4 9\n"));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->tets.size(), 2u);
  EXPECT_NEAR(tet_mesh_volume(r.value()), 0.5, 1e-15);
}

TEST(TetIoTetgen, TenNodeTetsKeepTheirCorners) {
  std::string nodes = "10 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
  for (int k = 4; k < 10; ++k)
    nodes += std::to_string(k) + " 0.1 0.1 0." + std::to_string(k) + "\n";
  const Result<TetMesh> r =
      read_tet_file(tetgen_pair("quadratic", nodes, "1 10 0\n0 0 1 2 3 4 5 6 7 8 9\n"));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->tets, (std::vector<Tet>{{0, 1, 2, 3}}));
  EXPECT_TRUE(tet_test::has_notice(r, "6 of 10 vertices belong to no tetrahedron"));
}

TEST(TetIoTetgen, CountThatLiesIsTheFileEndingEarly) {
  const std::string path = tetgen_pair("lying",
                                       "6 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n"
                                       "4 1 1 1\n",
                                       kEles);
  expect_error_with(read_tet_file(path), "ends inside its point list");
  const std::string ele = tetgen_pair("lying_ele", kNodes, "3 4 0\n0 0 1 2 3\n1 1 2 3 4\n");
  expect_error_at(read_tet_file(ele), ele, 3, 9, "ends inside its tet list");
}

TEST(TetIoTetgen, HugeCountIsRefusedBeforeAllocating) {
  const std::string path = tetgen_pair("huge", "4000000 3 0 0\n0 0 0 0\n", kEles);
  expect_error_with(read_tet_file(path), "too small to hold them");
  const std::string capped = tetgen_pair("capped", "99999999999 3 0 0\n0 0 0 0\n", kEles);
  expect_error_with(read_tet_file(capped), "is outside [0, 5000000]");
}

TEST(TetIoTetgen, IndexOutOfRangeIsLocated) {
  const std::string path = tetgen_pair("range", kNodes, "2 4 0\n0 0 1 2 3\n1 1 2 3 5\n");
  expect_error_at(read_tet_file(path), path, 3, 9, "tet corner 5 is outside [0, 4]");
}

TEST(TetIoTetgen, NanCoordinateIsLocated) {
  const std::string nodes = "5 3 0 0\n0 0 0 0\n1 1 nan 0\n2 0 1 0\n3 0 0 1\n4 1 1 1\n";
  const std::string path = tetgen_pair("nan", nodes, kEles);
  expect_error_at(read_tet_file(path), path.substr(0, path.size() - 4) + ".node", 3, 5,
                  "coordinate 'nan' is not finite");
}

TEST(TetIoTetgen, FirstIndexMustBeZeroOrOneAndRowsInSequence) {
  const std::string nodes = "5 3 0 0\n2 0 0 0\n3 1 0 0\n4 0 1 0\n5 0 0 1\n6 1 1 1\n";
  const std::string node_path = tetgen_pair("base2", nodes, kEles);
  expect_error_with(read_tet_file(node_path), "numbered from 0 or 1");
  const std::string gap = "5 3 0 0\n0 0 0 0\n1 1 0 0\n3 0 1 0\n3 0 0 1\n4 1 1 1\n";
  expect_error_with(read_tet_file(tetgen_pair("gap", gap, kEles)), "out of sequence");
}

TEST(TetIoTetgen, InvertedAndZeroVolumeTetsAreNamed) {
  const std::string inverted = tetgen_pair("inverted", kNodes, "2 4 0\n0 0 1 2 3\n1 2 1 3 4\n");
  expect_error_with(read_tet_file(inverted), "tetrahedron 1 (vertices 2 1 3 4) is inverted");
  const std::string flat_nodes = "5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 1 1 0\n";
  const std::string flat = tetgen_pair("flat", flat_nodes, "2 4 0\n0 0 1 2 3\n1 1 4 2 0\n");
  expect_error_with(read_tet_file(flat), "tetrahedron 1 (vertices 1 4 2 0) is flat");
}

TEST(TetIoTetgen, DuplicateTetAndUnusedVertex) {
  const std::string dup = tetgen_pair("dup", kNodes, "2 4 0\n0 0 1 2 3\n1 0 1 2 3\n");
  expect_error_with(read_tet_file(dup), "have the same four vertices");
  const Result<TetMesh> unused = read_tet_file(tetgen_pair("unused", kNodes, "1 4 0\n0 0 1 2 3\n"));
  ASSERT_TRUE(unused.ok()) << all_messages(unused.diagnostics());
  EXPECT_EQ(unused->vertices.size(), 4u);
  EXPECT_TRUE(tet_test::has_notice(unused, "1 of 5 vertices belong to no tetrahedron"));
}

TEST(TetIoTetgen, NoTetsIsAnError) {
  expect_error_with(read_tet_file(tetgen_pair("none", kNodes, "0 4 0\n")), "no tetrahedra");
}

// --- Gmsh: corrupted files ----------------------------------------------------------------------

// A hand-written MSH 4.1 file: five nodes with sparse tags in two blocks, a triangle and two tets.
const std::string kMsh =
    "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
    "$PhysicalNames\n1\n3 1 \"body\"\n$EndPhysicalNames\n"
    "$Nodes\n2 5 10 50\n"
    "3 1 0 3\n10\n20\n30\n0 0 0\n1 0 0\n0 1 0\n"
    "3 1 0 2\n50\n40\n1 1 1\n0 0 1\n"
    "$EndNodes\n"
    "$Elements\n2 3 1 3\n"
    "2 1 2 1\n1 10 20 30\n"
    "3 1 4 2\n2 10 20 30 40\n3 20 30 40 50\n"
    "$EndElements\n";

TEST(TetIoMsh, SparseTagsAreMappedToIndices) {
  const Result<TetMesh> r = read_tet_file(write_file("sparse.msh", kMsh));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->tets, (std::vector<Tet>{{0, 1, 2, 4}, {1, 2, 4, 3}}));
  EXPECT_NEAR(tet_mesh_volume(r.value()), 0.5, 1e-15);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(TetIoMsh, CountsThatLieAreLocated) {
  const std::string path = write_file("lie.msh", replaced(kMsh, "2 5 10 50", "2 6 10 50"));
  expect_error_at(read_tet_file(path), path, 9, 3, "$Nodes claims 6 nodes; its blocks hold 5");
  const std::string block = write_file("block.msh", replaced(kMsh, "3 1 4 2\n", "3 1 4 3\n"));
  expect_error_with(read_tet_file(block), "is outside [0, 2]");
}

TEST(TetIoMsh, UnknownNodeTagAndVersion) {
  const std::string path = write_file("tag.msh", replaced(kMsh, "3 20 30 40 50", "3 20 30 40 60"));
  expect_error_at(read_tet_file(path), path, 29, 12, "names node tag 60");
  const std::string v2 = write_file("v2.msh", replaced(kMsh, "4.1 0 8", "2.2 0 8"));
  expect_error_at(read_tet_file(v2), v2, 2, 1, "MSH version '2.2' is not read");
}

TEST(TetIoMsh, TruncatedAsciiAndBinaryFilesEndEarly) {
  const std::string ascii = slurp(tet_fixture("gmsh_ball.msh"));
  const std::string a = write_file("cut.msh", ascii.substr(0, ascii.size() / 2));
  expect_error_with(read_tet_file(a), "the file ends");
  const std::string binary = slurp(tet_fixture("gmsh_ball_bin.msh"));
  const std::string b = write_file("cut_bin.msh", binary.substr(0, binary.size() / 2));
  const Diagnostic d = first_error(read_tet_file(b));
  EXPECT_NE(d.message.find("the file ends"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("(binary data, at byte "), std::string::npos) << d.message;
}

TEST(TetIoMsh, BinaryEndiannessMarkerIsChecked) {
  std::string binary = slurp(tet_fixture("gmsh_ball_bin.msh"));
  const std::size_t marker = binary.find("4.1 1 8\n") + 8;
  binary[marker] = 2;
  const std::string path = write_file("marker.msh", binary);
  expect_error_with(read_tet_file(path), "endianness marker is 2");
}

TEST(TetIoMsh, BinaryNanCoordinateNamesItsByte) {
  std::string binary = slurp(tet_fixture("gmsh_ball_bin.msh"));
  // The first node's x: after "$Nodes\n", 4 size_t, 3 ints and a size_t, then one tag.
  const std::size_t x = binary.find("$Nodes\n") + 7 + 4 * 8 + 3 * 4 + 8 + 8;
  const double nan = std::nan("");
  binary.replace(x, 8, reinterpret_cast<const char*>(&nan), 8);
  const Diagnostic d = first_error(read_tet_file(write_file("nan_bin.msh", binary)));
  EXPECT_NE(d.message.find("coordinate is not finite (binary data, at byte " + std::to_string(x)),
            std::string::npos)
      << d.message;
}

// --- legacy VTK: corrupted files ------------------------------------------------------------

const std::string kVtk =
    "# vtk DataFile Version 2.0\nhand written\nASCII\nDATASET UNSTRUCTURED_GRID\n"
    "POINTS 5 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n"
    "CELLS 3 14\n3 0 1 2\n4 0 1 2 3\n4 1 2 3 4\n"
    "CELL_TYPES 3\n5\n10\n10\n";

TEST(TetIoVtk, ClassicCellsKeepOnlyTetrahedra) {
  const Result<TetMesh> r = read_tet_file(write_file("hand.vtk", kVtk));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->tets, (std::vector<Tet>{{0, 1, 2, 3}, {1, 2, 3, 4}}));
}

TEST(TetIoVtk, OffsetForm) {
  const std::string text =
      "# vtk DataFile Version 5.1\nhand written\nASCII\nDATASET UNSTRUCTURED_GRID\n"
      "POINTS 5 float\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n"
      "CELLS 3 8\nOFFSETS vtktypeint64\n0 4 8\nCONNECTIVITY vtktypeint64\n0 1 2 3 1 2 3 4\n"
      "CELL_TYPES 2\n10\n10\nCELL_DATA 2\n";
  const Result<TetMesh> r = read_tet_file(write_file("offsets.vtk", text));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->tets.size(), 2u);
}

TEST(TetIoVtk, IndexOutOfRangeCountsThatLieAndNan) {
  const std::string range = write_file("range.vtk", replaced(kVtk, "4 1 2 3 4", "4 1 2 3 5"));
  expect_error_at(read_tet_file(range), range, 14, 9, "point index 5 is outside [0, 4]");
  const std::string lie = write_file("lie.vtk", replaced(kVtk, "CELLS 3 14", "CELLS 3 15"));
  expect_error_with(read_tet_file(lie), "claims 15 values");
  const std::string types = write_file("types.vtk", replaced(kVtk, "CELL_TYPES 3", "CELL_TYPES 2"));
  expect_error_at(read_tet_file(types), types, 15, 12, "holds 2 types for 3 cells");
  const std::string nan = write_file("nan.vtk", replaced(kVtk, "0 1 0\n", "0 NaN 0\n"));
  expect_error_at(read_tet_file(nan), nan, 8, 3, "is not finite");
  const std::string nine = write_file(
      "nine.vtk", replaced(kVtk, "CELL_TYPES 3\n5\n10\n10", "CELL_TYPES 3\n5\n10\n10\n"));
  EXPECT_TRUE(read_tet_file(nine).ok());
}

TEST(TetIoVtk, TruncatedBinaryEndsEarly) {
  const std::string binary = slurp(tet_fixture("gmsh_ball_bin.vtk"));
  const std::string path = write_file("cut.vtk", binary.substr(0, binary.size() * 2 / 3));
  const Diagnostic d = first_error(read_tet_file(path));
  EXPECT_NE(d.message.find("ends inside"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("at byte"), std::string::npos) << d.message;
}

// --- VTU: corrupted files ---------------------------------------------------------------------

TEST(TetIoVtu, CompressedFileIsRefusedClearly) {
  const std::string path = tet_fixture("meshio_ball_zlib.vtu");
  expect_error_at(read_tet_file(path), path, 2, 1,
                  "compressed VTU (compressor=\"vtkZLibDataCompressor\")");
}

TEST(TetIoVtu, PieceCountsThatLieAreLocated) {
  const std::string text = slurp(tet_fixture("meshio_ball_binary.vtu"));
  const std::string more =
      write_file("more.vtu", replaced(text, "NumberOfPoints=\"201\"", "NumberOfPoints=\"202\""));
  expect_error_at(read_tet_file(more), more, 7, 1, "announces 4824 bytes; its counts need 4848");
  const std::string ascii = slurp(tet_fixture("meshio_ball_ascii.vtu"));
  const std::string fewer =
      write_file("fewer.vtu", replaced(ascii, "NumberOfPoints=\"201\"", "NumberOfPoints=\"200\""));
  expect_error_with(read_tet_file(fewer), "holds more than 600 values");
}

TEST(TetIoVtu, TruncatedFilesEndEarly) {
  for (const char* name : {"meshio_ball_ascii.vtu", "meshio_ball_binary.vtu",
                           "ball_appended_raw.vtu", "ball_appended_base64.vtu",
                           "vtk9_ball_appended_raw.vtu", "vtk9_ball_appended_base64.vtu"}) {
    const std::string text = slurp(tet_fixture(name));
    const std::string path =
        write_file(std::string("cut_") + name, text.substr(0, text.size() / 2));
    const Result<TetMesh> r = read_tet_file(path);
    EXPECT_FALSE(r.ok()) << name;
    EXPECT_FALSE(first_error(r).message.empty()) << name;
  }
}

const std::string kVtu =
    "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" byte_order=\"LittleEndian\">\n"
    "<UnstructuredGrid><Piece NumberOfPoints=\"5\" NumberOfCells=\"2\">\n"
    "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
    "0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\n</DataArray></Points>\n<Cells>\n"
    "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 1 2 3 4</DataArray>\n"
    "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">4 8</DataArray>\n"
    "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10 10</DataArray>\n"
    "</Cells></Piece></UnstructuredGrid></VTKFile>\n";

TEST(TetIoVtu, HandWrittenAsciiAndItsErrors) {
  const Result<TetMesh> r = read_tet_file(write_file("hand.vtu", kVtu));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->tets, (std::vector<Tet>{{0, 1, 2, 3}, {1, 2, 3, 4}}));
  const std::string range = write_file("range.vtu", replaced(kVtu, "1 2 3 4<", "1 2 3 7<"));
  expect_error_at(read_tet_file(range), range, 8, 1,
                  "value 7 (7.000000) is not a whole number in [0, 4]");
  const std::string nan = write_file("nan.vtu", replaced(kVtu, "0 1 0 0 0 1", "0 1 0 0 nan 1"));
  expect_error_at(read_tet_file(nan), nan, 5, 13, "DataArray 'Points' value 'nan' is not finite");
  const std::string inverted = write_file("inv.vtu", replaced(kVtu, "1 2 3 4<", "2 1 3 4<"));
  expect_error_with(read_tet_file(inverted), "is inverted");
  const std::string nested = write_file("open.vtu", replaced(kVtu, "</Cells>", ""));
  expect_error_with(read_tet_file(nested), "does not close the open element");
  const std::string missing = write_file("missing.vtu", replaced(kVtu, "Name=\"types\"", ""));
  expect_error_with(read_tet_file(missing), "no <Cells> DataArray named 'types'");
  const std::string word =
      write_file("word.vtu", replaced(kVtu, "NumberOfPoints=\"5\"", "NumberOfPoints=\"five\""));
  expect_error_at(read_tet_file(word), word, 3, 19, "NumberOfPoints 'five' is not a whole number");
}

TEST(TetIoVtu, AppendedOffsetsAreChecked) {
  const std::string text = slurp(tet_fixture("ball_appended_raw.vtu"));
  const std::string none = write_file("none.vtu", replaced(text, "offset=\"0\"", ""));
  expect_error_at(read_tet_file(none), none, 6, 1, "'Points' has no usable offset attribute");
  const std::string past =
      write_file("past.vtu", replaced(text, "offset=\"0\"", "offset=\"9999999\""));
  expect_error_with(read_tet_file(past), "has no usable offset attribute");
  // An offset into the middle of the data reads a byte count that is not the array's.
  const std::string shifted =
      write_file("shifted.vtu", replaced(text, "offset=\"0\"", "offset=\"8\""));
  expect_error_with(read_tet_file(shifted), "announces");
}

}  // namespace
}  // namespace softplan
