// The deformable-PRM loop on the shipped scenes with the native backend. Small bodies
// (icosphere level 2, 162 nodes) keep each run to a few seconds.

#include "app/planning_run.hpp"

#include <gtest/gtest.h>

#include <string>

#include "softplan/geometry/generators.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::app {
namespace {

Scene load_small(const std::string& name) {
  Result<Scene> loaded = load_scene(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + name);
  EXPECT_TRUE(loaded.ok());
  Scene scene = std::move(loaded).value();
  scene.body.subdivision_level = 2;
  scene.body.mesh = make_icosphere(2, scene.body.radius);
  return scene;
}

PlanningResult run(const Scene& scene, const PlanningOptions& options = {}) {
  Result<SoftBodyModel> model = build_soft_body_model(scene);
  EXPECT_TRUE(model.ok());
  Result<std::unique_ptr<Simulator>> sim =
      make_simulator("native", scene, std::move(model).value());
  EXPECT_TRUE(sim.ok());
  return run_planning(scene, *sim.value(), options);
}

// The seed's flagship: the 0.50 m ball squeezes through the 0.36 m slit and reaches the goal
// within the material limits.
TEST(PlanningRunTest, NarrowGapReachesTheGoal) {
  const Scene scene = load_small("narrow_gap.yaml");
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.outcome, PlanningOutcome::kSuccess) << r.message;
  EXPECT_EQ(planning_exit_code(r.outcome), ExitCode::kSuccess);
  EXPECT_LE(r.distance_to_goal, scene.task->goal_tolerance + 1e-12);
  EXPECT_LE(r.max_strain, scene.constraints.max_spring_strain);
  EXPECT_GE(r.min_volume_ratio, scene.constraints.min_volume_ratio);
  EXPECT_TRUE(r.removed_edges.empty());
  ASSERT_GE(r.path_positions.size(), 2U);
  EXPECT_EQ(r.path_positions.front(), scene.task->start);
  EXPECT_EQ(r.path_positions.back(), scene.task->goal);
  EXPECT_NEAR(r.sim_seconds, static_cast<double>(r.steps) * scene.simulation.dt, 1e-9);
}

// Detour: the slot breaks a limit, its edges go, and the long route round the wall's end wins.
void expect_detour(const PlanningResult& r, const Scene& scene) {
  EXPECT_EQ(r.outcome, PlanningOutcome::kSuccess) << r.message;
  ASSERT_GE(r.removed_edges.size(), 1U);
  EXPECT_EQ(r.replans, static_cast<int>(r.removed_edges.size()));
  for (const RemovedEdge& e : r.removed_edges) {
    EXPECT_TRUE(e.constraint == "max_spring_strain" || e.constraint == "min_volume_ratio");
    if (e.constraint == "max_spring_strain") {
      EXPECT_GT(e.value, e.limit);
    } else {
      EXPECT_LT(e.value, e.limit);
    }
    EXPECT_LT(std::abs(e.where.x), 0.6);  // it broke at the wall
    EXPECT_GE(e.edges_blocked, 1);
  }
  bool round_the_end = false;
  for (const Vec3& p : r.path_positions) round_the_end = round_the_end || p.z > 0.9;
  EXPECT_TRUE(round_the_end);
  EXPECT_LE(r.distance_to_goal, scene.task->goal_tolerance + 1e-12);
}

TEST(PlanningRunTest, DetourReplansRoundTheWallAfterTheSlotBreaks) {
  const Scene scene = load_small("detour.yaml");
  expect_detour(run(scene), scene);
}

TEST(PlanningRunTest, DetourWithSnapshotRestore) {
  const Scene scene = load_small("detour.yaml");
  PlanningOptions options;
  options.return_mode = ReturnMode::kRestore;
  expect_detour(run(scene, options), scene);
}

TEST(PlanningRunTest, ReplanBudgetIsReported) {
  Scene scene = load_small("detour.yaml");
  scene.planner.max_replans = 0;
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.outcome, PlanningOutcome::kReplanBudget) << r.message;
  EXPECT_EQ(planning_exit_code(r.outcome), ExitCode::kReplanBudget);
  EXPECT_EQ(r.removed_edges.size(), 1U);
}

TEST(PlanningRunTest, NoPathSceneIsNoSafePath) {
  const Scene scene = load_small("no_path.yaml");
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.outcome, PlanningOutcome::kNoSafePath) << r.message;
  EXPECT_EQ(planning_exit_code(r.outcome), ExitCode::kNoSafePath);
  EXPECT_EQ(r.milestones, static_cast<std::size_t>(scene.planner.max_milestones));
  EXPECT_EQ(r.steps, 0);
}

TEST(PlanningRunTest, StartInsideAnObstacleIsBadInput) {
  Scene scene = load_small("narrow_gap.yaml");
  scene.task->goal = {0.0, 0.5, 0.0};  // inside the upper slab
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.outcome, PlanningOutcome::kBadInput);
  EXPECT_NE(r.message.find("task.goal"), std::string::npos);
}

}  // namespace
}  // namespace softplan::app
