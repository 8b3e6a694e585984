// glTF files Assimp would crash on, hang on or silently mend, refused before it reads them
// (gltf_check.hpp): JSON nested 200 000 deep, GLB lengths past the file, buffers that are
// FIFOs or outside the mesh's folder, nodes that are no tree, indices past their vertices; and
// line and point primitives beside triangles skipped with a notice.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geometry/mesh_import.hpp"
#include "geometry/mesh_import_helpers.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using mesh_test::all_messages;
using mesh_test::expect_error;
using mesh_test::expect_error_at;
using mesh_test::import_promptly;
using mesh_test::scratch_dir;
using mesh_test::write_file;
using nlohmann::json;

// The unit cube as glTF: 8 float positions (96 bytes), then 36 uint16 indices (72 bytes).
constexpr std::array<float, 24> kCorners{-0.5F, -0.5F, -0.5F, 0.5F,  -0.5F, -0.5F, 0.5F, 0.5F,
                                         -0.5F, -0.5F, 0.5F,  -0.5F, -0.5F, -0.5F, 0.5F, 0.5F,
                                         -0.5F, 0.5F,  0.5F,  0.5F,  0.5F,  -0.5F, 0.5F, 0.5F};
constexpr std::array<std::uint16_t, 36> kCubeIndices{0, 3, 2, 0, 2, 1, 4, 5, 6, 4, 6, 7,
                                                     0, 1, 5, 0, 5, 4, 3, 7, 6, 3, 6, 2,
                                                     0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};

std::string cube_buffer(const std::vector<std::uint16_t>& indices) {
  std::string bytes(sizeof kCorners, '\0');
  std::memcpy(bytes.data(), kCorners.data(), sizeof kCorners);
  for (const std::uint16_t i : indices) {
    bytes.push_back(static_cast<char>(i & 0xffU));
    bytes.push_back(static_cast<char>(i >> 8U));
  }
  return bytes;
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t group = 0;
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    for (std::size_t k = 0; k < 3; ++k) {
      group = (group << 8U) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0U);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out.push_back(k <= n ? kAlphabet[(group >> (18 - 6 * k)) & 63U] : '=');
    }
  }
  return out;
}

// The cube's document; `uri` for its one buffer (none: the GLB's BIN chunk).
json cube_doc(const std::vector<std::uint16_t>& indices, const std::string& uri) {
  const std::size_t index_bytes = 2 * indices.size();
  json buffer = {{"byteLength", 96 + index_bytes}};
  if (!uri.empty()) buffer["uri"] = uri;
  return {{"asset", {{"version", "2.0"}}},
          {"scene", 0},
          {"scenes", {{{"nodes", {0}}}}},
          {"nodes", {{{"mesh", 0}, {"name", "cube"}}}},
          {"meshes",
           {{{"name", "cube"},
             {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}}}}}}},
          {"accessors",
           {{{"bufferView", 0},
             {"componentType", 5126},
             {"count", 8},
             {"type", "VEC3"},
             {"min", {-0.5, -0.5, -0.5}},
             {"max", {0.5, 0.5, 0.5}}},
            {{"bufferView", 1},
             {"componentType", 5123},
             {"count", indices.size()},
             {"type", "SCALAR"}}}},
          {"bufferViews",
           {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 96}},
            {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", index_bytes}}}},
          {"buffers", {buffer}}};
}

std::vector<std::uint16_t> cube_indices() { return {kCubeIndices.begin(), kCubeIndices.end()}; }

std::string embedded(const std::vector<std::uint16_t>& indices) {
  return cube_doc(indices, "data:application/octet-stream;base64," + base64(cube_buffer(indices)))
      .dump();
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xffU));
}

std::string glb(std::string json_text, std::string bin) {
  while (json_text.size() % 4 != 0) json_text.push_back(' ');
  while (bin.size() % 4 != 0) bin.push_back('\0');
  std::string out = "glTF";
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(12 + 8 + json_text.size() + 8 + bin.size()));
  put_u32(out, static_cast<std::uint32_t>(json_text.size()));
  put_u32(out, 0x4E4F534AU);
  out += json_text;
  put_u32(out, static_cast<std::uint32_t>(bin.size()));
  put_u32(out, 0x004E4942U);
  out += bin;
  return out;
}

