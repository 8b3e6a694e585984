// The kinodynamic run and the goal region / orientation through the run API: the shipped
// physics-in-the-loop scenes (ledge, slow_gap) and an ellipsoid that must end aligned in a box.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "plan/kinodynamic.hpp"
#include "run/run_test_support.hpp"
#include "scene/scene_enums.hpp"
#include "softplan/run/report_json.hpp"

namespace softplan::run {
namespace {

Scene shipped(const std::string& name) {
  Result<Scene> loaded = load_scene(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + name);
  EXPECT_TRUE(loaded.ok());
  return std::move(loaded).value();
}

RunResult run_with(const Scene& scene, PlannerKind planner, unsigned seed) {
  RunOverrides overrides;
  overrides.planner = planner;
  overrides.seed = seed;
  RunContext context = test::make_context(scene, overrides);
  return run_scene(context);
}

// The ledge: the kinodynamic RRT finds a push up the ramp at seed 2 (in about 300 propagations)
// and the replay is the plan.
TEST(KinodynamicRunTest, LedgeIsClimbedAndTheReplayIsThePlan) {
  const RunResult r = run_with(shipped("ledge.yaml"), PlannerKind::kKinodynamicRrt, 2);
  ASSERT_EQ(r.outcome, RunOutcome::kSuccess) << r.message;
  ASSERT_TRUE(r.planning && r.planning->kinodynamic);
  const KinodynamicTrace& k = *r.planning->kinodynamic;
  EXPECT_EQ(k.end, KinodynamicEnd::kSolved);
  EXPECT_TRUE(k.replay_matched);
  EXPECT_FALSE(k.controls.empty());
  EXPECT_GT(k.propagations, 0);
  EXPECT_EQ(k.sim_steps_per_step, sim_steps_per_step(shipped("ledge.yaml").planner.kinodynamic,
                                                     r.dt));  // 0.1 s at the resolved dt
  EXPECT_TRUE(r.planning->final_goal.reached());
  EXPECT_LE(r.planning->distance_to_goal, 0.2);
  EXPECT_LE(r.stats.max_spring_strain, 0.5);
  // Every replayed step is recorded: the controls' steps, up to the goal.
  std::int64_t planned = 0;
  for (const ControlStep& c : k.controls) planned += c.steps * k.sim_steps_per_step;
  EXPECT_LE(r.stats.steps, planned);
  EXPECT_GT(r.stats.steps, planned - k.controls.back().steps * k.sim_steps_per_step);
  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["kinodynamic"]["end"], "solved");
  EXPECT_EQ(j["kinodynamic"]["controls"].size(), k.controls.size());
  EXPECT_EQ(j["planner"], "kinodynamic_rrt");
  EXPECT_EQ(j["goal_reached"], true);
}

// The same ledge defeats the point-robot loop with its force-bounded follower (hybrid).
TEST(KinodynamicRunTest, LedgeDefeatsThePrmLoopWithTheHybridFollower) {
  const RunResult r = run_with(shipped("ledge.yaml"), PlannerKind::kPrm, 1);
  EXPECT_FALSE(r.success()) << r.message;
  EXPECT_GT(r.planning->replans, 0);
}

// The slow gap: dragged at 2 m/s every try breaks the 0.25 strain limit.
TEST(KinodynamicRunTest, SlowGapDefeatsTheDragFollower) {
  Scene scene = shipped("slow_gap.yaml");
  const RunResult r = run_with(scene, PlannerKind::kPrm, 1);
  EXPECT_FALSE(r.success()) << r.message;
  ASSERT_FALSE(r.planning->removed_edges.empty());
  EXPECT_EQ(r.planning->removed_edges.front().constraint, BrokenConstraint::kMaxSpringStrain);
}

// A budget too small for the ledge: an honest roadmap_budget naming the budget, the body left
// at the closest state found.
TEST(KinodynamicRunTest, BudgetIsReportedWithTheClosestState) {
  Scene scene = shipped("ledge.yaml");
  scene.planner.kinodynamic.max_propagations = 10;
  const RunResult r = run_with(scene, PlannerKind::kKinodynamicRrt, 1);
  EXPECT_EQ(r.outcome, RunOutcome::kRoadmapBudget);
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->budget, BudgetSetting::kMaxPropagations);
  EXPECT_EQ(r.planning->kinodynamic->end, KinodynamicEnd::kBudget);
  EXPECT_TRUE(r.planning->kinodynamic->replay_matched);
}

