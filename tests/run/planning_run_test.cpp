// The deformable-PRM loop on the shipped scenes with the native backend, through the run API.
// Small bodies (icosphere level 2, 162 nodes) keep each run to a few seconds.

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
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

// With a goal region the report's distance is the body's own (its farthest
// node outside the region), not the centroid's to the region's centre. A region the loader
// would refuse (too small for the body), made in code, shows the difference: the centroid
// reaches the centre, the body never fits.
TEST(PlanningRunTest, DistanceToAGoalRegionIsTheBodysFarthestNode) {
  Scene scene = load_small("narrow_gap.yaml");
  scene.task->goal_region.kind = GoalRegionKind::kSphere;
  scene.task->goal_region.center = scene.task->goal;
  scene.task->goal_region.radius = 0.15;  // the body's rest radius is 0.25 m
  scene.simulation.max_time = 8.0;
  const PlanningResult r = run(scene);
  EXPECT_NE(r.run.outcome, RunOutcome::kSuccess) << r.run.message;
  EXPECT_EQ(r.plan.distance_to_goal, r.plan.final_goal.distance);
  EXPECT_GT(r.plan.distance_to_goal, 0.05);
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
  EXPECT_NEAR(r.run.stats.sim_seconds, static_cast<double>(r.run.stats.steps) * r.run.dt, 1e-9);
  ASSERT_EQ(r.records.size(), static_cast<std::size_t>(r.run.stats.steps) + 1);
  EXPECT_EQ(r.records.back().time, r.run.stats.sim_seconds);
}