std::string cube_glb(const std::vector<std::uint16_t>& indices) {
  return glb(cube_doc(indices, "").dump(), cube_buffer(indices));
}

// A folder of its own under the scratch folder, for files a mesh refers to.
fs::path folder(const std::string& name) {
  const fs::path dir = scratch_dir() / name;
  fs::create_directories(dir);
  return dir;
}

void write_at(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void expect_message(const Result<TriMesh>& r, const std::string& fragment) {
  const Diagnostic d = expect_error(r);
  EXPECT_NE(d.message.find(fragment), std::string::npos)
      << "message: " << d.message << "\nwanted: " << fragment;
}

// The writers above are right: each form of the cube loads as 12 triangles.
TEST(GltfCheck, GeneratedCubesLoad) {
  for (const std::string& path : {write_file("gen_cube.gltf", embedded(cube_indices())),
                                  write_file("gen_cube.glb", cube_glb(cube_indices()))}) {
    const Result<TriMesh> r = import_mesh(path);
    ASSERT_TRUE(r.ok()) << path << "\n" << all_messages(r.diagnostics());
    EXPECT_EQ(r->faces.size(), 12u);
  }
}

// ---- item 1: nesting that overflows a recursive JSON reader --------------------------------

TEST(GltfCheck, JsonNestedTwoHundredThousandDeepIsLocated) {
  std::string text = "{\"asset\":{\"version\":\"2.0\"},\n\"extras\":";
  text += std::string(200000, '[') + std::string(200000, ']') + "}";
  const std::string path = write_file("deep.gltf", text);
  // 256 levels open: the asset's object and the root take two, the 255th '[' is the 257th.
  expect_error_at(import_mesh(path), path, 2, 10 + 255, "nests deeper than 256");
}

TEST(GltfCheck, BracketsInsideStringsDoNotCount) {
  json doc = json::parse(embedded(cube_indices()));
  doc["extras"] = {{"note", std::string(100000, '[')}};
  const Result<TriMesh> r = import_mesh(write_file("brackets_in_string.gltf", doc.dump()));
  EXPECT_TRUE(r.ok()) << all_messages(r.diagnostics());
}

TEST(GltfCheck, GlbJsonChunkNestedTooDeep) {
  std::string text = "{\"asset\":{\"version\":\"2.0\"},\"extras\":";
  text += std::string(100000, '{');
  const std::string path = write_file("deep.glb", glb(text, ""));
  expect_message(import_mesh(path), "nests deeper than 256 arrays and objects (line 1, column");
}

TEST(GltfCheck, JsonThatDoesNotParseIsLocated) {
  const std::string path = write_file("broken.gltf", "{\"asset\": {\"version\": \"2.0\"},\n  x}");
  expect_error_at(import_mesh(path), path, 2, 3, "glTF JSON does not parse");
}

TEST(GltfCheck, OnlyGltfTwoIsRead) {
  const std::string path = write_file("v1.gltf", "{\"asset\": {\"version\": \"1.0\"}}");
  expect_message(import_mesh(path), "only glTF 2.0 is read");
}

// ---- item 2: GLB lengths held against the file ---------------------------------------------

void set_u32(std::string& bytes, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) bytes[at + k] = static_cast<char>((v >> (8 * k)) & 0xffU);
}

TEST(GltfCheck, GlbChunkClaimingFourGigabytesIsRefusedBeforeAllocating) {
  std::string bytes = cube_glb(cube_indices());
  const std::size_t json_length =
      static_cast<unsigned char>(bytes[12]) + 256U * static_cast<unsigned char>(bytes[13]);
  std::string json_claims = bytes;
  set_u32(json_claims, 12, 0xFFFFFFF0U);
  std::string bin_claims = bytes;
  set_u32(bin_claims, 20 + json_length, 0xFFFFFFF0U);
  expect_message(import_mesh(write_file("json_4g.glb", json_claims)),
                 "GLB chunk 0 (JSON) claims 4294967280 bytes from byte 20; the file holds");
  expect_message(import_mesh(write_file("bin_4g.glb", bin_claims)),
                 "GLB chunk 1 (BIN) claims 4294967280 bytes");
}

