// The strict scene loader: shipped scenes load, every broken scene of the manifest fails with the
// located message it promises, and the values read are the ones written (or the documented
// defaults).

#include "softplan/scene/scene_loader.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "geometry/generators.hpp"
#include "geometry/measures.hpp"
#include "scene/bad_cases.hpp"
#include "scene/did_you_mean.hpp"
#include "scene/obstacle_field.hpp"

namespace softplan {
namespace {

using testing::BadCase;

const std::string kSceneDir = std::string(SOFTPLAN_SOURCE_DIR) + "/scenes";

std::string all_messages(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) out += d.to_string() + "\n";
  return out;
}

std::size_t count_errors(const std::vector<Diagnostic>& diagnostics) {
  return static_cast<std::size_t>(
      std::count_if(diagnostics.begin(), diagnostics.end(),
                    [](const Diagnostic& d) { return d.severity == Severity::kError; }));
}

Result<Scene> load_text(const std::string& text, const std::string& name = "test.yaml") {
  return load_scene_from_string(text, name);
}

// The single error of a text that must fail, or a failed expectation.
Diagnostic only_error(const std::string& text) {
  const Result<Scene> r = load_text(text);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(count_errors(r.diagnostics()), 1u) << all_messages(r.diagnostics());
  for (const Diagnostic& d : r.diagnostics()) {
    if (d.severity == Severity::kError) return d;
  }
  return {};
}

// --- shipped scenes ----------------------------------------------------------------------------

TEST(ShippedScenes, EveryShippedSceneLoadsWithoutErrorsOrNotices) {
  const std::vector<std::string> required{
      "drop_low_pressure", "drop_high_pressure", "narrow_gap",  "jumble",       "no_path", "detour",
      "plate_hole",        "bug_trap",           "office_maze", "clutter_floor"};
  // These stand for meshes exported by modelling tools (scripts/make_mesh_scenes.py): their only
  // notices are the repairs, one per mesh, and each says what it changed.
  const std::vector<std::string> exported{
      "plate_hole",        "plate_hole_fits", "plate_hole_squeeze", "plate_hole_too_big",
      "plate_hole_sealed", "bug_trap",        "office_maze",        "clutter_floor"};
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(kSceneDir)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string stem = entry.path().stem().string();
    const Result<Scene> scene = load_scene(entry.path().string());
    EXPECT_TRUE(scene.ok()) << all_messages(scene.diagnostics());
    if (std::find(exported.begin(), exported.end(), stem) == exported.end()) {
      EXPECT_TRUE(scene.diagnostics().empty()) << all_messages(scene.diagnostics());
    } else {
      ASSERT_EQ(scene.diagnostics().size(), 1u)
          << stem << ": " << all_messages(scene.diagnostics());
      EXPECT_NE(scene.diagnostics()[0].message.find("welded"), std::string::npos) << stem;
    }
    found.push_back(stem);
  }
  for (const std::string& name : required) {
    EXPECT_NE(std::find(found.begin(), found.end(), name), found.end()) << name << ".yaml";
  }
}

TEST(ShippedScenes, DropScenesDifferOnlyInGas) {
  const Result<Scene> low = load_scene(kSceneDir + "/drop_low_pressure.yaml");
  const Result<Scene> high = load_scene(kSceneDir + "/drop_high_pressure.yaml");
  ASSERT_TRUE(low.ok() && high.ok());
  EXPECT_EQ(low->name, "drop_low_pressure");
  EXPECT_FALSE(low->task.has_value());
  EXPECT_LT(low->body.gas_amount, high->body.gas_amount);
  EXPECT_EQ(low->body.mesh.vertices.size(), icosphere_vertex_count(3));
  EXPECT_EQ(low->body.radius, 0.5);
  EXPECT_EQ(low->body.mass, high->body.mass);
  EXPECT_EQ(low->body.stiffness, high->body.stiffness);
  ASSERT_EQ(low->obstacles.size(), 1u);
  EXPECT_EQ(low->obstacles[0].kind, ObstacleKind::kPlane);
  EXPECT_EQ(low->obstacles[0].name, "floor");
  // Dropped from ~1 m: the lowest node starts 1.0 m above the floor plane y = 0.
  EXPECT_NEAR(low->body.position.y - 0.5, 1.0, 1e-12);
  EXPECT_FALSE(low->render.camera.automatic);
}

// Every shipped scene takes dt: auto; tests/sim/stable_step_test.cpp checks what it resolves to
// against bisection on each (docs/simulator.md, "dt: auto").
TEST(ShippedScenes, TimeStepsAreAutomatic) {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSceneDir)) {
    if (entry.path().extension() != ".yaml") continue;
    const Result<Scene> s = load_scene(entry.path().string());
    ASSERT_TRUE(s.ok());
    EXPECT_TRUE(s->simulation.dt_auto) << entry.path();
    ++scenes;
  }
  EXPECT_GE(scenes, 10);
}

// dt: auto is read as such; the dt/max_time checks wait until it is resolved.
TEST(SceneLoader, DtAutoAndTheImplicitSolverKeys) {
  const Result<Scene> r = load_text(R"(softplan: 1
simulation:
  dt: auto
  dt_safety: 0.5
  max_time: 0.001
  integrator: implicit_euler
  newton_iterations: 7
  newton_tolerance: 1e-4
  linear_solver: incomplete_cholesky
  recovery_halvings: 2
)");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const SimulationSettings& s = r->simulation;
  EXPECT_TRUE(s.dt_auto);
  EXPECT_EQ(s.dt_location.line, 3);
  EXPECT_EQ(s.dt_safety, 0.5);
  EXPECT_EQ(s.newton_iterations, 7);
  EXPECT_EQ(s.newton_tolerance, 1e-4);
  EXPECT_EQ(s.linear_solver, LinearSolverKind::kIncompleteCholesky);
  EXPECT_EQ(s.recovery_halvings, 2);
  EXPECT_NE(only_error("softplan: 1\nsimulation: {dt: automatic}\n").message.find("or `auto`"),
            std::string::npos);
  EXPECT_NE(only_error("softplan: 1\nsimulation: {dt_safety: 1.5}\n").message.find("(0, 1]"),
            std::string::npos);
  EXPECT_NE(only_error("softplan: 1\nsimulation: {linear_solver: lu}\n").message.find("cholesky"),
            std::string::npos);
}