// Detour: the slot breaks a limit, its edges go, and the long route round the wall's end wins.
void expect_detour(const PlanningResult& r, const Scene& scene) {
  EXPECT_EQ(r.run.outcome, RunOutcome::kSuccess) << r.run.message;
  ASSERT_GE(r.plan.removed_edges.size(), 1U);
  EXPECT_EQ(r.plan.replans, static_cast<int>(r.plan.removed_edges.size()));
  for (const RemovedEdge& e : r.plan.removed_edges) {
    EXPECT_TRUE(e.constraint == BrokenConstraint::kMaxSpringStrain ||
                e.constraint == BrokenConstraint::kMinVolumeRatio);
    if (e.constraint == BrokenConstraint::kMaxSpringStrain) {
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
  EXPECT_EQ(r.run.failure->budget, BudgetSetting::kMaxMilestones);
  EXPECT_EQ(r.plan.trace.routes_found, 0);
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

// A step in which a node tunnelled fails the segment like a broken limit. The ball
// starts flying down at 50 m/s at a 4 mm floor slab (no swept contacts), off the planned path:
// it goes through in the first steps of the first segment.
TEST(PlanningRunTest, ATunnelledStepIsAFailedEdge) {
  Scene scene = load_small("narrow_gap.yaml");
  Obstacle slab;
  slab.kind = ObstacleKind::kBox;
  slab.name = "thin_floor";
  slab.center = {0.0, -0.45, 0.0};
  slab.half_extents = {2.5, 0.002, 1.5};
  scene.obstacles = {slab};
  scene.body.velocity = {0.0, -50.0, 0.0};
  scene.simulation.dt = 1e-3;
  scene.simulation.continuous_contacts = false;
  scene.simulation.max_time = 2.0;
  scene.planner.max_replans = 1;
  const PlanningResult r = run(scene);
  EXPECT_NE(r.run.outcome, RunOutcome::kSuccess) << r.run.message;
  EXPECT_FALSE(r.run.success());
  ASSERT_FALSE(r.plan.removed_edges.empty()) << r.run.message;
  const RemovedEdge& first = r.plan.removed_edges[0];
  EXPECT_EQ(first.constraint, BrokenConstraint::kTunnelled);
  EXPECT_GE(first.value, 1.0);  // nodes through in the failing step
  EXPECT_EQ(first.limit, 0.0);
  EXPECT_GT(r.run.stats.tunnelled_nodes, 0);
  ASSERT_TRUE(r.run.failure.has_value());
  EXPECT_GE(r.run.failure->removed_tunnelled, 1);
  // The segment ended at the step that tunnelled: its record says so.
  bool seen = false;
  for (const StepRecord& rec : r.records) seen = seen || rec.tunnelled_nodes > 0;
  EXPECT_TRUE(seen);
}

// --- failure taxonomy, stalls, budgets, the cache --------------------------------------

// plate_hole_too_big with limits no squeeze can break: the ball is pushed into the hole until
// the follower stalls, and a stall is a failed edge like a broken limit.
Scene stalling_scene() {
  Scene scene = load_small("plate_hole_too_big.yaml");
  scene.constraints.max_spring_strain = 10.0;
  scene.constraints.min_volume_ratio = 0.01;
  return scene;
}

TEST(PlanningRunTest, AStallIsAFailedEdgeAndABodyThatFitsNoPassageHasNoSafePath) {
  const Scene scene = stalling_scene();
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kNoSafePath) << r.run.message;
  ASSERT_TRUE(r.run.failure.has_value());
  EXPECT_EQ(r.run.failure->removed_stall, scene.planner.passage_attempts);
  EXPECT_EQ(r.run.failure->regions_blocked, 1);
  ASSERT_EQ(r.plan.removed_edges.size(), static_cast<std::size_t>(scene.planner.passage_attempts));
  for (std::size_t i = 0; i < r.plan.removed_edges.size(); ++i) {
    const RemovedEdge& e = r.plan.removed_edges[i];
    EXPECT_EQ(e.constraint, BrokenConstraint::kStall);
    EXPECT_TRUE(e.edge_removed);
    EXPECT_EQ(e.failures_here, static_cast<int>(i) + 1);
    // The place is sealed only at its last attempt: before that the hole is tried along other
    // edges.
    const bool last = i + 1 == r.plan.removed_edges.size();
    EXPECT_EQ(e.block_radius > 0.0, last) << i;
  }
}

TEST(PlanningRunTest, OnePassageAttemptSealsThePlaceAtTheFirstFailure) {
  Scene scene = stalling_scene();
  scene.planner.passage_attempts = 1;
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kNoSafePath) << r.run.message;
  ASSERT_EQ(r.plan.removed_edges.size(), 1U);
  EXPECT_GT(r.plan.removed_edges[0].block_radius, 0.0);
}

TEST(PlanningRunTest, AnEdgeWithAttemptsLeftStaysInTheRoadmap) {
  Scene scene = stalling_scene();
  scene.planner.edge_attempts = 2;
  scene.planner.max_replans = 1;
  const PlanningResult r = run(scene);
  ASSERT_GE(r.plan.removed_edges.size(), 1U);
  EXPECT_FALSE(r.plan.removed_edges[0].edge_removed);
  EXPECT_EQ(r.plan.removed_edges[0].edges_blocked, 0);
}

TEST(PlanningRunTest, AStartWithinTheGoalToleranceSucceedsAtOnce) {
  Scene scene = load_small("narrow_gap.yaml");
  scene.task->goal = scene.task->start;
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kSuccess) << r.run.message;
  EXPECT_EQ(r.run.stats.steps, 0);
  EXPECT_FALSE(r.run.failure.has_value());
  EXPECT_EQ(r.run.exit_status(), 0);
}

TEST(PlanningRunTest, TheWallClockBudgetEndsTheRunWithACompleteResult) {
  Scene scene = load_small("narrow_gap.yaml");
  scene.simulation.max_wall_seconds = 1e-3;
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kTimeBudget) << r.run.message;
  ASSERT_TRUE(r.run.failure.has_value());
  EXPECT_EQ(r.run.failure->budget, BudgetSetting::kMaxWallSeconds);
  EXPECT_EQ(exit_code(r.run.outcome), ExitCode::kTimeBudget);
  ASSERT_EQ(r.records.size(), static_cast<std::size_t>(r.run.stats.steps) + 1);
  EXPECT_GT(r.plan.distance_to_goal, scene.task->goal_tolerance);
}

TEST(PlanningRunTest, SimulatedTimeRunningOutIsATimeBudget) {
  Scene scene = load_small("narrow_gap.yaml");
  scene.simulation.max_time = 0.05;
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kTimeBudget) << r.run.message;
  ASSERT_TRUE(r.run.failure.has_value());
  EXPECT_EQ(r.run.failure->budget, BudgetSetting::kMaxTime);
}

