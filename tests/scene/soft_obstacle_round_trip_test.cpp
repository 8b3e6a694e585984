// A scene file with two soft obstacles (a ball and an anchored sheet) read back into the Scene the
// simulators build from: the values written, the placed rest mesh and pins the loader checked are
// the ones build_soft_obstacle_model makes, node for node; an override edits an item like any
// other key; and the documentation's example loads.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "geometry/measures.hpp"
#include "scene/soft_obstacle_placement.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/geometry/mat3.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

std::string all_messages(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) out += d.to_string() + "\n";
  return out;
}

const std::string kTwoSoftObstacles = R"(softplan: 1
name: soft_world
world: {bounds: {min: [-3, -1, -3], max: [3, 3, 3]}}
task: {start: [-2, 0.5, 0], goal: [2, 0.5, 0]}
body: {mesh: {type: icosphere, level: 2, radius: 0.25}}
obstacles:
  - {type: plane, name: floor, normal: [0, 1, 0], offset: -0.5}
soft_obstacles:
  - name: ball
    mesh: {type: icosphere, level: 2, radius: 0.3}
    position: [0.8, 0.3, 1.2]
    mass: 0.5
    stiffness: 400
    gas_amount: 6
    limits: {max_spring_strain: 0.25, min_volume_ratio: 0.6}
  - name: curtain
    mesh: {type: sheet, size: [1.2, 1.6], resolution: 6}
    position: [0, 0.8, 0]
    rotation_deg: [0, 90, 0]
    mass: 0.2
    stiffness: 150
    bending_stiffness: 5
    anchors:
      - {min: [-0.1, 1.55, -0.7], max: [0.1, 1.65, 0.7]}
    limits: {max_spring_strain: 0.4}
planner: {soft_cost: 3, soft_obstacles: cost}
)";