// An ellipsoid (long axis x) must end inside a box with its long axis along y: the hybrid
// follower's orientation assist turns it on the last segment.
Scene aligned_ellipsoid_scene() {
  Scene scene;
  scene.source_path = "<aligned ellipsoid>";
  scene.world.bounds = {{-1.5, -1, -1}, {1.5, 1, 1}};
  scene.world.gravity = {0, 0, 0};
  scene.body.mesh_kind = BodyMeshKind::kEllipsoid;
  scene.body.radii = {0.3, 0.15, 0.15};
  scene.body.mesh = make_ellipsoid(2, scene.body.radii);
  scene.body.mass = 0.5;
  scene.body.stiffness = 400.0;
  scene.body.gas_amount = 4.0;
  TaskSettings task;
  task.start = {-0.8, 0, 0};
  task.goal = {0.8, 0, 0};
  task.goal_region.kind = GoalRegionKind::kBox;
  task.goal_region.center = {0.8, 0, 0};
  task.goal_region.half_extents = {0.25, 0.4, 0.25};  // fits the body only along y
  task.goal_orientation.enabled = true;
  task.goal_orientation.body_axis = {1, 0, 0};
  task.goal_orientation.direction = {0, 1, 0};
  task.goal_orientation.tolerance_deg = 15.0;
  scene.task = task;
  scene.body.position = task.start;
  scene.planner.initial_milestones = 100;
  scene.follower.force = 4.0;
  scene.simulation.dt = 0.002;
  scene.simulation.max_time = 20.0;
  return scene;
}

TEST(KinodynamicRunTest, HybridFollowerEndsAlignedInsideTheRegion) {
  const RunResult r = run_with(aligned_ellipsoid_scene(), PlannerKind::kPrm, 1);
  ASSERT_EQ(r.outcome, RunOutcome::kSuccess) << r.message;
  const GoalReading& g = r.planning->final_goal;
  EXPECT_TRUE(g.reached());
  EXPECT_EQ(g.distance, 0.0);
  EXPECT_LE(g.orientation_error_deg, 15.0);
  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["goal_region"]["type"], "box");
  EXPECT_EQ(j["distance_to_goal"], 0.0);  // to the region: its farthest node
  EXPECT_FALSE(j.contains("distance_to_region"));
  EXPECT_LE(j["orientation_error_deg"].get<double>(), 15.0);
}

// The sliding door (docs/planning.md, "Moving obstacles"): with `wait` the body holds before
// the door until it has opened, with `replan` it takes blocked edges out for a while; both get
// through, and nothing passes through the door.
TEST(MovingObstacleRunTest, SlidingDoorIsPassedByWaitingOrReplanning) {
  for (const MovingObstaclePolicy policy :
       {MovingObstaclePolicy::kWait, MovingObstaclePolicy::kReplan}) {
    Scene scene = shipped("sliding_door.yaml");
    scene.planner.moving_obstacles = policy;
    const RunResult r = run_with(scene, PlannerKind::kPrm, 1);
    ASSERT_EQ(r.outcome, RunOutcome::kSuccess) << r.message;
    ASSERT_TRUE(r.planning->moving.has_value());
    const MovingObstacleTrace& m = *r.planning->moving;
    EXPECT_EQ(m.policy, policy);
    if (policy == MovingObstaclePolicy::kWait) {
      EXPECT_GE(m.waits, 1);
      EXPECT_GT(m.wait_seconds, 1.0);  // the door opens at 3.5 s; the body is there by ~2 s
    } else {
      EXPECT_GE(m.temporary_blocks, 1);
    }
    EXPECT_EQ(r.stats.tunnelled_nodes, 0);
    // It went through after the door opened (3 s), on the simulator's clock.
    EXPECT_GT(r.stats.sim_seconds, 3.0);
    const nlohmann::json j = nlohmann::json::parse(report_json(r));
    EXPECT_EQ(j["moving_obstacles"]["policy"], kMovingObstaclePolicies.name(policy));
  }
}

// The kinodynamic RRT plans in time (the clock is a state coordinate when obstacles move): the
// door is part of the simulation it propagates, and its plan passes once the door is open.
TEST(MovingObstacleRunTest, KinodynamicRrtWaitsForTheDoorInItsPlan) {
  const RunResult r = run_with(shipped("sliding_door.yaml"), PlannerKind::kKinodynamicRrt, 1);
  ASSERT_EQ(r.outcome, RunOutcome::kSuccess) << r.message;
  EXPECT_TRUE(r.planning->kinodynamic->replay_matched);
  EXPECT_EQ(r.stats.tunnelled_nodes, 0);
  EXPECT_GT(r.stats.sim_seconds, 3.0);
}

}  // namespace
}  // namespace softplan::run