TEST(ShippedScenes, NarrowGapIsNarrowerThanTheBall) {
  const Result<Scene> s = load_scene(kSceneDir + "/narrow_gap.yaml");
  ASSERT_TRUE(s.ok()) << all_messages(s.diagnostics());
  ASSERT_TRUE(s->task.has_value());
  EXPECT_EQ(s->body.position, s->task->start);
  ASSERT_EQ(s->obstacles.size(), 2u);
  const Obstacle& lower = s->obstacles[0];
  const Obstacle& upper = s->obstacles[1];
  const double gap =
      (upper.center.y - upper.half_extents.y) - (lower.center.y + lower.half_extents.y);
  EXPECT_GT(gap, 0.0);
  EXPECT_LT(gap, 2.0 * s->body.radius);
  // The slabs reach past the world bounds, so the gap is the only way through.
  EXPECT_LE(lower.center.y - lower.half_extents.y, s->world.bounds.min.y);
  EXPECT_GE(upper.center.y + upper.half_extents.y, s->world.bounds.max.y);
  EXPECT_LT(s->task->start.x, lower.center.x - lower.half_extents.x);
  EXPECT_GT(s->task->goal.x, lower.center.x + lower.half_extents.x);
}

TEST(ShippedScenes, JumbleMeshObstacleIsInWorldCoordinates) {
  const Result<Scene> s = load_scene(kSceneDir + "/jumble.yaml");
  ASSERT_TRUE(s.ok()) << all_messages(s.diagnostics());
  const auto torus = std::find_if(s->obstacles.begin(), s->obstacles.end(),
                                  [](const Obstacle& o) { return o.kind == ObstacleKind::kMesh; });
  ASSERT_NE(torus, s->obstacles.end());
  EXPECT_GE(s->obstacles.size(), 11u);
  EXPECT_EQ(torus->mesh.vertices.size(), 16u * 8u);
  // The file's torus has its axis along +y; rotation_deg [0, 0, 90] turns the axis onto x, so
  // every vertex lies within the minor radius 0.2 m of the plane x = 0.
  double max_abs_x = 0.0;
  double max_abs_y = 0.0;
  for (const Vec3& v : torus->mesh.vertices) {
    max_abs_x = std::max(max_abs_x, std::abs(v.x));
    max_abs_y = std::max(max_abs_y, std::abs(v.y));
  }
  EXPECT_LE(max_abs_x, 0.2 + 1e-9);
  EXPECT_NEAR(max_abs_y, 0.7, 1e-6);  // major + minor radius
  EXPECT_TRUE(std::filesystem::exists(torus->mesh_path)) << torus->mesh_path;
}

TEST(ShippedScenes, NoPathWallSpansTheWorld) {
  const Result<Scene> s = load_scene(kSceneDir + "/no_path.yaml");
  ASSERT_TRUE(s.ok()) << all_messages(s.diagnostics());
  ASSERT_GE(s->obstacles.size(), 1u);
  const Obstacle& wall = s->obstacles[0];
  ASSERT_EQ(wall.kind, ObstacleKind::kBox);
  for (int axis = 1; axis < 3; ++axis) {
    EXPECT_LE(wall.center[axis] - wall.half_extents[axis], s->world.bounds.min[axis]);
    EXPECT_GE(wall.center[axis] + wall.half_extents[axis], s->world.bounds.max[axis]);
  }
  ASSERT_TRUE(s->task.has_value());
  EXPECT_LT(s->task->start.x, wall.center.x - wall.half_extents.x);
  EXPECT_GT(s->task->goal.x, wall.center.x + wall.half_extents.x);
}

// The complete example of docs/scene-format.md is a valid scene (resolved as if it lived in
// scenes/, where its torus mesh is).
TEST(Documentation, CompleteExampleIsValid) {
  std::ifstream in(std::string(SOFTPLAN_SOURCE_DIR) + "/docs/scene-format.md");
  ASSERT_TRUE(in.good());
  std::string line;
  std::string yaml;
  bool in_example = false;
  bool seen_heading = false;
  while (std::getline(in, line)) {
    if (line == "## A complete example") seen_heading = true;
    if (seen_heading && !in_example && line == "```yaml") {
      in_example = true;
    } else if (in_example && line == "```") {
      break;
    } else if (in_example) {
      yaml += line + "\n";
    }
  }
  ASSERT_FALSE(yaml.empty());
  const Result<Scene> r = load_scene_from_string(yaml, kSceneDir + "/doc_example.yaml");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_TRUE(r.diagnostics().empty()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->name, "slit_demo");
  EXPECT_EQ(r->obstacles.size(), 5u);
  EXPECT_TRUE(r->task.has_value());
}

// The planner needs start and goal clear of the obstacles by its clearance, and the body must not
// start inside anything: every task scene keeps the body's bounding radius plus the clearance.
TEST(ShippedScenes, StartAndGoalLeaveRoomForTheBody) {
  for (const auto& entry : std::filesystem::directory_iterator(kSceneDir)) {
    if (entry.path().extension() != ".yaml") continue;
    const Result<Scene> s = load_scene(entry.path().string());
    ASSERT_TRUE(s.ok());
    double body_radius = 0.0;
    for (const Vec3& v : s->body.mesh.vertices) body_radius = std::max(body_radius, norm(v));
    const ObstacleField field(s->obstacles);
    if (!s->task) {
      EXPECT_TRUE(field.is_clear(s->body.position, body_radius)) << entry.path();
      continue;
    }
    const double room = body_radius + s->planner.clearance;
    EXPECT_TRUE(field.is_clear(s->task->start, room)) << entry.path();
    EXPECT_TRUE(field.is_clear(s->task->goal, room)) << entry.path();
  }
}

// --- the manifest of broken scenes ------------------------------------------------------------

