// The GLB of `softplan view` (RUN_DIR/view/run.glb) read by a standard importer and held to the
// Khronos glTF validator's rules that can be checked here: Assimp imports it with
// aiProcess_ValidateDataStructure (meshes, vertex counts, morph targets and the animation's keys
// matching the body, the obstacles and the frame log), and the file itself is checked: the GLB
// header and chunks (4-byte aligned, lengths adding up), asset.version, every buffer view inside
// the buffer and every accessor inside its view and aligned, POSITION min/max present and equal to
// the data, indices within the vertex count, unit normals and rotation, increasing key times.

#include <assimp/anim.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "reliability/cli_runner.hpp"
#include "softplan/render/frame_log.hpp"
#include "support/cli.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using reliability::fresh_out_dir;
using reliability::run_cli;
using reliability::shell_quote;

// A drop beside a plane, a box, a sphere and a box moving along z: 0.5 s at 10 frames/s.
constexpr const char* kScene = R"(softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1.5, 1]}
obstacles:
  - {type: plane, name: ground, normal: [0, 1, 0], offset: 0}
  - {type: box, name: crate, center: [0.6, 0.2, 0], half_extents: [0.1, 0.2, 0.1]}
  - {type: sphere, name: ball, center: [-0.6, 0.2, 0], radius: 0.15}
  - type: box
    name: cart
    center: [0, 0.1, -0.7]
    half_extents: [0.1, 0.1, 0.1]
    motion: {type: linear, velocity: [0, 0, 0.2]}
body:
  mesh: {type: icosphere, level: 2, radius: 0.25}
  position: [0, 0.6, 0]
  stiffness: 100
simulation:
  dt: 0.002
  max_time: 0.5
render:
  width: 40
  height: 30
  fps: 10
)";

// Static obstacles as the renderer draws them, three vertices a triangle: the plane (2), the box
// (12), the 24 × 48 sphere (2208); the moving box on its own.
constexpr unsigned kStaticObstacleVertices = 3 * (2 + 12 + 2208);
constexpr unsigned kMovingBoxVertices = 3 * 12;

std::vector<std::uint8_t> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const std::string s = bytes.str();
  return {s.begin(), s.end()};
}

std::uint32_t u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// The GLB's two chunks: the JSON and the binary buffer.
struct Glb {
  json gltf;
  std::vector<std::uint8_t> bin;
};

class ViewGlb : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = fresh_out_dir("view_glb");
    const fs::path scene = dir / "drop.yaml";
    std::ofstream(scene) << kScene;
    run_ = dir / "run";
    const auto run = run_cli("run " + shell_quote(scene.string()) + " --out " +
                             shell_quote(run_.string()) + " --frames");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const auto view = run_cli("view " + shell_quote(run_.string()));
    ASSERT_EQ(view.exit_code, 0) << view.output;
    glb_path_ = run_ / "view" / "run.glb";
    Result<render::FrameLogReader> log =
        render::FrameLogReader::open((run_ / render::kFrameLogFileName).string());
    ASSERT_TRUE(log.ok());
    header_ = log->header();
    render::LoggedFrame frame;
    frames_ = 0;
    while (log->next(frame).value()) ++frames_;
  }
  static inline fs::path run_;
  static inline fs::path glb_path_;
  static inline render::FrameLogHeader header_;
  static inline std::size_t frames_ = 0;
};

const aiMesh* find_mesh(const aiScene& scene, const std::string& name) {
  for (unsigned i = 0; i < scene.mNumMeshes; ++i)
    if (scene.mMeshes[i]->mName.C_Str() == name) return scene.mMeshes[i];
  return nullptr;
}

std::string mesh_names(const aiScene& scene) {
  std::string names;
  for (unsigned i = 0; i < scene.mNumMeshes; ++i)
    names += std::string(scene.mMeshes[i]->mName.C_Str()) + " (" +
             std::to_string(scene.mMeshes[i]->mNumVertices) + ") ";
  return names;
}

