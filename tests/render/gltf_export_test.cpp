// What goes into a GLB is what glTF can hold: a roadmap overlay with NaN, infinite or
// beyond-float points (a frame log from a damaged run, or edited by hand) gives a valid GLB
// without them and a notice that counts them; body positions beyond float range are refused.
// Valid means: tinygltf loads it, and every float in every accessor, every accessor min/max and
// every node translation is finite, each value inside its accessor's min/max.

#include "softplan/render/gltf_export.hpp"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "geometry/generators.hpp"

namespace softplan::render {
namespace {

// The problems of a GLB, "" when none.
std::string glb_problems(const std::vector<std::uint8_t>& glb, tinygltf::Model& model) {
  tinygltf::TinyGLTF loader;
  std::string error;
  std::string warning;
  if (!loader.LoadBinaryFromMemory(&model, &error, &warning, glb.data(),
                                   static_cast<unsigned>(glb.size())))
    return "tinygltf cannot load it: " + error;
  std::string problems;
  for (std::size_t a = 0; a < model.accessors.size(); ++a) {
    const tinygltf::Accessor& accessor = model.accessors[a];
    const std::string name = "accessor " + std::to_string(a);
    for (const double v : accessor.minValues)
      if (!std::isfinite(v)) problems += name + ": min not finite\n";
    for (const double v : accessor.maxValues)
      if (!std::isfinite(v)) problems += name + ": max not finite\n";
    if (accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) continue;
    const tinygltf::BufferView& view =
        model.bufferViews[static_cast<std::size_t>(accessor.bufferView)];
    const std::vector<unsigned char>& data =
        model.buffers[static_cast<std::size_t>(view.buffer)].data;
    const std::size_t width = static_cast<std::size_t>(
        tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type)));
    for (std::size_t i = 0; i < accessor.count * width; ++i) {
      float v = 0.0F;
      std::memcpy(&v, data.data() + view.byteOffset + accessor.byteOffset + 4 * i, 4);
      if (!std::isfinite(v)) {
        problems += name + ": value " + std::to_string(i) + " is not finite\n";
        break;
      }
      const std::size_t c = i % width;
      if (c < accessor.minValues.size() &&
          (double{v} < accessor.minValues[c] || double{v} > accessor.maxValues[c])) {
        problems += name + ": value " + std::to_string(i) + " outside its min/max\n";
        break;
      }
    }
  }
  for (const tinygltf::Node& node : model.nodes)
    for (const double v : node.translation)
      if (!std::isfinite(v)) problems += "node " + node.name + ": translation not finite\n";
  return problems;
}

// The points of the line mesh named `name` (0 when there is none).
std::size_t line_points(const tinygltf::Model& model, const std::string& name) {
  for (const tinygltf::Mesh& mesh : model.meshes)
    if (mesh.name == name)
      return model
          .accessors[static_cast<std::size_t>(mesh.primitives.at(0).attributes.at("POSITION"))]
          .count;
  return 0;
}

struct LoggedRun {
  Scene scene;
  FrameLogHeader header;
  std::vector<LoggedFrame> frames;
};

LoggedRun small_run() {
  LoggedRun run;
  run.scene.world.bounds = {{-20, -20, -20}, {20, 20, 20}};  // every milestone near the path
  const TriMesh body = make_icosphere(1, 0.2);
  run.header.node_count = static_cast<std::uint32_t>(body.vertices.size());
  run.header.faces = body.faces;
  run.frames.resize(2);
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    run.frames[k].time = 0.1 * static_cast<double>(k);
    run.frames[k].positions = body.vertices;
    run.frames[k].node_strain.assign(body.vertices.size(), 0.0);
  }
  return run;
}

// Four milestones in a square, linked round, and a path along two of them.
RoadmapOverlay square_overlay() {
  RoadmapOverlay o;
  o.milestones = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  o.links = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  o.removed_links = {{0, 2}};
  o.path = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}};
  o.active = Vec3{1, -1, 0};
  return o;
}

std::string notices_of(const Result<std::vector<std::uint8_t>>& glb) {
  std::string out;
  for (const Diagnostic& d : glb.diagnostics()) out += d.to_string() + "\n";
  return out;
}