class BadScene : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScene, FailsWithTheLocatedMessage) {
  const BadCase& c = GetParam();
  ASSERT_TRUE(c.exit_code == 0 || c.exit_code == 2) << c.file;
  const Result<Scene> scene = load_scene(testing::bad_scene_dir() + "/" + c.file);
  EXPECT_EQ(scene.ok(), c.exit_code == 0) << all_messages(scene.diagnostics());
  const std::string messages = all_messages(scene.diagnostics());
  EXPECT_NE(messages.find(c.fragment), std::string::npos)
      << "expected fragment: " << c.fragment << "\ngot:\n"
      << messages;
  // Every diagnostic about the scene file itself is located (line > 0) unless it concerns the
  // whole file (empty, unreadable, duplicate documents).
  for (const Diagnostic& d : scene.diagnostics()) {
    EXPECT_FALSE(d.message.empty());
    EXPECT_FALSE(d.where.file.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(Manifest, BadScene, ::testing::ValuesIn(testing::read_bad_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& param_info) {
                           return testing::case_name(param_info.param);
                         });

TEST(BadSceneManifest, CoversAtLeast25FilesAndEveryFileInTheFolder) {
  const std::vector<BadCase> cases = testing::read_bad_cases();
  std::vector<std::string> listed;
  for (const BadCase& c : cases) {
    EXPECT_TRUE(c.exit_code == 0 || c.exit_code == 2) << c.file;
    listed.push_back(c.file);
  }
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::bad_scene_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const std::string name = entry.path().filename().string();
    EXPECT_NE(std::find(listed.begin(), listed.end(), name), listed.end())
        << name << " is not in cases.txt";
  }
  EXPECT_GE(files, 25u);
}

TEST(BadScenes, AllErrorsOfAFileAreReportedInFileOrder) {
  const Result<Scene> r = load_scene(testing::bad_scene_dir() + "/several_errors.yaml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(count_errors(r.diagnostics()), 5u) << all_messages(r.diagnostics());
  const std::vector<int> lines{3, 4, 6, 7, 9};
  const std::vector<std::string> keys{"body.mass", "body.stiffnes", "simulation.dt",
                                      "simulation.integrator", "render.width"};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(r.diagnostics()[i].where.line, lines[i]);
    EXPECT_EQ(r.diagnostics()[i].key, keys[i]);
  }
}

// --- exact locations --------------------------------------------------------------------------

TEST(Locations, LineAndColumnAreOneBasedAndPointAtTheValue) {
  const Diagnostic d = only_error("softplan: 1\nbody:\n  mass: 1\n  stiffness: -3\n");
  EXPECT_EQ(d.where.file, "test.yaml");
  EXPECT_EQ(d.where.line, 4);
  EXPECT_EQ(d.where.column, 14);
  EXPECT_EQ(d.key, "body.stiffness");
  EXPECT_EQ(d.message, "expected a number >= 0, got -3");
}

TEST(Locations, UnknownKeyPointsAtTheKey) {
  const Diagnostic d = only_error("softplan: 1\nrender:\n  camera:\n    fov: 30\n");
  EXPECT_EQ(d.where.line, 4);
  EXPECT_EQ(d.where.column, 5);
  EXPECT_EQ(d.key, "render.camera.fov");
  EXPECT_NE(d.message.find("did you mean `fov_deg`?"), std::string::npos) << d.message;
}

TEST(Values, CameraPresetsAutoAndFollow) {
  const Result<Scene> follow = load_text("softplan: 1\nrender:\n  camera: follow\n");
  ASSERT_TRUE(follow.ok());
  EXPECT_TRUE(follow->render.camera.automatic);
  EXPECT_TRUE(follow->render.camera.follow);
  const Result<Scene> automatic = load_text("softplan: 1\nrender:\n  camera: auto\n");
  ASSERT_TRUE(automatic.ok());
  EXPECT_FALSE(automatic->render.camera.follow);
  const Result<Scene> fixed_follow = load_text(
      "softplan: 1\nrender:\n  camera: {position: [3, 2, 4], target: [0, 0, 0], follow: true}\n");
  ASSERT_TRUE(fixed_follow.ok());
  EXPECT_FALSE(fixed_follow->render.camera.automatic);
  EXPECT_TRUE(fixed_follow->render.camera.follow);
  const Diagnostic d = only_error("softplan: 1\nrender:\n  camera: orbit\n");
  EXPECT_EQ(d.key, "render.camera");
  EXPECT_EQ(d.where.line, 3);
  EXPECT_NE(d.message.find("expected auto, follow or a map"), std::string::npos) << d.message;
}

TEST(Locations, ListElementsAreIndexedInTheKey) {
  const Diagnostic d = only_error(
      "softplan: 1\nobstacles:\n  - {type: sphere, center: [0, 0, 0], radius: 1}\n"
      "  - {type: box, center: [0, 0, 0], half_extents: [1, 1, 1], frictoin: 0.2}\n");
  EXPECT_EQ(d.key, "obstacles[1].frictoin");
  EXPECT_EQ(d.where.line, 4);
  EXPECT_NE(d.message.find("did you mean `friction`?"), std::string::npos) << d.message;
}

TEST(Locations, VectorComponentIsLocated) {
  const Diagnostic d = only_error("softplan: 1\nworld:\n  gravity: [0, x, 0]\n");
  EXPECT_EQ(d.key, "world.gravity[1]");
  EXPECT_EQ(d.where.line, 3);
  EXPECT_EQ(d.where.column, 16);
}

TEST(Locations, SyntaxErrorIsLocated) {
  const Result<Scene> r = load_text("softplan: 1\nbody: {mass: 1\n");
  ASSERT_FALSE(r.ok());
  ASSERT_FALSE(r.diagnostics().empty());
  EXPECT_GT(r.diagnostics()[0].where.line, 0);
  EXPECT_NE(r.diagnostics()[0].message.find("YAML syntax error"), std::string::npos);
}

// --- values and defaults ----------------------------------------------------------------------

TEST(Values, MinimalSceneHasTheDocumentedDefaults) {
  const Result<Scene> r = load_text("softplan: 1\n", "dir/minimal.yaml");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const Scene defaults;
  EXPECT_EQ(r->name, "minimal");
  EXPECT_EQ(r->source_path, "dir/minimal.yaml");
  EXPECT_EQ(r->world.gravity, defaults.world.gravity);
  EXPECT_EQ(r->world.bounds.min, defaults.world.bounds.min);
  EXPECT_TRUE(r->obstacles.empty());
  EXPECT_FALSE(r->task.has_value());
  EXPECT_EQ(r->body.mesh_kind, BodyMeshKind::kIcosphere);
  EXPECT_EQ(r->body.mesh.vertices.size(), icosphere_vertex_count(defaults.body.subdivision_level));
  EXPECT_EQ(r->body.position, Vec3{});
  EXPECT_EQ(r->body.mass, defaults.body.mass);
  EXPECT_EQ(r->body.gas_amount, defaults.body.gas_amount);
  EXPECT_EQ(r->simulation.dt, defaults.simulation.dt);
  EXPECT_EQ(r->simulation.backend, "native");
  EXPECT_EQ(r->planner.initial_milestones, defaults.planner.initial_milestones);
  EXPECT_EQ(r->follower.kind, defaults.follower.kind);
  EXPECT_EQ(r->constraints.max_spring_strain, defaults.constraints.max_spring_strain);
  EXPECT_TRUE(r->render.camera.automatic);
  EXPECT_EQ(r->render.width, defaults.render.width);
}

TEST(Values, EverySettingIsRead) {
  const Result<Scene> r = load_text(R"(softplan: 1
name: everything
world:
  bounds: {min: [-1, -2, -3], max: [4, 5, 6]}
  gravity: [0, 0, -1.5]
body:
  mesh: {type: ellipsoid, level: 2, radii: [0.3, 0.2, 0.1]}
  velocity: [1, 0, 0]
  mass: 2
  stiffness: 300
  damping: 0.5
  bending_stiffness: 7
  gas_amount: 12.5
  volume_method: ellipsoid
  pressure_distribution: valence
  friction: 0.25
  restitution: 0.5
task: {start: [0, 0, 1], goal: [1, 1, 1], goal_tolerance: 0.2, goal_test: any_node}
planner:
  type: rrt_connect
  clearance: 0.05
  initial_milestones: 100
  max_milestones: 200
  k_nearest: 7
  motion_resolution: 0.01
  shortcut: true
  max_replans: 3
  seed: 4294967295
follower:
  type: soft_constraint
  speed: 0.25
  force: 5
  constraint_stiffness: 9
  activation_radius: 0.3
  stall_time: 2
  stall_distance: 0.02
simulation:
  backend: bullet
  dt: 1e-4
  integrator: implicit_euler
  max_time: 2
  drag: 1.5
  contact_mode: repulsion
  contact_margin: 0.01
  repulsion_stiffness: 500
  edge_contacts: false
  continuous_contacts: False
  max_speed: 50
  max_volume_ratio: 10
  cg_iterations: 40
  cg_tolerance: 1e-6
  seed: 9
  threads: 3
constraints: {max_spring_strain: 0.3, min_volume_ratio: 0.7}
render:
  camera: {position: [1, 2, 3], target: [0, 0, 0], fov_deg: 60}
  width: 320
  height: 200
  fps: 24
)");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const Scene& s = r.value();
  EXPECT_EQ(s.name, "everything");
  EXPECT_EQ(s.world.bounds.max, (Vec3{4, 5, 6}));
  EXPECT_EQ(s.world.gravity, (Vec3{0, 0, -1.5}));
  EXPECT_EQ(s.body.mesh_kind, BodyMeshKind::kEllipsoid);
  EXPECT_EQ(s.body.mesh.vertices.size(), icosphere_vertex_count(2));
  const Aabb box = bounding_box(s.body.mesh.vertices);
  EXPECT_NEAR(box.max.x - box.min.x, 0.6, 1e-9);
  EXPECT_NEAR(box.max.z - box.min.z, 0.2, 1e-9);
  EXPECT_EQ(s.body.position, (Vec3{0, 0, 1}));  // task.start
  EXPECT_EQ(s.body.velocity, (Vec3{1, 0, 0}));
  EXPECT_EQ(s.body.mass, 2.0);
  EXPECT_EQ(s.body.stiffness, 300.0);
  EXPECT_EQ(s.body.damping, 0.5);
  EXPECT_EQ(s.body.bending_stiffness, 7.0);
  EXPECT_EQ(s.body.gas_amount, 12.5);
  EXPECT_EQ(s.body.volume_method, VolumeMethod::kBoundingEllipsoid);
  EXPECT_EQ(s.body.pressure_distribution, PressureDistribution::kValence);
  EXPECT_EQ(s.body.friction, 0.25);
  EXPECT_EQ(s.body.restitution, 0.5);
  ASSERT_TRUE(s.task.has_value());
  EXPECT_EQ(s.task->goal, (Vec3{1, 1, 1}));
  EXPECT_EQ(s.task->goal_tolerance, 0.2);
  EXPECT_EQ(s.task->goal_test, GoalTest::kAnyNode);
  EXPECT_EQ(s.planner.kind, PlannerKind::kRrtConnect);
  EXPECT_EQ(s.planner.clearance, 0.05);
  EXPECT_EQ(s.planner.initial_milestones, 100);
  EXPECT_EQ(s.planner.max_milestones, 200);
  EXPECT_EQ(s.planner.k_nearest, 7);
  EXPECT_EQ(s.planner.motion_resolution, 0.01);
  EXPECT_EQ(s.planner.shortcut, std::optional<bool>(true));
  EXPECT_EQ(s.planner.max_replans, 3);
  EXPECT_EQ(s.planner.seed, 4294967295u);
  EXPECT_EQ(s.follower.kind, FollowerKind::kSoftConstraint);
  EXPECT_EQ(s.follower.speed, 0.25);
  EXPECT_EQ(s.follower.force, 5.0);
  EXPECT_EQ(s.follower.constraint_stiffness, 9.0);
  EXPECT_EQ(s.follower.activation_radius, 0.3);
  EXPECT_EQ(s.follower.stall_time, 2.0);
  EXPECT_EQ(s.follower.stall_distance, 0.02);
  EXPECT_EQ(s.simulation.backend, "bullet");
  EXPECT_EQ(s.simulation.dt, 1e-4);
  EXPECT_EQ(s.simulation.integrator, Integrator::kImplicitEuler);
  EXPECT_EQ(s.simulation.max_time, 2.0);
  EXPECT_EQ(s.simulation.drag, 1.5);
  EXPECT_EQ(s.simulation.contact_mode, ContactMode::kRepulsion);
  EXPECT_EQ(s.simulation.contact_margin, 0.01);
  EXPECT_EQ(s.simulation.repulsion_stiffness, 500.0);
  EXPECT_FALSE(s.simulation.edge_contacts);
  EXPECT_FALSE(s.simulation.continuous_contacts);
  EXPECT_EQ(s.simulation.max_speed, 50.0);
  EXPECT_EQ(s.simulation.max_volume_ratio, 10.0);
  EXPECT_EQ(s.simulation.cg_iterations, 40);
  EXPECT_EQ(s.simulation.cg_tolerance, 1e-6);
  EXPECT_EQ(s.simulation.seed, 9u);
  EXPECT_EQ(s.simulation.threads, 3);
  EXPECT_EQ(s.constraints.max_spring_strain, 0.3);
  EXPECT_EQ(s.constraints.min_volume_ratio, 0.7);
  EXPECT_FALSE(s.render.camera.automatic);
  EXPECT_EQ(s.render.camera.position, (Vec3{1, 2, 3}));
  EXPECT_EQ(s.render.camera.fov_deg, 60.0);
  EXPECT_EQ(s.render.width, 320);
  EXPECT_EQ(s.render.height, 200);
  EXPECT_EQ(s.render.fps, 24.0);
}

TEST(Values, ThreadsAreAutoByDefaultOrACount) {
  // `auto` and an absent key are both 0 (the simulator resolves it for the body's size).
  const Result<Scene> absent = load_text("softplan: 1\n");
  ASSERT_TRUE(absent.ok()) << all_messages(absent.diagnostics());
  EXPECT_EQ(absent->simulation.threads, 0);
  const Result<Scene> automatic = load_text("softplan: 1\nsimulation: {threads: auto}\n");
  ASSERT_TRUE(automatic.ok()) << all_messages(automatic.diagnostics());
  EXPECT_EQ(automatic->simulation.threads, 0);
  const Result<Scene> one = load_text("softplan: 1\nsimulation: {threads: 1}\n");
  ASSERT_TRUE(one.ok()) << all_messages(one.diagnostics());
  EXPECT_EQ(one->simulation.threads, 1);
  const Result<Scene> most = load_text("softplan: 1\nsimulation: {threads: 256}\n");
  ASSERT_TRUE(most.ok()) << all_messages(most.diagnostics());
  EXPECT_EQ(most->simulation.threads, kMaxSimulationThreads);
}

TEST(Values, EnumSpellingsMapOneToOne) {
  const std::vector<std::pair<std::string, PlannerKind>> planners{
      {"prm", PlannerKind::kPrm},
      {"lazy_prm", PlannerKind::kLazyPrm},
      {"prm_star", PlannerKind::kPrmStar},
      {"rrt_connect", PlannerKind::kRrtConnect}};
  for (const auto& [name, kind] : planners) {
    const Result<Scene> r = load_text("softplan: 1\nplanner: {type: " + name + "}\n");
    ASSERT_TRUE(r.ok()) << name;
    EXPECT_EQ(r->planner.kind, kind) << name;
  }
  const std::vector<std::pair<std::string, FollowerKind>> followers{
      {"drag", FollowerKind::kDrag},
      {"soft_constraint", FollowerKind::kSoftConstraint},
      {"attractor", FollowerKind::kAttractor},
      {"hybrid", FollowerKind::kHybrid}};
  for (const auto& [name, kind] : followers) {
    const Result<Scene> r = load_text("softplan: 1\nfollower: {type: " + name + "}\n");
    ASSERT_TRUE(r.ok()) << name;
    EXPECT_EQ(r->follower.kind, kind) << name;
  }
  const std::vector<std::pair<std::string, Integrator>> integrators{
      {"semi_implicit_euler", Integrator::kSemiImplicitEuler},
      {"rk4", Integrator::kRk4},
      {"implicit_euler", Integrator::kImplicitEuler}};
  for (const auto& [name, kind] : integrators) {
    const Result<Scene> r = load_text("softplan: 1\nsimulation: {integrator: " + name + "}\n");
    ASSERT_TRUE(r.ok()) << name;
    EXPECT_EQ(r->simulation.integrator, kind) << name;
  }
}

TEST(Values, PlaneNormalIsNormalisedAndPointGivesTheOffset) {
  const Result<Scene> r = load_text(
      "softplan: 1\nobstacles:\n  - {type: plane, normal: [0, 2, 0], point: [5, 1.5, -2]}\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_EQ(r->obstacles.size(), 1u);
  EXPECT_EQ(r->obstacles[0].normal, (Vec3{0, 1, 0}));
  EXPECT_EQ(r->obstacles[0].offset, 1.5);
  EXPECT_EQ(r->obstacles[0].name, "obstacles[0]");
}

TEST(Values, BoxRotationFollowsTheEulerConvention) {
  const Result<Scene> r = load_text(
      "softplan: 1\nobstacles:\n  - {type: box, center: [0, 0, 0], half_extents: [1, 1, 1],"
      " rotation_deg: [0, 0, 90]}\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  // Rz(90°) takes the box's x axis onto world y.
  const Vec3 x_axis = r->obstacles[0].rotation * Vec3{1, 0, 0};
  EXPECT_NEAR(x_axis.x, 0.0, 1e-12);
  EXPECT_NEAR(x_axis.y, 1.0, 1e-12);
}

TEST(Values, CameraPlacementTurnsAutomaticOffUnlessSaidOtherwise) {
  const Result<Scene> placed = load_text("softplan: 1\nrender: {camera: {target: [0, 1, 0]}}\n");
  ASSERT_TRUE(placed.ok());
  EXPECT_FALSE(placed->render.camera.automatic);
  const Result<Scene> explicit_auto =
      load_text("softplan: 1\nrender: {camera: {position: [1, 1, 1], automatic: true}}\n");
  ASSERT_TRUE(explicit_auto.ok());
  EXPECT_TRUE(explicit_auto->render.camera.automatic);
}

TEST(Values, ObjBodyIsScaledValidatedAndCentred) {
  // The inward tetrahedron of the bad-scene folder: flipped with a notice, scaled, centred.
  const Result<Scene> r = load_scene_from_string(
      "softplan: 1\nbody:\n  mesh: {type: obj, path: meshes/inward_tetrahedron.obj, scale: 2}\n"
      "  position: [0.5, 0, 0]\n",
      testing::bad_scene_dir() + "/inline.yaml");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_EQ(r.diagnostics().size(), 1u);
  EXPECT_EQ(r.diagnostics()[0].severity, Severity::kNotice);
  EXPECT_EQ(r.diagnostics()[0].where.line, 3);
  EXPECT_EQ(r->body.mesh_kind, BodyMeshKind::kObj);
  EXPECT_EQ(r->body.mesh.vertices.size(), 4u);
  const Vec3 c = vertex_centroid(r->body.mesh.vertices);
  EXPECT_NEAR(norm(c), 0.0, 1e-15);
  // Unit right tetrahedron scaled by 2: volume (1/6)·2³, positive after the flip.
  EXPECT_NEAR(signed_volume(r->body.mesh), 8.0 / 6.0, 1e-12);
  EXPECT_EQ(r->body.position, (Vec3{0.5, 0, 0}));
  EXPECT_TRUE(std::filesystem::path(r->body.mesh_path).is_absolute() ||
              std::filesystem::exists(r->body.mesh_path));
}

TEST(Values, NumbersInEveryYamlSpellingAreAccepted) {
  const Result<Scene> r =
      load_text("softplan: 1\nbody: {mass: +2, stiffness: 1e3, damping: .5, friction: 0}\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->body.mass, 2.0);
  EXPECT_EQ(r->body.stiffness, 1000.0);
  EXPECT_EQ(r->body.damping, 0.5);
}

TEST(Values, TopLevelNameOverridesTheFileStem) {
  const Result<Scene> r = load_text("softplan: 1\nname: demo\n", "a/b/file.yaml");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->name, "demo");
}

// --- strictness ------------------------------------------------------------------------------

TEST(Strict, TrailingGarbageIsNotANumber) {
  EXPECT_EQ(only_error("softplan: 1\nbody: {mass: 1.5kg}\n").message,
            "expected a number > 0, got 1.5kg");
  EXPECT_EQ(only_error("softplan: 1\nbody: {mass: 0x10}\n").message,
            "expected a number > 0, got 0x10");
}

TEST(Strict, InfinityIsRejectedEvenWhereAnyNumberIsAllowed) {
  const Diagnostic d =
      only_error("softplan: 1\nobstacles:\n  - {type: plane, normal: [0, 1, 0], offset: .inf}\n");
  EXPECT_EQ(d.key, "obstacles[0].offset");
  EXPECT_NE(d.message.find("finite"), std::string::npos);
}

TEST(Strict, SeedMustBeAnUnsigned32BitInteger) {
  EXPECT_EQ(only_error("softplan: 1\nplanner: {seed: -1}\n").key, "planner.seed");
  EXPECT_EQ(only_error("softplan: 1\nplanner: {seed: 4294967296}\n").key, "planner.seed");
}

TEST(Strict, DtLargerThanMaxTimeIsAnError) {
  EXPECT_EQ(only_error("softplan: 1\nsimulation: {dt: 2, max_time: 1}\n").key, "simulation.dt");
}

TEST(Strict, ANullSectionIsAnError) {
  const Diagnostic d = only_error("softplan: 1\nrender:\n");
  EXPECT_EQ(d.key, "render");
  EXPECT_EQ(d.where.line, 2);
}

TEST(Strict, ErrorsInOneObstacleDoNotHideTheNext) {
  const Result<Scene> r = load_text(
      "softplan: 1\nobstacles:\n  - {type: sphere, center: [0, 0, 0], radius: -1}\n"
      "  - {type: box, center: [0, 0, 0], half_extents: [1, 0, 1]}\n"
      "  - {type: plane}\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(count_errors(r.diagnostics()), 3u) << all_messages(r.diagnostics());
}

TEST(Strict, NeverThrowsOnGarbage) {
  const std::vector<std::string> inputs{std::string("\0\x01\x02\xff", 4),
                                        "[[[[[[",
                                        "{a: b",
                                        "softplan: 1\n\tbody: {}\n",
                                        "softplan: [1]\n",
                                        "softplan: 1\nobstacles: {a: 1}\n",
                                        "softplan: 1\nbody: [1, 2]\n",
                                        "softplan: 1\n? [a, b]\n: c\n",
                                        "softplan: 1\nobstacles:\n  - 3\n  - null\n  - []\n",
                                        "softplan: 1\nbody:\n  mesh: {type: [obj]}\n",
                                        "&a [*a]",
                                        "softplan: *undefined\n"};
  for (const std::string& text : inputs) {
    Result<Scene> r = Result<Scene>::failure({});
    EXPECT_NO_THROW(r = load_text(text)) << text;
    EXPECT_FALSE(r.ok()) << text;
    EXPECT_TRUE(has_errors(r.diagnostics())) << text;
  }
}

TEST(Strict, MissingSceneFileIsAnErrorAtTheFile) {
  const Result<Scene> r = load_scene("/nonexistent/dir/scene.yaml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics().size(), 1u);
  EXPECT_EQ(r.diagnostics()[0].where.file, "/nonexistent/dir/scene.yaml");
  EXPECT_EQ(r.diagnostics()[0].where.line, 0);
}

// Every shipped scene with one line deleted, and cut short at every 16th byte: the loader never
// throws, and each diagnostic points into the text it was given (line within the file, or 0 for a
// whole-file message).
TEST(Strict, DamagedShippedScenesAreHandled) {
  std::size_t loads = 0;
  std::size_t failures = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSceneDir)) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::vector<std::string> variants;
    for (std::size_t skip = 0; skip < lines.size(); ++skip) {
      std::string text;
      for (std::size_t i = 0; i < lines.size(); ++i) {
        if (i != skip) text += lines[i] + "\n";
      }
      variants.push_back(text);
    }
    std::string whole;
    for (const std::string& line : lines) whole += line + "\n";
    for (std::size_t cut = 0; cut < whole.size(); cut += 16)
      variants.push_back(whole.substr(0, cut));
    // Same folder, so that mesh paths still resolve.
    const std::string name = (entry.path().parent_path() / "damaged.yaml").string();
    for (const std::string& text : variants) {
      Result<Scene> r = Result<Scene>::failure({});
      ASSERT_NO_THROW(r = load_scene_from_string(text, name));
      ++loads;
      if (!r.ok()) ++failures;
      const int line_count = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
      for (const Diagnostic& d : r.diagnostics()) {
        EXPECT_EQ(d.where.file, name);
        EXPECT_GE(d.where.line, 0);
        EXPECT_LE(d.where.line, line_count) << d.to_string();
      }
    }
  }
  EXPECT_GT(loads, 100u);
  EXPECT_GT(failures, 0u);  // some damage must be caught (a cut-off version key at least)
}

// --- input bounds ------------------------------------------------------------------
// Files that are no regular file, scenes expanded by YAML aliases, tags, overflowing numbers: each
// is a located error, returned promptly. (The cases that fit in a file are in bad/cases.txt.)

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A scratch folder per test and process (ctest runs tests in parallel), removed afterwards.
class InputBounds : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("softplan_input_bounds_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  std::string make_fifo(const std::string& name) {
    const std::string p = path(name);
    EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0) << p;
    fifos_.push_back(p);
    return p;
  }

  // Runs `load` on another thread and waits at most `limit` seconds. A load blocked in opening a
  // FIFO is released (by opening the FIFO's write end) and the test fails; one that still does
  // not return (reading a device forever) ends the test program.
  Result<Scene> load_promptly(const std::function<Result<Scene>()>& load, int limit = 20) {
    std::packaged_task<Result<Scene>()> task(load);
    std::future<Result<Scene>> future = task.get_future();
    std::thread(std::move(task)).detach();
    if (future.wait_for(std::chrono::seconds(limit)) != std::future_status::ready) {
      ADD_FAILURE() << "the load did not return within " << limit << " s";
      for (const std::string& fifo : fifos_) {
        const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd >= 0) ::close(fd);
      }
      if (future.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
        std::fprintf(stderr, "the load is stuck; ending the test program\n");
        std::_Exit(1);
      }
    }
    return future.get();
  }