TEST_F(ViewGlb, AssimpImportsItAndItsMeshesAreTheRunsBodyAndObstacles) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(glb_path_.string(), aiProcess_ValidateDataStructure);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  EXPECT_EQ(scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE, 0U);
  const aiMesh* body = find_mesh(*scene, "body");
  ASSERT_NE(body, nullptr) << mesh_names(*scene);
  EXPECT_EQ(body->mNumVertices, header_.node_count);
  EXPECT_EQ(body->mNumFaces, header_.faces.size());
  EXPECT_EQ(body->mNumAnimMeshes, frames_) << "one morph target per frame";
  EXPECT_TRUE(body->HasNormals());
  EXPECT_TRUE(body->HasVertexColors(0));
  const aiMesh* obstacles = find_mesh(*scene, "obstacles");
  ASSERT_NE(obstacles, nullptr) << mesh_names(*scene);
  EXPECT_EQ(obstacles->mNumVertices, kStaticObstacleVertices);
  const aiMesh* cart = find_mesh(*scene, "moving obstacle cart");
  ASSERT_NE(cart, nullptr) << mesh_names(*scene);
  EXPECT_EQ(cart->mNumVertices, kMovingBoxVertices);
}

TEST_F(ViewGlb, AssimpSeesTheAnimationWithAKeyPerFrame) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(glb_path_.string(), aiProcess_ValidateDataStructure);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumAnimations, 1U);
  const aiAnimation& run = *scene->mAnimations[0];
  EXPECT_STREQ(run.mName.C_Str(), "run");
  ASSERT_EQ(run.mNumMorphMeshChannels, 1U) << "the body's morph weights";
  EXPECT_EQ(run.mMorphMeshChannels[0]->mNumKeys, frames_);
  ASSERT_EQ(run.mNumChannels, 1U) << "the moving box's translation";
  EXPECT_EQ(run.mChannels[0]->mNumPositionKeys, frames_);
  // Frame k shows target k alone; the box moves 0.2 m/s along z.
  const aiMeshMorphKey& last = run.mMorphMeshChannels[0]->mKeys[frames_ - 1];
  ASSERT_EQ(last.mNumValuesAndWeights, frames_);
  for (unsigned k = 0; k < frames_; ++k) EXPECT_EQ(last.mWeights[k], k + 1 == frames_ ? 1.0 : 0.0);
  const aiVectorKey& moved = run.mChannels[0]->mPositionKeys[frames_ - 1];
  EXPECT_NEAR(moved.mValue.z, 0.2 * 0.5, 0.02);
}

// The GLB's header and chunks (glTF 2.0, "GLB File Format Specification"): magic, version 2,
// the total length, a JSON chunk then a BIN chunk, each of a length that is a multiple of 4.
Glb read_glb(const fs::path& file, std::vector<std::string>& problems) {
  const std::vector<std::uint8_t> b = read_bytes(file);
  Glb glb;
  if (b.size() < 28 || std::memcmp(b.data(), "glTF", 4) != 0) {
    problems.push_back("not a GLB");
    return glb;
  }
  if (u32(b, 4) != 2) problems.push_back("version " + std::to_string(u32(b, 4)));
  if (u32(b, 8) != b.size()) problems.push_back("header length is not the file's");
  const std::uint32_t json_length = u32(b, 12);
  if (u32(b, 16) != 0x4E4F534AU) problems.push_back("first chunk is not JSON");
  if (json_length % 4 != 0) problems.push_back("JSON chunk length not a multiple of 4");
  const std::size_t bin_at = 20 + std::size_t{json_length};
  if (bin_at + 8 > b.size()) {
    problems.push_back("no BIN chunk");
    return glb;
  }
  glb.gltf = json::parse(b.begin() + 20, b.begin() + static_cast<std::ptrdiff_t>(bin_at), nullptr,
                         /*allow_exceptions=*/false);
  const std::uint32_t bin_length = u32(b, bin_at);
  if (u32(b, bin_at + 4) != 0x004E4942U) problems.push_back("second chunk is not BIN");
  if (bin_length % 4 != 0) problems.push_back("BIN chunk length not a multiple of 4");
  if (bin_at + 8 + bin_length != b.size()) problems.push_back("chunks do not add up to the file");
  if (bin_at + 8 + bin_length <= b.size())
    glb.bin.assign(b.begin() + static_cast<std::ptrdiff_t>(bin_at + 8),
                   b.begin() + static_cast<std::ptrdiff_t>(bin_at + 8 + bin_length));
  return glb;
}