TEST(GltfCheck, GlbHeaderLengthPastTheFile) {
  std::string bytes = cube_glb(cube_indices());
  const std::string size = std::to_string(bytes.size());
  set_u32(bytes, 8, 0x7FFFFFFFU);
  expect_message(import_mesh(write_file("header_long.glb", bytes)),
                 "GLB header claims 2147483647 bytes; the file is " + size + " bytes");
  expect_message(import_mesh(write_file("short.glb", "glTF\2\0\0")), "its header alone is 12");
  std::string v1 = cube_glb(cube_indices());
  set_u32(v1, 4, 1);
  expect_message(import_mesh(write_file("v1.glb", v1)), "GLB version 1");
}

// ---- item 2: files a glTF refers to --------------------------------------------------------

TEST(GltfCheck, BufferBesideTheMeshLoads) {
  const fs::path dir = folder("beside");
  write_at(dir / "cube.bin", cube_buffer(cube_indices()));
  write_at(dir / "cube.gltf", cube_doc(cube_indices(), "cube.bin").dump());
  const Result<TriMesh> r = import_mesh((dir / "cube.gltf").string());
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->faces.size(), 12u);
}

TEST(GltfCheck, BufferUriNamingAFifoIsRefusedPromptly) {
  const fs::path dir = folder("fifo_buffer");
  const fs::path fifo = dir / "cube.bin";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  write_at(dir / "cube.gltf", cube_doc(cube_indices(), "cube.bin").dump());
  expect_message(import_promptly((dir / "cube.gltf").string(), fifo.string()),
                 "buffers[0] uri 'cube.bin' is a FIFO, not a regular file");
}

TEST(GltfCheck, BufferOutsideTheMeshFolderIsRefused) {
  const fs::path dir = folder("outside/inner");
  write_at(scratch_dir() / "outside" / "secret.bin", cube_buffer(cube_indices()));
  write_at(dir / "up.gltf", cube_doc(cube_indices(), "../secret.bin").dump());
  expect_message(import_mesh((dir / "up.gltf").string()),
                 "uri '../secret.bin' is outside the mesh's folder");
  // A symlink beside the mesh that leads out of its folder is refused the same way.
  std::error_code ec;
  fs::create_symlink(scratch_dir() / "outside" / "secret.bin", dir / "link.bin", ec);
  ASSERT_FALSE(ec) << ec.message();
  write_at(dir / "link.gltf", cube_doc(cube_indices(), "link.bin").dump());
  expect_message(import_mesh((dir / "link.gltf").string()),
                 "uri 'link.bin' is outside the mesh's folder");
  write_at(dir / "absolute.gltf",
           cube_doc(cube_indices(), (scratch_dir() / "outside" / "secret.bin").string()).dump());
  expect_message(import_mesh((dir / "absolute.gltf").string()), "is an absolute path");
  write_at(dir / "remote.gltf", cube_doc(cube_indices(), "https://example.com/x.bin").dump());
  expect_message(import_mesh((dir / "remote.gltf").string()), "is not a file beside the mesh");
}

TEST(GltfCheck, ImageUriNamingADeviceIsRefusedButAMissingImageIsNot) {
  json doc = json::parse(embedded(cube_indices()));
  doc["images"] = {{{"uri", "missing.png"}}};
  const Result<TriMesh> missing = import_mesh(write_file("missing_image.gltf", doc.dump()));
  EXPECT_TRUE(missing.ok()) << all_messages(missing.diagnostics());
  doc["images"] = {{{"uri", "../../../../../../dev/zero"}}};
  expect_message(import_mesh(write_file("zero_image.gltf", doc.dump())),
                 "glTF images[0] uri '../../../../../../dev/zero' is outside the mesh's folder");
}

TEST(GltfCheck, BufferShorterThanItsByteLength) {
  json doc = json::parse(embedded(cube_indices()));
  doc["buffers"][0]["byteLength"] = 1000;
  expect_message(import_mesh(write_file("short_buffer.gltf", doc.dump())),
                 "buffer 0 declares byteLength 1000 but its data holds 168 bytes");
}

// ---- item 3: indices past the vertices, and accessors past their data ----------------------