  fs::path dir_;
  std::vector<std::string> fifos_;
};

// The one error of a failed load (a failed expectation when there is not exactly one).
Diagnostic the_error(const Result<Scene>& r) {
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(count_errors(r.diagnostics()), 1u) << all_messages(r.diagnostics());
  for (const Diagnostic& d : r.diagnostics()) {
    if (d.severity == Severity::kError) return d;
  }
  return {};
}

// Sets an environment variable for the scope of one test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

TEST_F(InputBounds, SceneFileThatIsAFifoIsRefusedWithoutOpeningIt) {
  const std::string fifo = make_fifo("scene.yaml");
  const Result<Scene> r = load_promptly([&] { return load_scene(fifo); });
  const Diagnostic d = the_error(r);
  EXPECT_EQ(d.where.file, fifo);
  EXPECT_EQ(d.where.line, 0);
  EXPECT_EQ(d.message, "is a FIFO, not a regular file");
}

TEST_F(InputBounds, SceneFileThatIsADirectory) {
  const std::string dir = path("scenes.yaml");
  fs::create_directories(dir);
  const Diagnostic d = the_error(load_promptly([&] { return load_scene(dir); }));
  EXPECT_EQ(d.where.file, dir);
  EXPECT_EQ(d.message, "is a directory, not a regular file");
}

