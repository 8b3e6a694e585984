// COLLADA files Assimp would recurse on without end, refused before it reads them
// (collada_check.hpp): a node that instantiates itself (directly, A -> B -> A, via
// <library_nodes>), XML nested 100 000 deep, instance chains that expand to 2^n nodes, and
// references that name nothing in the file; a SketchUp-style export whose drawn edges
// (<lines>) are skipped with a notice; and geometry data Assimp would crash on, allocate for
// minutes, or read as another mesh (collada_geometry_check.hpp).

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/measures.hpp"
#include "geometry/mesh_import.hpp"
#include "geometry/mesh_import_helpers.hpp"
#include "geometry/mesh_repair.hpp"

namespace softplan {
namespace {

using mesh_test::all_messages;
using mesh_test::expect_error;
using mesh_test::expect_error_at;
using mesh_test::fixture;
using mesh_test::write_file;

std::string cube_dae() {
  std::ifstream in(fixture("cube.dae"));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// cube.dae with `to` in place of the first `from`.
std::string cube_with(const std::string& from, const std::string& to) {
  std::string text = cube_dae();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const std::string kInstance = R"(<instance_geometry url="#cube-mesh" name="cube"/>)";

// The line and column of the first `needle` in `text`.
std::pair<int, int> where_is(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  const std::size_t line_start = text.rfind('\n', at);
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n' ? 1 : 0;
  return {line, static_cast<int>(at - line_start)};
}

TEST(ColladaCheck, NodeInstantiatingItselfIsLocatedAtTheReference) {
  const std::string text = cube_with(kInstance, kInstance + R"(<instance_node url="#cube"/>)");
  const std::string path = write_file("self.dae", text);
  const auto [line, column] = where_is(text, "<instance_node");
  expect_error_at(import_mesh(path), path, line, column,
                  "node 'cube' instantiates itself: node 'cube' -> node 'cube'");
}

TEST(ColladaCheck, CycleThroughLibraryNodes) {
  std::string text = cube_with(kInstance, kInstance + R"(<instance_node url="#A"/>)");
  text.replace(text.find("<library_visual_scenes>"), 0,
               "<library_nodes>\n<node id=\"A\"><instance_node url=\"#B\"/></node>\n"
               "<node id=\"B\"><node id=\"inner\"><instance_node url=\"#A\"/></node></node>\n"
               "</library_nodes>\n");
  const std::string path = write_file("cycle.dae", text);
  const auto [line, column] = where_is(text, "<instance_node url=\"#A\"/></node></node>");
  expect_error_at(import_mesh(path), path, line, column,
                  "node 'A' -> node 'B' -> node 'inner' -> node 'A' (an endless recursion)");
}

TEST(ColladaCheck, NodeNestedHundredThousandDeep) {
  std::string nested;
  for (int k = 0; k < 100000; ++k) nested += "<node>";
  std::string text = cube_with("<node id=\"cube\"", nested + "<node id=\"cube\"");
  std::string closing;
  for (int k = 0; k < 100000; ++k) closing += "</node>";
  text.replace(text.find("</visual_scene>"), 0, closing);
  const Diagnostic d = expect_error(import_mesh(write_file("deep.dae", text)));
  EXPECT_NE(d.message.find("COLLADA: elements nest deeper than 256"), std::string::npos)
      << d.message;
  EXPECT_GT(d.where.line, 0);
}

TEST(ColladaCheck, InstanceChainThatDoublesPerLevelIsRefused) {
  // n0 places the cube; n(k+1) instantiates n(k) twice: n40 would be 2^40 nodes.
  std::string library = "<library_nodes>\n<node id=\"n0\">" + kInstance + "</node>\n";
  for (int k = 0; k < 40; ++k) {
    const std::string url = "<instance_node url=\"#n" + std::to_string(k) + "\"/>";
    library += "<node id=\"n" + std::to_string(k + 1) + "\">" + url + url + "</node>\n";
  }
  std::string text = cube_with(kInstance, R"(<instance_node url="#n40"/>)");
  text.replace(text.find("<library_visual_scenes>"), 0, library + "</library_nodes>\n");
  expect_error(import_mesh(write_file("doubling.dae", text)));
  const Diagnostic d = expect_error(import_mesh(write_file("doubling.dae", text)));
  EXPECT_NE(d.message.find("visual_scene 'Scene' expands to more than 100000 nodes"),
            std::string::npos)
      << d.message;
  // Ten levels (1024 placements) are fine: sharing is allowed, only the expansion is bounded.
  std::string small = cube_with(kInstance, R"(<instance_node url="#n10"/>)");
  small.replace(small.find("<library_visual_scenes>"), 0, library + "</library_nodes>\n");
  const Result<TriMesh> r = import_mesh(write_file("doubling_small.dae", small));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->faces.size(), 12u * 1024u);
}

TEST(ColladaCheck, ReferencesThatNameNothingInTheFile) {
  const std::string missing = cube_with(kInstance, kInstance + R"(<instance_node url="#ghost"/>)");
  const Diagnostic d = expect_error(import_mesh(write_file("ghost.dae", missing)));
  EXPECT_NE(d.message.find("instance_node url '#ghost' names no node of this file"),
            std::string::npos)
      << d.message;
  const std::string external =
      cube_with(kInstance, kInstance + R"(<instance_node url="other.dae#cube"/>)");
  const Diagnostic e = expect_error(import_mesh(write_file("external.dae", external)));
  EXPECT_NE(e.message.find("url 'other.dae#cube' is not '#id' of this file"), std::string::npos)
      << e.message;
}

TEST(ColladaCheck, MarkupInCommentsAndCdataIsNotRead) {
  const std::string text =
      cube_with(kInstance, kInstance +
                               "<!-- <instance_node url=\"#cube\"/> <node> -->"
                               "<extra><technique profile=\"x\"><![CDATA[ <node> <node> ]]>"
                               "</technique></extra>");
  const Result<TriMesh> r = import_mesh(write_file("comments.dae", text));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->faces.size(), 12u);
}

TEST(ColladaCheck, MalformedTagIsLocated) {
  const std::string path = write_file("garbage_tag.dae", "<COLLADA>\n  <node id=oops>");
  expect_error_at(import_mesh(path), path, 2, 3, "COLLADA: a malformed tag");
}

// ---- item 4: the drawn edges of a modeller's export ----------------------------------------

TEST(ColladaCheck, SketchUpExportSkipsItsDrawnEdgesWithANotice) {
  Result<TriMesh> r = import_mesh(fixture("sketchup_box_edges.dae"));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const std::string notices = all_messages(r.diagnostics());
  EXPECT_NE(notices.find("skipped 12 line and 0 point primitives (a modeller's drawn edges) in "
                         "1 mesh"),
            std::string::npos)
      << notices;
  EXPECT_NE(notices.find("scales by 0.025400 and turns its up axis to +y"), std::string::npos)
      << notices;
  TriMesh mesh = std::move(r).value();
  ASSERT_EQ(mesh.faces.size(), 12u);
  weld_vertices(mesh, default_weld_tolerance(mesh));
  const double side = 40 * 0.0254;
  EXPECT_NEAR(signed_volume(mesh), side * side * side, 1e-6);
  const Aabb box = bounding_box(mesh.vertices);
  EXPECT_NEAR(box.max.y - box.min.y, side, 1e-6);  // the box's Z (up) is now +y
}

TEST(ColladaCheck, OnlyLinesIsRefused) {
  const std::string text = cube_with("<triangles count=\"12\">",
                                     "<lines count=\"2\"><input semantic=\"VERTEX\" "
                                     "source=\"#cube-mesh-vertices\" offset=\"0\"/>"
                                     "<p>0 1 1 2</p></lines><triangles count=\"0\">");
  std::string edges_only = text;
  edges_only.replace(edges_only.find("<triangles count=\"0\">"),
                     edges_only.find("</triangles>") + 12 - edges_only.find("<triangles count"),
                     "");
  const Diagnostic d = expect_error(import_mesh(write_file("edges_only.dae", edges_only)));
  EXPECT_NE(d.message.find("mesh file has no triangles, only 2 line and 0 point primitives"),
            std::string::npos)
      << d.message;
}

TEST(ColladaCheck, NonFiniteVertexNamesItsMeshAndItsIndexThere) {
  const std::string text = cube_with("0.5 0.5 0.5 -0.5", "0.5 0.5 nan -0.5");
  const Diagnostic d = expect_error(import_mesh(write_file("nan.dae", text)));
  EXPECT_NE(
      d.message.find("mesh 'cube-mesh' (mesh 0 of the file): vertex 2 has a non-finite coordinate"),
      std::string::npos)
      << d.message;
}

// ---- geometry data: arrays, accessors and index lists ---------------------------------------

const std::string kAccessor =
    R"(<accessor source="#cube-mesh-positions-array" count="8" stride="3">)";
const std::string kCubeIndices =
    "0 3 2 0 2 1 4 5 6 4 6 7 0 1 5 0 5 4 3 7 6 3 6 2 0 4 7 0 7 3 1 2 6 1 6 5";

// The first error of importing `text` (written as `name`) is at the first `needle`, and says
// `fragment`.
void expect_refused_at(const std::string& name, const std::string& text, const std::string& needle,
                       const std::string& fragment) {
  const std::string path = write_file(name, text);
  const auto [line, column] = where_is(text, needle);
  expect_error_at(import_mesh(path), path, line, column, "COLLADA: " + fragment);
}

TEST(ColladaGeometry, HugeAccessorStrideIsLocatedAtTheAccessor) {
  // Assimp reads vertex i at i * stride: 300 000 000 floats past the array, a crash.
  const std::string text = cube_with(
      kAccessor, R"(<accessor source="#cube-mesh-positions-array" count="8" stride="300000000">)");
  expect_refused_at("bigstride.dae", text, "<accessor",
                    "<accessor> count 8 × stride 300000000 needs 2400000000 values, but "
                    "'cube-mesh-positions-array' holds 24");
}

TEST(ColladaGeometry, StrideBelowTheParamsOrZeroIsRefused) {
  expect_refused_at("stride2.dae", cube_with(R"(count="8" stride="3")", R"(count="8" stride="2")"),
                    "<accessor", "<accessor> stride 2 is less than its 3 <param>s");
  expect_refused_at("stride0.dae", cube_with(R"(count="8" stride="3")", R"(count="8" stride="0")"),
                    "<accessor", "<accessor> stride 0 is less than 1");
}

TEST(ColladaGeometry, AccessorClaimingMoreThanItsArrayHolds) {
  const std::string text = cube_with(R"(count="8" stride="3")", R"(count="800000000" stride="3")");
  expect_refused_at("bigaccessor.dae", text, "<accessor",
                    "<accessor> count 800000000 × stride 3 needs 2400000000 values, but "
                    "'cube-mesh-positions-array' holds 24");
  // One vertex too many, and one from an offset, are refused the same way.
  expect_refused_at("accessor9.dae",
                    cube_with(R"(count="8" stride="3")", R"(count="9" stride="3")"), "<accessor",
                    "<accessor> count 9 × stride 3 needs 27 values");
  expect_refused_at("accessor_offset.dae",
                    cube_with(R"(count="8" stride="3")", R"(count="8" stride="3" offset="1")"),
                    "<accessor", "<accessor> count 8 × stride 3 from offset 1 needs 25 values");
  expect_refused_at("accessor_ghost.dae",
                    cube_with("source=\"#cube-mesh-positions-array\"", "source=\"#ghost\""),
                    "<accessor", "<accessor> source '#ghost' names no array of this file");
}

TEST(ColladaGeometry, FloatArrayCountMustBeTheNumberOfItsValues) {
  expect_refused_at("count25.dae", cube_with(R"(count="24")", R"(count="25")"), "<float_array",
                    "<float_array> 'cube-mesh-positions-array' says count=\"25\" but holds 24 "
                    "values");
  expect_refused_at("count4e9.dae", cube_with(R"(count="24")", R"(count="4000000000")"),
                    "<float_array",
                    "<float_array> 'cube-mesh-positions-array' count 4000000000 is above the limit "
                    "of 100000000 values");
  expect_refused_at("count_word.dae", cube_with(R"(count="24")", R"(count="lots")"), "<float_array",
                    "<float_array> count=\"lots\" is not a non-negative integer");
}

TEST(ColladaGeometry, PositionSourceWithoutAccessorIsRefused) {
  std::string text = cube_dae();
  const std::size_t from = text.find("<technique_common>");
  text.erase(from, text.find("</technique_common>") + 19 - from);
  expect_refused_at("no_accessor.dae", text, "<source",
                    "<source> 'cube-mesh-positions' holds POSITION data but has no <accessor>");
}

TEST(ColladaGeometry, IndexBeyondTheVerticesIsLocatedAtTheIndex) {
  // Assimp reads indices as 32-bit signed integers: 4 000 000 000 wrapped to another vertex and
  // the cube silently lost a face.
  const std::string text = cube_with("<p>0 3 2 ", "<p>0 3 4000000000 ");
  expect_refused_at("bigindex.dae", text, "4000000000",
                    "<p> index 4000000000 at position 2 is beyond the 8 vertices of source "
                    "'cube-mesh-positions'");
  // The first index past the end, and a negative one, are refused too.
  const std::string nine = cube_with("6 1 6 5</p>", "6 1 6 8</p>");
  expect_refused_at("index8.dae", nine, "8</p>", "<p> index 8 at position 35 is beyond the 8");
  expect_refused_at("negative.dae", cube_with("<p>0 3 2 ", "<p>0 -3 2 "), "-3",
                    "<p> value '-3' at position 1 is not a non-negative integer");
}

TEST(ColladaGeometry, HugeTriangleCountIsRefusedPromptly) {
  // Assimp reserves count × 3 indices before it reads one: std::bad_alloc after minutes.
  const auto start = std::chrono::steady_clock::now();
  const std::string text =
      cube_with(R"(<triangles count="12">)", R"(<triangles count="1200000000">)");
  expect_refused_at("bigcount.dae", text, "<p>",
                    "<p> of <triangles> holds 36 indices; it needs 3600000000 (count 1200000000 "
                    "× 3 × 1 index slot per vertex)");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  expect_refused_at("count11.dae",
                    cube_with(R"(<triangles count="12">)", R"(<triangles count="11">)"), "<p>",
                    "<p> of <triangles> holds 36 indices; it needs 33");
}

TEST(ColladaGeometry, InputOffsetsBoundTheSlotsOfTheIndexList) {
  const std::string vertex_input = R"(source="#cube-mesh-vertices" offset="0")";
  expect_refused_at("bigoffset.dae",
                    cube_with(vertex_input, R"(source="#cube-mesh-vertices" offset="1000000")"),
                    "<input semantic=\"VERTEX\"", "<input> offset 1000000 is not below 64");
  // Offset 1: two slots per vertex, so the 36 indices make only 18 vertices.
  expect_refused_at("offset1.dae",
                    cube_with(vertex_input, R"(source="#cube-mesh-vertices" offset="1")"), "<p>",
                    "<p> of <triangles> holds 36 indices; it needs 72 (count 12 × 3 × 2 index "
                    "slots per vertex)");
  std::string no_vertex = cube_with("semantic=\"VERTEX\"", "semantic=\"NORMAL\"");
  expect_refused_at("no_vertex.dae", no_vertex, "<triangles", "<triangles> has no VERTEX <input>");
}

// cube.dae with a normal per face (6, one per pair of triangles) read through offset 1.
std::string cube_with_normals(int last_normal) {
  std::istringstream in(kCubeIndices);
  std::string p;
  int k = 0;
  for (int v = 0; in >> v; ++k) {
    p += std::to_string(v) + " " + std::to_string(k == 35 ? last_normal : k / 6) + " ";
  }
  std::string text = cube_with(kCubeIndices, p);
  text.replace(text.find("<vertices"), 0,
               "<source id=\"n\"><float_array id=\"n-array\" count=\"18\">0 0 -1 0 0 1 0 -1 0 "
               "0 1 0 -1 0 0 1 0 0</float_array><technique_common><accessor source=\"#n-array\" "
               "count=\"6\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" "
               "type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor>"
               "</technique_common></source>\n");
  text.replace(text.find("<p>"), 0, R"(<input semantic="NORMAL" source="#n" offset="1"/>)");
  return text;
}

TEST(ColladaGeometry, EachSlotIsBoundByItsOwnSource) {
  const Result<TriMesh> r = import_mesh(write_file("normals.dae", cube_with_normals(5)));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->faces.size(), 12u);
  // Normal index 6 is beyond the 6 normals (but would be a vertex of the 8).
  const std::string text = cube_with_normals(6);
  expect_refused_at("normal6.dae", text, "6 </p>",
                    "<p> index 6 at position 71 is beyond the 6 values of source 'n' (NORMAL "
                    "input)");
}

// cube.dae as 6 quads in a <polylist> with the given <vcount> text and count.
std::string cube_polylist(const std::string& count, const std::string& vcount) {
  return cube_with(R"(<triangles count="12">)",
                   "<polylist count=\"" + count + "\"><vcount>" + vcount + "</vcount>");
}

std::string quads(std::string text) {
  text.replace(text.find(kCubeIndices), kCubeIndices.size(),
               "0 3 2 1 4 5 6 7 0 1 5 4 3 7 6 2 0 4 7 3 1 2 6 5");
  text.replace(text.find("</triangles>"), 12, "</polylist>");
  return text;
}

TEST(ColladaGeometry, PolylistVcountMustMatchItsCountAndIndexList) {
  const Result<TriMesh> r =
      import_mesh(write_file("quads.dae", quads(cube_polylist("6", "4 4 4 4 4 4"))));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->faces.size(), 12u);
  expect_refused_at("bigvcount.dae", quads(cube_polylist("6", "1000000000 3")), "<vcount>",
                    "<vcount> holds 2 values but its <polylist> has count=\"6\"");
  expect_refused_at("vcount_sum.dae", quads(cube_polylist("2", "1000000000 3")), "<p>",
                    "<p> of <polylist> holds 24 indices; it needs 1000000003 (the sum "
                    "1000000003 of <vcount> × 1 index slot per vertex)");
  expect_refused_at("vcount2.dae", quads(cube_polylist("6", "4 4 2 4 4 4")), "2 4 4 4",
                    "<vcount> value 2 at position 2: a polygon needs at least 3 vertices");
  std::string no_vcount = quads(cube_polylist("6", "4 4 4 4 4 4"));
  no_vcount.erase(no_vcount.find("<vcount>"), std::string("<vcount>4 4 4 4 4 4</vcount>").size());
  expect_refused_at("no_vcount.dae", no_vcount, "<polylist", "<polylist> has no <vcount>");
}

TEST(ColladaGeometry, TristripOfTwoVerticesIsRefused) {
  // Assimp makes vertices - 2 triangles of a strip: 2^64 - 1 of one with no triangle.
  std::string text = cube_with(R"(<triangles count="12">)", R"(<tristrips count="1">)");
  text.replace(text.find(kCubeIndices), kCubeIndices.size(), "0 1");
  text.replace(text.find("</triangles>"), 12, "</tristrips>");
  expect_refused_at("strip2.dae", text, "<p>",
                    "<p> of <tristrips> holds 2 indices: 2 vertices, fewer than the 3 one needs");
}

TEST(ColladaGeometry, ShippedColladaFilesPassTheCheck) {
  for (const char* name : {"cube.dae", "cube_cm_zup.dae", "sketchup_box_edges.dae"}) {
    const Result<TriMesh> r = import_mesh(fixture(name));
    EXPECT_TRUE(r.ok()) << name << ": " << all_messages(r.diagnostics());
  }
  const Result<TriMesh> plate =
      import_mesh(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/meshes/plate_hole.dae");
  EXPECT_TRUE(plate.ok()) << all_messages(plate.diagnostics());
}

}  // namespace
}  // namespace softplan
