// The deformable-PRM loop on the shipped scenes with the native backend, through the run API.
// Small bodies (icosphere level 2, 162 nodes) keep each run to a few seconds.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "run/run_test_support.hpp"

namespace softplan::run {
namespace {

using test::load_small;

// The result with the planning part flattened for the checks below.
struct PlanningResult {
  RunResult run;
  PlanningReport plan;
  std::vector<StepRecord> records;  // their sim pointers die with the run's context
  double sim_time_at_end = 0.0;     // the simulator's own clock at the last record
};

PlanningResult run(const Scene& scene, const PlanningOptions& options = {}) {
  RunContext context = test::make_context(scene);
  PlanningResult out;
  StepCallback collect([&](const StepRecord& r) {
    out.records.push_back(r);
    out.sim_time_at_end = r.sim->time();
  });
  RunObserver* observers[] = {&collect};
  out.run = run_planning(context, options, observers);
  EXPECT_TRUE(out.run.planning.has_value());
  if (out.run.planning) out.plan = *out.run.planning;
  return out;
}

// The original report's flagship: the 0.50 m ball squeezes through the 0.36 m slit and reaches the
// goal within the material limits.
TEST(PlanningRunTest, NarrowGapReachesTheGoal) {
  const Scene scene = load_small("narrow_gap.yaml");
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kSuccess) << r.run.message;
  EXPECT_EQ(exit_code(r.run.outcome), ExitCode::kSuccess);
  EXPECT_LE(r.plan.distance_to_goal, scene.task->goal_tolerance + 1e-12);
  EXPECT_LE(r.run.stats.max_spring_strain, scene.constraints.max_spring_strain);
  EXPECT_GE(r.run.stats.min_volume_ratio, scene.constraints.min_volume_ratio);
  EXPECT_TRUE(r.plan.removed_edges.empty());
  ASSERT_GE(r.plan.path_positions.size(), 2U);
  EXPECT_EQ(r.plan.path_positions.front(), scene.task->start);
  EXPECT_EQ(r.plan.path_positions.back(), scene.task->goal);
  EXPECT_NEAR(r.run.stats.sim_seconds, static_cast<double>(r.run.stats.steps) * scene.simulation.dt,
              1e-9);
  ASSERT_EQ(r.records.size(), static_cast<std::size_t>(r.run.stats.steps) + 1);
  EXPECT_EQ(r.records.back().time, r.run.stats.sim_seconds);
}

// Detour: the slot breaks a limit, its edges go, and the long route round the wall's end wins.
void expect_detour(const PlanningResult& r, const Scene& scene) {
  EXPECT_EQ(r.run.outcome, RunOutcome::kSuccess) << r.run.message;
  ASSERT_GE(r.plan.removed_edges.size(), 1U);
  EXPECT_EQ(r.plan.replans, static_cast<int>(r.plan.removed_edges.size()));
  for (const RemovedEdge& e : r.plan.removed_edges) {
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
  for (const Vec3& p : r.plan.path_positions) round_the_end = round_the_end || p.z > 0.9;
  EXPECT_TRUE(round_the_end);
  EXPECT_LE(r.plan.distance_to_goal, scene.task->goal_tolerance + 1e-12);
}

TEST(PlanningRunTest, DetourReplansRoundTheWallAfterTheSlotBreaks) {
  const Scene scene = load_small("detour.yaml");
  expect_detour(run(scene), scene);
}

TEST(PlanningRunTest, DetourWithSnapshotRestore) {
  const Scene scene = load_small("detour.yaml");
  PlanningOptions options;
  options.return_mode = ReturnMode::kRestore;
  const PlanningResult r = run(scene, options);
  expect_detour(r, scene);
  // The run clock never rewinds, although the restore rewound the simulator's own clock.
  for (std::size_t i = 1; i < r.records.size(); ++i)
    ASSERT_GT(r.records[i].time, r.records[i - 1].time) << "record " << i;
  EXPECT_GT(r.run.stats.sim_seconds, r.sim_time_at_end + 0.1);
}

TEST(PlanningRunTest, ReplanBudgetIsReported) {
  Scene scene = load_small("detour.yaml");
  scene.planner.max_replans = 0;
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kReplanBudget) << r.run.message;
  EXPECT_EQ(exit_code(r.run.outcome), ExitCode::kReplanBudget);
  EXPECT_EQ(r.plan.removed_edges.size(), 1U);
}

TEST(PlanningRunTest, NoPathSceneIsRoadmapBudget) {
  const Scene scene = load_small("no_path.yaml");
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kRoadmapBudget) << r.run.message;
  EXPECT_EQ(exit_code(r.run.outcome), ExitCode::kRoadmapBudget);
  ASSERT_TRUE(r.run.failure.has_value());
  EXPECT_EQ(r.run.failure->budget, "planner.max_milestones");
  EXPECT_EQ(r.run.failure->routes_found, 0);
  EXPECT_EQ(r.plan.milestones, static_cast<std::size_t>(scene.planner.max_milestones));
  EXPECT_EQ(r.run.stats.steps, 0);
}

TEST(PlanningRunTest, StartInsideAnObstacleIsBadInput) {
  Scene scene = load_small("narrow_gap.yaml");
  scene.task->goal = {0.0, 0.5, 0.0};  // inside the upper slab
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kBadInput);
  EXPECT_NE(r.run.message.find("task.goal"), std::string::npos);
}

}  // namespace
}  // namespace softplan::run