TEST(GltfExport, ACleanOverlayIsDrawnWholeWithoutNotice) {
  const LoggedRun run = small_run();
  const RoadmapOverlay overlay = square_overlay();
  const Result<std::vector<std::uint8_t>> glb =
      export_run_glb(run.scene, run.header, run.frames, &overlay, Camera{}, 1.0);
  ASSERT_TRUE(glb.ok()) << notices_of(glb);
  EXPECT_TRUE(glb.diagnostics().empty()) << notices_of(glb);
  tinygltf::Model model;
  EXPECT_EQ(glb_problems(glb.value(), model), "");
  EXPECT_EQ(line_points(model, "roadmap"), 8U);
  EXPECT_EQ(line_points(model, "removed"), 2U);
  EXPECT_EQ(line_points(model, "path"), 4U);
}

// NaN, an infinity and a finite double no float can hold, in milestones, the path and the active
// point: a valid GLB without them and the lines that touch them, and one notice that counts them.
TEST(GltfExport, NonFiniteOverlayPointsAreLeftOutAndCounted) {
  const LoggedRun run = small_run();
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  RoadmapOverlay overlay = square_overlay();
  overlay.milestones[2] = {kNan, 1, 0};  // links 1-2 and 2-3, removed 0-2
  overlay.milestones.push_back({1e300, 0, 0});
  overlay.links.push_back({4, 0});  // to the 1e300 milestone
  overlay.path[2] = {1, kInf, 0};   // the second path segment
  overlay.active = Vec3{kNan, kNan, kNan};
  const Result<std::vector<std::uint8_t>> glb =
      export_run_glb(run.scene, run.header, run.frames, &overlay, Camera{}, 1.0);
  ASSERT_TRUE(glb.ok()) << notices_of(glb);
  tinygltf::Model model;
  EXPECT_EQ(glb_problems(glb.value(), model), "");
  ASSERT_EQ(glb.diagnostics().size(), 1U) << notices_of(glb);
  const Diagnostic& notice = glb.diagnostics().front();
  EXPECT_EQ(notice.severity, Severity::kNotice);
  EXPECT_EQ(notice.key, "overlay");
  EXPECT_NE(notice.message.find("holds 4 points that are NaN, infinite or beyond float range"),
            std::string::npos)
      << notice.message;
  EXPECT_NE(notice.message.find("the 5 lines that touch them"), std::string::npos)
      << notice.message;
  EXPECT_EQ(line_points(model, "roadmap"), 4U);  // 0-1 and 3-0
  EXPECT_EQ(line_points(model, "removed"), 0U);
  EXPECT_EQ(line_points(model, "path"), 2U);
}

// The body itself beyond float range is refused (exit 2 at the CLI), as a NaN body already was.
TEST(GltfExport, ABodyBeyondFloatRangeIsRefused) {
  LoggedRun run = small_run();
  run.frames[1].positions[5].y = 1e300;
  const Result<std::vector<std::uint8_t>> glb =
      export_run_glb(run.scene, run.header, run.frames, nullptr, Camera{}, 1.0);
  ASSERT_FALSE(glb.ok());
  EXPECT_NE(glb.diagnostics().front().message.find("beyond float range"), std::string::npos)
      << glb.diagnostics().front().message;
  run = small_run();
  run.frames[1].time = 1e300;
  EXPECT_FALSE(export_run_glb(run.scene, run.header, run.frames, nullptr, Camera{}, 1.0).ok());
}

// A frame's simulator clock that is not finite places a moving obstacle by the run clock instead.
TEST(GltfExport, ANonFiniteWorldTimeGivesFiniteTranslations) {
  LoggedRun run = small_run();
  Obstacle door;
  door.kind = ObstacleKind::kBox;
  door.name = "door";
  door.half_extents = {0.1, 0.5, 0.5};
  door.motion.kind = MotionKind::kLinear;
  door.motion.velocity = {0, 0, 0.5};
  run.scene.obstacles = {door};
  FrameStatus status;
  status.world_time = std::numeric_limits<double>::infinity();
  run.frames[1].status = status;
  const Result<std::vector<std::uint8_t>> glb =
      export_run_glb(run.scene, run.header, run.frames, nullptr, Camera{}, 1.0);
  ASSERT_TRUE(glb.ok()) << notices_of(glb);
  tinygltf::Model model;
  EXPECT_EQ(glb_problems(glb.value(), model), "");
}

}  // namespace
}  // namespace softplan::render