std::size_t component_bytes(int type) {
  switch (type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    default:
      return 4;
  }
}

std::size_t type_components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  return 16;
}

// An accessor's values as doubles (floats and unsigned integers), after checking that it lies
// inside its buffer view, which lies inside the buffer, aligned to its component size.
std::vector<double> accessor_values(const Glb& glb, int index, std::vector<std::string>& problems) {
  const std::string name = "accessor " + std::to_string(index);
  const json& a = glb.gltf["accessors"][index];
  const json& view = glb.gltf["bufferViews"][a["bufferView"].get<int>()];
  const std::size_t component = component_bytes(a["componentType"]);
  const std::size_t components = type_components(a["type"]);
  const std::size_t count = a["count"];
  const std::size_t view_offset = view.value("byteOffset", 0);
  const std::size_t view_length = view["byteLength"];
  const std::size_t offset = a.value("byteOffset", 0);
  const std::size_t stride = view.value("byteStride", component * components);
  if (view_offset + view_length > glb.gltf["buffers"][0]["byteLength"].get<std::size_t>())
    problems.push_back(name + ": its buffer view reaches past the buffer");
  if ((view_offset + offset) % component != 0) problems.push_back(name + ": misaligned");
  if (count == 0 || offset + stride * (count - 1) + component * components > view_length) {
    problems.push_back(name + ": empty or reaches past its buffer view");
    return {};
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t c = 0; c < components; ++c) {
      const std::uint8_t* p = glb.bin.data() + view_offset + offset + i * stride + c * component;
      if (a["componentType"] == 5126) {
        float f = 0;
        std::memcpy(&f, p, 4);
        values.push_back(f);
      } else {
        std::uint32_t v = 0;
        std::memcpy(&v, p, component);
        values.push_back(v);
      }
    }
  }
  return values;
}

// min and max present and equal to the data's, per component (the validator compares exactly).
void check_bounds(const Glb& glb, int index, std::vector<std::string>& problems) {
  const json& a = glb.gltf["accessors"][index];
  const std::string name = "accessor " + std::to_string(index);
  if (!a.contains("min") || !a.contains("max")) {
    problems.push_back(name + ": no min/max");
    return;
  }
  const std::vector<double> values = accessor_values(glb, index, problems);
  const std::size_t n = type_components(a["type"]);
  for (std::size_t c = 0; c < n; ++c) {
    double lo = 1e300;
    double hi = -1e300;
    for (std::size_t i = c; i < values.size(); i += n) {
      lo = std::min(lo, values[i]);
      hi = std::max(hi, values[i]);
    }
    if (a["min"][c].get<double>() != lo || a["max"][c].get<double>() != hi)
      problems.push_back(name + ": min/max do not match the data");
  }
}

// The views an accessor used as `target` (34962 vertex data, 34963 indices, 0 neither) declare.
void check_view_target(const Glb& glb, int accessor, int target,
                       std::vector<std::string>& problems) {
  const json& view =
      glb.gltf["bufferViews"][glb.gltf["accessors"][accessor]["bufferView"].get<int>()];
  const int declared = view.value("target", 0);
  if (declared != 0 && declared != target)
    problems.push_back("accessor " + std::to_string(accessor) + ": buffer view target " +
                       std::to_string(declared) + ", used as " + std::to_string(target));
}