// Written to a file and loaded from it, as `softplan run` does.
Result<Scene> load_written(const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("softplan_soft_round_trip_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "soft_world.yaml";
  {
    std::ofstream out(file);
    out << text;
  }
  Result<Scene> r = load_scene(file.string());
  std::filesystem::remove_all(dir);
  return r;
}

TEST(SoftObstacleRoundTrip, TheFileIsTheSceneTheSimulatorsBuild) {
  const Result<Scene> r = load_written(kTwoSoftObstacles);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const Scene& scene = r.value();
  EXPECT_TRUE(r.diagnostics().empty()) << all_messages(r.diagnostics());
  ASSERT_EQ(scene.soft_obstacles.size(), 2u);
  EXPECT_EQ(scene.planner.soft_cost, 3.0);

  const SoftObstacle& ball = scene.soft_obstacles[0];
  EXPECT_EQ(ball.name, "ball");
  EXPECT_EQ(ball.location.line, 9);
  EXPECT_EQ(ball.body.mass, 0.5);
  EXPECT_EQ(ball.body.stiffness, 400.0);
  EXPECT_EQ(ball.body.gas_amount, 6.0);
  EXPECT_EQ(ball.limits.max_spring_strain, 0.25);
  EXPECT_EQ(ball.limits.min_volume_ratio, 0.6);
  EXPECT_TRUE(ball.anchors.empty());

  const SoftObstacle& curtain = scene.soft_obstacles[1];
  EXPECT_EQ(curtain.name, "curtain");
  EXPECT_EQ(curtain.location.line, 16);
  EXPECT_EQ(curtain.body.mesh_kind, BodyMeshKind::kSheet);
  EXPECT_EQ(curtain.body.gas_amount, 0.0);
  EXPECT_EQ(curtain.body.bending_stiffness, 5.0);
  EXPECT_EQ(curtain.rotation_deg, (Vec3{0, 90, 0}));
  ASSERT_EQ(curtain.anchors.size(), 1u);
  EXPECT_EQ(curtain.limits.max_spring_strain, 0.4);
  EXPECT_FALSE(curtain.limits.min_volume_ratio.has_value());

  for (std::size_t i = 0; i < scene.soft_obstacles.size(); ++i) {
    const SoftObstacle& o = scene.soft_obstacles[i];
    Result<SoftBodyModel> model = build_soft_obstacle_model(scene, i);
    ASSERT_TRUE(model.ok()) << all_messages(model.diagnostics());
    // The loader's placement is the model's, bit for bit.
    EXPECT_EQ(model->rest_positions, placed_rest_mesh(o).vertices) << o.name;
    EXPECT_EQ(model->faces, o.body.mesh.faces) << o.name;
    EXPECT_EQ(model->pinned, anchored_nodes(model->rest_positions, o.anchors)) << o.name;
    EXPECT_NEAR(model->total_mass, o.body.mass, 1e-12) << o.name;
    const Vec3 centroid = vertex_centroid(model->rest_positions);
    EXPECT_NEAR(norm(centroid - o.body.position), 0.0, 1e-12) << o.name;
  }
  // The ball is pressurised and free; the curtain hangs from its top row (7 nodes along z at
  // y = 1.6, the sheet's height turned upright), nothing else pinned.
  const SoftBodyModel ball_model = build_soft_obstacle_model(scene, 0).value();
  EXPECT_TRUE(ball_model.pinned.empty());
  EXPECT_GT(ball_model.rest_volume, 0.0);
  const SoftBodyModel curtain_model = build_soft_obstacle_model(scene, 1).value();
  ASSERT_EQ(curtain_model.pinned.size(), 49u);
  std::size_t pinned = 0;
  for (std::size_t v = 0; v < curtain_model.pinned.size(); ++v) {
    if (curtain_model.pinned[v] == 0) {
      EXPECT_GT(curtain_model.inverse_masses[v], 0.0);
      continue;
    }
    ++pinned;
    EXPECT_NEAR(curtain_model.rest_positions[v].y, 1.6, 1e-12);
    EXPECT_NEAR(curtain_model.rest_positions[v].x, 0.0, 1e-12);
    EXPECT_EQ(curtain_model.inverse_masses[v], 0.0);
    EXPECT_GT(curtain_model.masses[v], 0.0);
  }
  EXPECT_EQ(pinned, 7u);
  const Aabb span = bounding_box(curtain_model.rest_positions);
  EXPECT_NEAR(span.max.z - span.min.z, 1.2, 1e-12);
  EXPECT_NEAR(span.max.x - span.min.x, 0.0, 1e-12);
}

// An override reaches an item by its index, and is validated as the file is.
TEST(SoftObstacleRoundTrip, OverridesEditAnItem) {
  const std::vector<SceneOverride> edits{{"soft_obstacles.1.mass", "0.3"},
                                         {"soft_obstacles.0.rotation_deg", "[0, 0, 45]"}};
  const Result<Scene> r = load_scene_with_overrides(kTwoSoftObstacles, "soft_world.yaml", edits);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->soft_obstacles[1].body.mass, 0.3);
  const Vec3 probe{1, 0, 0};
  EXPECT_EQ(r->soft_obstacles[0].rotation * probe, rotation_from_euler_deg({0, 0, 45}) * probe);
  const std::vector<SceneOverride> gas{{"soft_obstacles.1.gas_amount", "2"}};
  const Result<Scene> bad = load_scene_with_overrides(kTwoSoftObstacles, "soft_world.yaml", gas);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(all_messages(bad.diagnostics())
                .find("soft_obstacles[1].gas_amount: a sheet is an open mesh and holds no gas"),
            std::string::npos)
      << all_messages(bad.diagnostics());
}

// The example under docs/scene-format.md's `soft_obstacles` heading loads beside a body.
TEST(SoftObstacleRoundTrip, TheDocumentedExampleLoads) {
  std::ifstream in(std::string(SOFTPLAN_SOURCE_DIR) + "/docs/scene-format.md");
  ASSERT_TRUE(in.good());
  std::string yaml;
  bool in_section = false;
  bool in_example = false;
  for (std::string line; std::getline(in, line);) {
    if (line == "## `soft_obstacles`") in_section = true;
    if (in_section && !in_example && line == "```yaml") {
      in_example = true;
    } else if (in_example && line == "```") {
      break;
    } else if (in_example) {
      yaml += line + "\n";
    }
  }
  ASSERT_FALSE(yaml.empty());
  const Result<Scene> r = load_scene_from_string(
      "softplan: 1\nbody: {position: [-2, 0.5, 0]}\n" + yaml, "doc_soft_example.yaml");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_TRUE(r.diagnostics().empty()) << all_messages(r.diagnostics());
  ASSERT_EQ(r->soft_obstacles.size(), 2u);
  EXPECT_EQ(r->soft_obstacles[0].body.mesh_kind, BodyMeshKind::kSheet);
  const std::vector<std::uint8_t> pinned =
      anchored_nodes(placed_rest_mesh(r->soft_obstacles[0]).vertices, r->soft_obstacles[0].anchors);
  EXPECT_EQ(std::count(pinned.begin(), pinned.end(), 1), 17);
  EXPECT_EQ(r->soft_obstacles[1].limits.max_spring_strain, 0.3);
}

}  // namespace
}  // namespace softplan