TEST(GltfCheck, IndexPastTheVerticesNamesMeshPrimitiveAndPosition) {
  std::vector<std::uint16_t> indices = cube_indices();
  indices[5] = 8;
  const std::string fragment =
      "glTF mesh 0 ('cube') primitive 0: index 5 (of 36 in accessors[1]) is vertex 8 of a "
      "primitive with 8 vertices";
  expect_message(import_mesh(write_file("bad_index.gltf", embedded(indices))), fragment);
  expect_message(import_mesh(write_file("bad_index.glb", cube_glb(indices))), fragment);
  const fs::path dir = folder("bad_index_bin");
  write_at(dir / "cube.bin", cube_buffer(indices));
  write_at(dir / "cube.gltf", cube_doc(indices, "cube.bin").dump());
  expect_message(import_mesh((dir / "cube.gltf").string()), fragment);
}

TEST(GltfCheck, LastIndexPastTheVerticesIsFoundToo) {
  std::vector<std::uint16_t> indices = cube_indices();
  indices.back() = 65535;
  expect_message(import_mesh(write_file("last_index.gltf", embedded(indices))),
                 "index 35 (of 36 in accessors[1]) is vertex 65535");
}

TEST(GltfCheck, TriangleListNotAMultipleOfThree) {
  std::vector<std::uint16_t> indices = cube_indices();
  indices.pop_back();
  indices.pop_back();
  expect_message(import_mesh(write_file("ragged.gltf", embedded(indices))),
                 "draws 34 vertices as TRIANGLES, which is not a multiple of 3");
}

TEST(GltfCheck, AccessorPastItsBufferView) {
  json doc = json::parse(embedded(cube_indices()));
  doc["accessors"][1]["count"] = 1000000;
  expect_message(import_mesh(write_file("long_accessor.gltf", doc.dump())),
                 "accessors[1]: 1000000 elements of 2 bytes from byte 0 need 2000000 bytes; "
                 "bufferViews[1] has 72");
  doc = json::parse(embedded(cube_indices()));
  doc["bufferViews"][1]["byteOffset"] = 4000000000U;
  expect_message(import_mesh(write_file("far_view.gltf", doc.dump())), "runs past buffer 0");
}

TEST(GltfCheck, FloatIndicesAreRefused) {
  json doc = json::parse(embedded(cube_indices()));
  doc["accessors"][1]["componentType"] = 5126;
  doc["accessors"][1]["count"] = 18;
  expect_message(import_mesh(write_file("float_indices.gltf", doc.dump())),
                 "indices accessor is not a SCALAR of unsigned integers");
}

// ---- nodes must form trees -------------------------------------------------------------------

TEST(GltfCheck, NodeCyclesAndSharedChildrenAreRefused) {
  json doc = json::parse(embedded(cube_indices()));
  doc["nodes"] = {{{"mesh", 0}}, {{"children", {2}}}, {{"children", {1}}}};
  expect_message(import_mesh(write_file("node_cycle.gltf", doc.dump())),
                 "glTF node 1 is its own ancestor");
  // Each node's two references to the next: 2^40 placements were the tree expanded.
  json nodes = json::array();
  for (int k = 0; k < 40; ++k) nodes.push_back({{"children", {k + 1, k + 1}}});
  nodes.push_back({{"mesh", 0}});
  doc["nodes"] = nodes;
  expect_message(import_mesh(write_file("node_dag.gltf", doc.dump())),
                 "glTF node 1 is a child of node 0 and of node 0 (nodes must form trees)");
}

// ---- item 4: line and point primitives beside triangles ------------------------------------

TEST(GltfCheck, LinePrimitivesBesideTrianglesAreSkippedWithANotice) {
  json doc = json::parse(embedded(cube_indices()));
  doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", 0}}}, {"mode", 1}});
  const Result<TriMesh> r = import_mesh(write_file("with_lines.gltf", doc.dump()));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->faces.size(), 12u);
  EXPECT_NE(all_messages(r.diagnostics())
                .find("skipped 4 line and 0 point primitives (a modeller's drawn edges) in 1 mesh"),
            std::string::npos)
      << all_messages(r.diagnostics());
}

TEST(GltfCheck, OnlyPointsIsRefused) {
  json doc = json::parse(embedded(cube_indices()));
  doc["meshes"][0]["primitives"] = {{{"attributes", {{"POSITION", 0}}}, {"mode", 0}}};
  expect_message(import_mesh(write_file("points.gltf", doc.dump())),
                 "mesh file has no triangles, only 0 line and 8 point primitives");
}

}  // namespace
}  // namespace softplan
