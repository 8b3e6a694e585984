// COLLADA files Assimp would recurse on without end, refused before it reads them
// (collada_check.hpp): a node that instantiates itself (directly, A -> B -> A, via
// <library_nodes>), XML nested 100 000 deep, instance chains that expand to 2^n nodes, and
// references that name nothing in the file; and a SketchUp-style export whose drawn edges
// (<lines>) are skipped with a notice.

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace softplan