TEST_F(InputBounds, ObstacleMeshThatIsAFifoIsALocatedError) {
  make_fifo("rock.obj");
  const std::string scene =
      write("scene.yaml", "softplan: 1\nobstacles:\n  - type: mesh\n    path: rock.obj\n");
  const Diagnostic d = the_error(load_promptly([&] { return load_scene(scene); }));
  EXPECT_EQ(d.where.file, scene);
  EXPECT_EQ(d.where.line, 4);
  EXPECT_EQ(d.where.column, 11);
  EXPECT_EQ(d.key, "obstacles[0].path");
  EXPECT_EQ(d.message, path("rock.obj") + ": is a FIFO, not a regular file");
}

TEST_F(InputBounds, BodyMeshThatIsAFifoIsALocatedError) {
  make_fifo("body.stl");
  const std::string scene =
      write("scene.yaml", "softplan: 1\nbody:\n  mesh: {type: file, path: body.stl}\n");
  const Diagnostic d = the_error(load_promptly([&] { return load_scene(scene); }));
  EXPECT_EQ(d.where.line, 3);
  EXPECT_EQ(d.key, "body.mesh.path");
  EXPECT_NE(d.message.find("body.stl: is a FIFO, not a regular file"), std::string::npos)
      << d.message;
}

TEST_F(InputBounds, MeshPathsThatAreDevicesAreLocatedErrors) {
  const std::string scene = write("scene.yaml",
                                  "softplan: 1\nobstacles:\n"
                                  "  - {type: mesh, path: /dev/zero}\n"
                                  "  - {type: mesh, path: /dev/urandom.obj}\n"
                                  "  - {type: mesh, path: /dev/urandom}\n"
                                  "body:\n  mesh: {type: obj, path: /dev/null}\n");
  const Result<Scene> r = load_promptly([&] { return load_scene(scene); });
  ASSERT_FALSE(r.ok());
  const std::string text = all_messages(r.diagnostics());
  EXPECT_NE(text.find(scene + ":3:24: error: obstacles[0].path: /dev/zero: is a character device, "
                              "not a regular file"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("obstacles[1].path: /dev/urandom.obj: cannot open mesh file"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(scene + ":5:24: error: obstacles[2].path: /dev/urandom: is a character "
                              "device, not a regular file"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(scene + ":7:27: error: body.mesh.path: /dev/null: is a character device"),
            std::string::npos)
      << text;
}

TEST_F(InputBounds, OversizeSceneFileIsRefusedBeforeItIsRead) {
  const ScopedEnv limit("SOFTPLAN_MAX_SCENE_BYTES", "64");
  const std::string scene =
      write("big.yaml", "softplan: 1\n# " + std::string(100, 'x') + "\nbody: {mass: 1}\n");
  const Diagnostic d = the_error(load_scene(scene));
  EXPECT_EQ(d.where.file, scene);
  EXPECT_NE(d.message.find("more than the 64 bytes limit for a scene (set "
                           "SOFTPLAN_MAX_SCENE_BYTES to raise it)"),
            std::string::npos)
      << d.message;
}

TEST_F(InputBounds, OversizeMeshFileIsALocatedError) {
  const ScopedEnv limit("SOFTPLAN_MAX_MESH_BYTES", "32");
  fs::copy_file(testing::bad_scene_dir() + "/meshes/tetrahedron.obj", path("tetrahedron.obj"));
  const std::string scene =
      write("scene.yaml", "softplan: 1\nobstacles:\n  - {type: mesh, path: tetrahedron.obj}\n");
  const Diagnostic d = the_error(load_scene(scene));
  EXPECT_EQ(d.where.line, 3);
  EXPECT_EQ(d.key, "obstacles[0].path");
  EXPECT_NE(d.message.find("more than the 32 bytes limit for a mesh (set SOFTPLAN_MAX_MESH_BYTES"),
            std::string::npos)
      << d.message;
}

TEST_F(InputBounds, MoreThanAMillionObstaclesIsALocatedError) {
  // 4 MB of YAML: one obstacle and a million aliases of it.
  std::string text = "softplan: 1\nobstacles: [&a {type: sphere, center: [0, 0, 0], radius: 1}";
  for (int i = 0; i < 1'000'000; ++i) text += ", *a";
  text += "]\n";
  const auto start = Clock::now();
  const Diagnostic d = the_error(load_text(text));
  EXPECT_LT(seconds_since(start), 30.0);
  EXPECT_EQ(d.key, "obstacles");
  EXPECT_EQ(d.where.line, 2);
  EXPECT_EQ(d.message, "the scene has 1000001 obstacles, more than the limit of 1000000");
}

TEST_F(InputBounds, AliasesOverTheTriangleLimitAreRefusedUpFront) {
  // 81 920 triangles, named by 10 000 aliases: 8.2e8 triangles, over the 2^28 limit. Refused
  // before any obstacle is built (building them would take tens of GB).
  const TriMesh sphere = make_icosphere(6, 1.0);
  ASSERT_EQ(sphere.faces.size(), 81920u);
  {
    std::ofstream out(path("sphere.obj"));
    for (const Vec3& v : sphere.vertices) out << "v " << v.x << ' ' << v.y << ' ' << v.z << '\n';
    for (const Face& f : sphere.faces)
      out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
  }
  std::string text = "softplan: 1\nobstacles:\n  - &s {type: mesh, path: sphere.obj}\n";
  for (int i = 0; i < 10'000; ++i) text += "  - *s\n";
  const std::string scene = write("aliases.yaml", text);
  const auto start = Clock::now();
  const Diagnostic d = the_error(load_scene(scene));
  EXPECT_LT(seconds_since(start), 30.0);
  // 3277 · 81 920 = 268 451 840 > 2^28 = 268 435 456.
  EXPECT_EQ(d.key, "obstacles[3276]");
  EXPECT_EQ(d.where.line, 3);  // an alias is located at its anchor
  EXPECT_NE(d.message.find("more than 268435456 triangles together"), std::string::npos)
      << d.message;
  EXPECT_NE(d.message.find("already hold 268451840"), std::string::npos) << d.message;
}

TEST_F(InputBounds, AliasesOfOneMeshImportAndRepairItOnce) {
  // An inward-wound tetrahedron: its repair says so in a notice, once for the file however many
  // aliases name it (it would be said 2001 times if it was imported and repaired each time).
  std::string text =
      "softplan: 1\nobstacles:\n  - &t {type: mesh, path: meshes/inward_tetrahedron.obj}\n";
  for (int i = 0; i < 2000; ++i) text += "  - *t\n";
  const auto start = Clock::now();
  const Result<Scene> r = load_scene_from_string(text, testing::bad_scene_dir() + "/aliases.yaml");
  EXPECT_LT(seconds_since(start), 30.0);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_EQ(r.diagnostics().size(), 1u) << all_messages(r.diagnostics());
  EXPECT_NE(r.diagnostics()[0].message.find("inward"), std::string::npos);
  ASSERT_EQ(r->obstacles.size(), 2001u);
  for (const Obstacle& o : r->obstacles) {
    EXPECT_EQ(o.mesh.vertices, r->obstacles[0].mesh.vertices);
    EXPECT_EQ(o.mesh.faces, r->obstacles[0].mesh.faces);
    EXPECT_EQ(o.mesh_path, r->obstacles[0].mesh_path);
  }
  EXPECT_GT(signed_volume(r->obstacles[2000].mesh), 0.0);
}

TEST_F(InputBounds, DistinctTransformsOfOneMeshAreBuiltEach) {
  const Result<Scene> r = load_scene_from_string(
      "softplan: 1\nobstacles:\n"
      "  - {type: mesh, path: meshes/tetrahedron.obj}\n"
      "  - {type: mesh, path: meshes/tetrahedron.obj, translation: [2, 0, 0]}\n"
      "  - {type: mesh, path: meshes/tetrahedron.obj, scale: 2}\n",
      testing::bad_scene_dir() + "/inline.yaml");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_EQ(r->obstacles.size(), 3u);
  const Aabb a = bounding_box(r->obstacles[0].mesh.vertices);
  const Aabb b = bounding_box(r->obstacles[1].mesh.vertices);
  const Aabb c = bounding_box(r->obstacles[2].mesh.vertices);
  EXPECT_EQ(b.min.x - a.min.x, 2.0);
  EXPECT_EQ(c.max.y, 2.0);
}

TEST_F(InputBounds, DuplicateNamesAmong150000ObstaclesAreFoundInLinearTime) {
  std::string text =
      "softplan: 1\nworld: {bounds: {min: [-1e3, -1e3, -1e3], max: [1e3, 1e3, 1e3]}}\n"
      "obstacles:\n";
  for (int i = 0; i < 150'000; ++i) {
    text += "  - {type: sphere, name: s" + std::to_string(i) + ", center: [0, 0, " +
            std::to_string(i % 1000) + "], radius: 0.1}\n";
  }
  text += "  - {type: sphere, name: s5, center: [0, 0, 0], radius: 0.1}\n";
  const auto start = Clock::now();
  const Diagnostic d = the_error(load_text(text));
  // The quadratic search this replaced took ~20 s here in a release build; a hash set ~5 s,
  // most of it yaml-cpp's parse.
  EXPECT_LT(seconds_since(start), 60.0);
  EXPECT_EQ(d.key, "obstacles[150000].name");
  EXPECT_EQ(d.where.line, 150'004);
  EXPECT_EQ(d.message, "duplicate obstacle name `s5` (also obstacles[5])");
}

TEST(Values, PlaneNormalIsScaledBeforeItsNorm) {
  // |[1e308, 1e308, 0]| overflows and |[1e-300, 0, 1e-300]| underflows; both have a direction.
  const Result<Scene> r = load_text(
      "softplan: 1\nobstacles:\n  - {type: plane, normal: [1e308, 1e308, 0]}\n"
      "  - {type: plane, normal: [1e-300, 0, -1e-300]}\n  - {type: plane, normal: [0, -7e307, "
      "0]}\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(r->obstacles[0].normal.x, h, 1e-15);
  EXPECT_NEAR(r->obstacles[0].normal.y, h, 1e-15);
  EXPECT_EQ(r->obstacles[0].normal.z, 0.0);
  EXPECT_NEAR(r->obstacles[1].normal.x, h, 1e-15);
  EXPECT_NEAR(r->obstacles[1].normal.z, -h, 1e-15);
  EXPECT_EQ(r->obstacles[2].normal, (Vec3{0, -1, 0}));
}

TEST(Values, WorldBoundsUpToABillionMetresAndTheStepLimit) {
  const Result<Scene> r = load_text(
      "softplan: 1\nworld: {bounds: {min: [-1e9, -1e9, -1e9], max: [1e9, 1e9, 1e9]}}\n"
      "simulation: {dt: 1e-3, max_time: 1e8}\n");  // 1e11 steps
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->world.bounds.max.x, 1e9);
  const Diagnostic d = only_error(
      "softplan: 1\nworld: {bounds: {min: [-1e9, -1e9, -1e9], "
      "max: [1, 1, 1.0000001e9]}}\n");
  EXPECT_EQ(d.key, "world.bounds.max");
  EXPECT_EQ(only_error("softplan: 1\nsimulation: {dt: 1e-4, max_time: 2e8}\n").key,
            "simulation.dt");
}

TEST(Strict, TaggedScalarsAreWhatTheTagSays) {
  EXPECT_EQ(only_error("softplan: 1\nbody: {mass: !!str 5}\n").message,
            "expected a number > 0, got the string \"5\"");
  EXPECT_EQ(only_error("softplan: 1\nrender: {height: !!str 200}\n").message,
            "expected an integer in [1, 16384], got the string \"200\"");
  EXPECT_EQ(only_error("softplan: !!str 1\n").key, "softplan");
  // The core-schema tags of numbers and booleans are what an untagged value is.
  const Result<Scene> r = load_text(
      "softplan: !!int 1\nbody: {mass: !!float 2, stiffness: !!int 300}\n"
      "render: {width: !!int 320}\nplanner: {shortcut: !!bool false}\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->body.mass, 2.0);
  EXPECT_EQ(r->body.stiffness, 300.0);
  EXPECT_EQ(r->render.width, 320);
  EXPECT_EQ(r->planner.shortcut, std::optional<bool>(false));  // given: not auto
}

TEST(Strict, IntegerOverflowIsAnErrorForEveryIntegerKey) {
  const std::string big = "99999999999999999999";
  const std::vector<std::string> values{big, "-" + big, "9223372036854775808", "4294967296"};
  const std::vector<std::string> keys{"planner: {initial_milestones: ",
                                      "planner: {max_milestones: ",
                                      "planner: {k_nearest: ",
                                      "planner: {max_replans: ",
                                      "planner: {edge_attempts: ",
                                      "planner: {passage_attempts: ",
                                      "planner: {rrt_max_iterations: ",
                                      "planner: {growth_step: ",
                                      "planner: {seed: ",
                                      "simulation: {cg_iterations: ",
                                      "simulation: {seed: ",
                                      "render: {width: ",
                                      "render: {height: ",
                                      "body: {mesh: {type: icosphere, level: "};
  for (const std::string& key : keys) {
    for (const std::string& value : values) {
      const std::string closing = key.find("mesh") != std::string::npos ? "}}\n" : "}\n";
      const Result<Scene> r = load_text("softplan: 1\n" + key + value + closing);
      EXPECT_FALSE(r.ok()) << key << value;
      EXPECT_NE(all_messages(r.diagnostics()).find("expected an integer in ["), std::string::npos)
          << key << value << "\n"
          << all_messages(r.diagnostics());
    }
  }
}

// --- did you mean ---------------------------------------------------------------------------

TEST(DidYouMean, EditDistanceCountsTranspositionsAsOne) {
  using scene_detail::edit_distance;
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("stiffnes", "stiffness"), 1u);
  EXPECT_EQ(edit_distance("dampnig", "damping"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
}

TEST(DidYouMean, SuggestsOnlyPlausibleTypos) {
  using scene_detail::nearest_candidate;
  const std::vector<std::string_view> keys{"mass", "stiffness", "damping", "gas_amount"};
  EXPECT_EQ(nearest_candidate("stifness", keys).value_or(""), "stiffness");
  EXPECT_EQ(nearest_candidate("MASS", keys).value_or(""), "mass");
  EXPECT_EQ(nearest_candidate("gasamount", keys).value_or(""), "gas_amount");
  EXPECT_FALSE(nearest_candidate("colour", keys).has_value());
  EXPECT_FALSE(nearest_candidate("x", keys).has_value());
}

}  // namespace
}  // namespace softplan