TEST(PlanningRunTest, AnInterruptFlagEndsTheRunAsInterrupted) {
  const Scene scene = load_small("narrow_gap.yaml");
  RunContext context = test::make_context(scene);
  std::atomic<int> flag{15};  // as the CLI's SIGTERM handler leaves it
  context.set_interrupt(&flag);
  const RunResult r = run_planning(context);
  EXPECT_EQ(r.outcome, RunOutcome::kInterrupted) << r.message;
  EXPECT_EQ(r.exit_status(), 143);
  ASSERT_TRUE(r.failure.has_value());
  EXPECT_EQ(r.stats.steps, 0);
}

TEST(PlanningRunTest, ThePlannerTimeBudgetIsARoadmapBudget) {
  Scene scene = load_small("plate_hole_sealed.yaml");
  scene.planner.max_milestones = 1'000'000;
  scene.planner.max_seconds = 0.05;
  const PlanningResult r = run(scene);
  EXPECT_EQ(r.run.outcome, RunOutcome::kRoadmapBudget) << r.run.message;
  ASSERT_TRUE(r.run.failure.has_value());
  EXPECT_EQ(r.run.failure->budget, BudgetSetting::kMaxSeconds);
  EXPECT_LT(r.plan.milestones, 1'000'000U);
}

// A fresh folder per test, removed afterwards.
struct CacheDir {
  std::filesystem::path path;
  explicit CacheDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("softplan_cache_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
  }
  ~CacheDir() { std::filesystem::remove_all(path); }
  CacheDir(const CacheDir&) = delete;
  CacheDir& operator=(const CacheDir&) = delete;
};

void expect_same_run(const PlanningResult& a, const PlanningResult& b) {
  EXPECT_EQ(a.run.outcome, b.run.outcome);
  EXPECT_EQ(a.plan.path, b.plan.path);
  EXPECT_EQ(a.plan.visited, b.plan.visited);
  EXPECT_EQ(a.plan.removed_edges.size(), b.plan.removed_edges.size());
  EXPECT_EQ(a.plan.final_milestones, b.plan.final_milestones);
  EXPECT_EQ(a.run.stats.steps, b.run.stats.steps);
  EXPECT_EQ(a.run.stats.final_centroid, b.run.stats.final_centroid);  // bitwise
}

// detour replans (the slot breaks a limit) and grows its roadmap again: the cached run must
// match the fresh one step for step, since the loop reseeds after the initial roadmap either way.
TEST(PlanningRunTest, ACachedRoadmapGivesTheSameRunAsAGrownOne) {
  const Scene scene = load_small("detour.yaml");
  const CacheDir dir("same_run");
  const PlanningResult fresh = run(scene);
  PlanningOptions options;
  options.roadmap_cache_dir = dir.path.string();
  const PlanningResult first = run(scene, options);
  EXPECT_EQ(first.plan.trace.cache, RoadmapCacheState::kMiss);
  const PlanningResult second = run(scene, options);
  EXPECT_EQ(second.plan.trace.cache, RoadmapCacheState::kHit) << second.plan.trace.cache_note;
  expect_same_run(fresh, first);
  expect_same_run(fresh, second);
  EXPECT_LT(second.plan.trace.counters.milestones_grown,
            first.plan.trace.counters.milestones_grown);
}

TEST(PlanningRunTest, AStaleCacheEntryIsNeverUsed) {
  const Scene scene = load_small("narrow_gap.yaml");
  const CacheDir dir("stale");
  PlanningOptions options;
  options.roadmap_cache_dir = dir.path.string();
  const PlanningResult fresh = run(scene, options);
  ASSERT_EQ(fresh.plan.trace.cache, RoadmapCacheState::kMiss);
  // The same file name with another key inside (as a hash collision or a hand edit would leave).
  std::filesystem::path key_file;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path))
    if (entry.path().extension() == ".key") key_file = entry.path();
  ASSERT_FALSE(key_file.empty());
  std::stringstream buffer;
  buffer << std::ifstream(key_file).rdbuf();
  std::string text = buffer.str();
  const std::size_t at = text.find("seed ");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 5, "9");
  std::ofstream(key_file) << text;
  const PlanningResult again = run(scene, options);
  EXPECT_EQ(again.plan.trace.cache, RoadmapCacheState::kStale);
  expect_same_run(fresh, again);
  // A changed obstacle is another key, so another entry: a miss, not a hit.
  Scene moved = scene;
  moved.obstacles[0].center.y += 0.01;
  EXPECT_EQ(run(moved, options).plan.trace.cache, RoadmapCacheState::kMiss);
}

}  // namespace
}  // namespace softplan::run