void check_primitive(const Glb& glb, const json& mesh, const json& prim,
                     std::vector<std::string>& problems) {
  const std::string name = "mesh " + mesh.value("name", std::string("?"));
  const int position = prim["attributes"]["POSITION"];
  check_bounds(glb, position, problems);
  const std::size_t vertices = glb.gltf["accessors"][position]["count"];
  for (const auto& [attribute, index] : prim["attributes"].items()) {
    const json& a = glb.gltf["accessors"][index.get<int>()];
    check_view_target(glb, index, 34962, problems);
    if (a["count"].get<std::size_t>() != vertices)
      problems.push_back(name + ": " + attribute + " count differs from POSITION's");
    if (attribute == "COLOR_0" && a["componentType"] != 5126 && !a.value("normalized", false))
      problems.push_back(name + ": COLOR_0 of integers not normalized");
    if (attribute == "NORMAL") {
      const std::vector<double> n = accessor_values(glb, index, problems);
      for (std::size_t i = 0; i + 2 < n.size(); i += 3)
        if (std::abs(std::hypot(n[i], n[i + 1], n[i + 2]) - 1.0) > 5e-4) {
          problems.push_back(name + ": a normal is not of unit length");
          break;
        }
    }
  }
  const int mode = prim.value("mode", 4);
  std::size_t corners = vertices;
  if (prim.contains("indices")) {
    check_view_target(glb, prim["indices"], 34963, problems);
    const std::vector<double> indices = accessor_values(glb, prim["indices"], problems);
    corners = indices.size();
    if (std::any_of(indices.begin(), indices.end(),
                    [&](double i) { return i >= static_cast<double>(vertices); }))
      problems.push_back(name + ": an index past the vertex count");
  }
  if ((mode == 4 && corners % 3 != 0) || (mode == 1 && corners % 2 != 0))
    problems.push_back(name + ": corner count does not fit the primitive mode");
  const std::size_t targets = prim.contains("targets") ? prim["targets"].size() : 0;
  for (std::size_t t = 0; t < targets; ++t) {
    const int target = prim["targets"][t]["POSITION"];
    check_bounds(glb, target, problems);
    if (glb.gltf["accessors"][target]["count"].get<std::size_t>() != vertices)
      problems.push_back(name + ": a morph target's count differs from POSITION's");
  }
  if (mesh.contains("weights") && mesh["weights"].size() != targets)
    problems.push_back(name + ": weights and targets differ in number");
}

void check_animation(const Glb& glb, const json& animation, std::vector<std::string>& problems) {
  for (const json& channel : animation["channels"]) {
    const json& sampler = animation["samplers"][channel["sampler"].get<int>()];
    const int input = sampler["input"];
    const int output = sampler["output"];
    check_bounds(glb, input, problems);
    check_view_target(glb, input, 0, problems);
    check_view_target(glb, output, 0, problems);
    const std::vector<double> times = accessor_values(glb, input, problems);
    for (std::size_t i = 1; i < times.size(); ++i)
      if (!(times[i] > times[i - 1])) problems.push_back("animation: key times do not increase");
    std::size_t per_key = 1;
    if (channel["target"]["path"] == "weights") {
      const json& node = glb.gltf["nodes"][channel["target"]["node"].get<int>()];
      per_key = glb.gltf["meshes"][node["mesh"].get<int>()]["primitives"][0]["targets"].size();
    }
    if (glb.gltf["accessors"][output]["count"].get<std::size_t>() != times.size() * per_key)
      problems.push_back("animation: output count does not match the keys");
  }
}

TEST_F(ViewGlb, TheFileKeepsTheGlbLayoutAndTheValidatorsRules) {
  std::vector<std::string> problems;
  const Glb glb = read_glb(glb_path_, problems);
  ASSERT_TRUE(problems.empty()) << problems.front();
  ASSERT_TRUE(glb.gltf.is_object());
  EXPECT_EQ(glb.gltf["asset"]["version"], "2.0");
  ASSERT_EQ(glb.gltf["buffers"].size(), 1U);
  const json& buffer = glb.gltf["buffers"][0];
  EXPECT_FALSE(buffer.contains("uri")) << "the GLB's buffer is its BIN chunk";
  const std::size_t length = buffer["byteLength"];
  EXPECT_LE(length, glb.bin.size());
  EXPECT_LT(glb.bin.size() - length, 4U) << "the BIN chunk pads the buffer by at most 3 bytes";
  for (const json& mesh : glb.gltf["meshes"])
    for (const json& prim : mesh["primitives"]) check_primitive(glb, mesh, prim, problems);
  for (const json& animation : glb.gltf["animations"]) check_animation(glb, animation, problems);
  for (const json& node : glb.gltf["nodes"]) {
    if (!node.contains("rotation")) continue;
    const json& q = node["rotation"];
    double sum = 0.0;
    for (const json& c : q) sum += c.get<double>() * c.get<double>();
    const double len = std::sqrt(sum);
    if (std::abs(len - 1.0) > 1e-6) problems.push_back("node rotation is not a unit quaternion");
  }
  std::string all;
  for (const std::string& p : problems) all += p + "\n";
  EXPECT_TRUE(problems.empty()) << all;
}

}  // namespace
}  // namespace softplan
