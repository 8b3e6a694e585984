// The run layer's view of a soft world, on the spring-cloud test double (no real backend): a
// soft obstacle that breaks its limits fails the segment with its constraint and its name, the
// edge goes and the loop replans; without limits it never fails; report.json's soft_obstacles.
// The real backends' runs of the shipped soft scenes are the lead's, after the merge.

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "follow/spring_cloud_simulator.hpp"
#include "run/run_test_support.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/run/report_json.hpp"

namespace softplan::run {
namespace {

constexpr double kPushRadius = 0.2;  // m: the body's reach into the obstacle (radius 0.1 + 0.1)

// A 42-node ball of radius 0.1 m from (0, 0, 0) to (2, 0, 0) and a soft blob of radius 0.15 m
// in the straight line's way at (1, 0, 0), its lowest nodes anchored. No rigid obstacle.
Scene blob_scene() {
  Scene scene;
  scene.source_path = "<test soft blob>";
  scene.name = "test_soft_blob";
  scene.world.bounds = {{-1.0, -1.2, -0.4}, {3.0, 1.2, 0.4}};
  scene.world.gravity = {0.0, 0.0, 0.0};
  scene.body.mesh = make_icosphere(1, 0.1);
  scene.body.radius = 0.1;
  scene.body.mass = 0.5;
  scene.body.stiffness = 500.0;
  scene.body.damping = 0.5;
  scene.body.gas_amount = 0.0;
  TaskSettings task;
  task.start = {0.0, 0.0, 0.0};
  task.goal = {2.0, 0.0, 0.0};
  task.goal_tolerance = 0.1;
  scene.task = task;
  scene.constraints.max_spring_strain = 10.0;  // the body's own limits never break here
  scene.constraints.min_volume_ratio = 0.0;
  scene.simulation.dt = 1e-3;
  scene.simulation.max_time = 30.0;
  scene.planner.max_replans = 20;
  SoftObstacle blob;
  blob.name = "blob";
  blob.body.mesh = make_icosphere(1, 0.15);
  blob.body.position = {1.0, 0.0, 0.0};
  blob.body.mass = 0.2;
  blob.body.stiffness = 200.0;
  blob.body.damping = 0.2;
  blob.body.gas_amount = 0.0;
  blob.anchors = {{{0.8, -0.2, -0.2}, {1.2, -0.12, 0.2}}};
  scene.soft_obstacles = {blob};
  return scene;
}

struct SoftRun {
  RunResult result;
  std::int64_t records = 0;
};

// The planning loop on the test double carrying the scene's obstacle.
SoftRun run_on_double(const Scene& scene) {
  RunContext context = test::make_context(scene);
  auto sim = std::make_unique<testing::SpringCloudSimulator>(context.model());
  sim->drag = 2.0;
  sim->push_radius = kPushRadius;
  for (std::size_t i = 0; i < scene.soft_obstacles.size(); ++i) {
    Result<SoftBodyModel> model = build_soft_obstacle_model(context.scene(), i);
    EXPECT_TRUE(model.ok());
    sim->add_soft_obstacle(std::move(model).value());
  }
  context.replace_simulator(std::move(sim));
  SoftRun out;
  StepCallback count([&](const StepRecord&) { ++out.records; });
  RunObserver* observers[] = {&count};
  out.result = run_planning(context, {}, observers);
  return out;
}

TEST(SoftWorldRunTest, AFragileObstacleFailsTheSegmentByNameAndTheRunGoesRound) {
  Scene scene = blob_scene();
  scene.soft_obstacles[0].limits.max_spring_strain = 0.05;
  const SoftRun run = run_on_double(scene);
  const RunResult& r = run.result;
  ASSERT_TRUE(r.planning.has_value());
  EXPECT_EQ(r.outcome, RunOutcome::kSuccess) << r.message;
  ASSERT_FALSE(r.planning->removed_edges.empty());
  const RemovedEdge& first = r.planning->removed_edges.front();
  EXPECT_EQ(first.constraint, BrokenConstraint::kSoftObstacleStrain);
  EXPECT_EQ(first.soft_obstacle, "blob");
  EXPECT_GT(first.value, 0.05);
  EXPECT_EQ(first.limit, 0.05);
  EXPECT_EQ(r.planning->replans, static_cast<int>(r.planning->removed_edges.size()));
  for (const RemovedEdge& e : r.planning->removed_edges) EXPECT_EQ(e.soft_obstacle, "blob");
  ASSERT_EQ(r.stats.soft_obstacles.size(), 1U);
  EXPECT_EQ(r.stats.soft_obstacles[0].name, "blob");
  EXPECT_GT(r.stats.soft_obstacles[0].max_spring_strain, 0.05);  // the failed attempt's damage
  EXPECT_GT(r.stats.soft_obstacles[0].max_displacement, 0.0);
  EXPECT_GT(r.stats.soft_obstacles[0].energy_absorbed, 0.0);
  // The last path keeps clear of the blob: no milestone on it within the body's reach.
  for (const Vec3& p : r.planning->path_positions)
    if (norm(p - Vec3{1, 0, 0}) < 1e-9) ADD_FAILURE() << "the last path crosses the blob";

  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["schema_version"], kReportSchemaVersion);
  ASSERT_EQ(j["soft_obstacles"].size(), 1U);
  EXPECT_EQ(j["soft_obstacles"][0]["name"], "blob");
  EXPECT_DOUBLE_EQ(j["soft_obstacles"][0]["max_spring_strain"].get<double>(),
                   r.stats.soft_obstacles[0].max_spring_strain);
  EXPECT_DOUBLE_EQ(j["soft_obstacles"][0]["energy_absorbed"].get<double>(),
                   r.stats.soft_obstacles[0].energy_absorbed);
  EXPECT_EQ(j["removed_edges"][0]["constraint"], "soft_obstacle_strain");
  EXPECT_EQ(j["removed_edges"][0]["soft_obstacle"], "blob");
}

TEST(SoftWorldRunTest, AnObstacleWithoutLimitsIsNeverAFailure) {
  const SoftRun run = run_on_double(blob_scene());
  const RunResult& r = run.result;
  ASSERT_TRUE(r.planning.has_value());
  EXPECT_EQ(r.outcome, RunOutcome::kSuccess) << r.message;
  EXPECT_TRUE(r.planning->removed_edges.empty());
  // The straight line through the blob was taken, and deformed it.
  EXPECT_TRUE(r.planning->trace.direct_connection);
  ASSERT_EQ(r.stats.soft_obstacles.size(), 1U);
  EXPECT_GT(r.stats.soft_obstacles[0].max_spring_strain, 0.05);
  EXPECT_GT(r.stats.soft_obstacles[0].max_displacement, 0.02);
  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["soft_obstacles"][0]["name"], "blob");
}

// The goal inside the blob: any route there damages it, so the run cannot succeed, and every
// failure names the blob.
TEST(SoftWorldRunTest, AGoalReachedOnlyByDamagingTheWorldHasNoSafePath) {
  Scene scene = blob_scene();
  scene.soft_obstacles[0].limits.max_spring_strain = 0.05;
  scene.task->goal = {1.0, 0.0, 0.0};
  // A roadmap that cannot grow: once every edge into the goal has failed, no route is left.
  scene.planner.initial_milestones = 30;
  scene.planner.max_milestones = 30;
  scene.planner.max_replans = 200;
  const SoftRun run = run_on_double(scene);
  const RunResult& r = run.result;
  ASSERT_TRUE(r.planning.has_value());
  EXPECT_EQ(r.outcome, RunOutcome::kNoSafePath) << r.message;
  ASSERT_TRUE(r.failure.has_value());
  EXPECT_GE(r.failure->removed_soft_obstacle_strain, 1);
  EXPECT_EQ(r.failure->damaged_soft_obstacles, std::vector<std::string>{"blob"});
  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["failure"]["damaged_soft_obstacles"], nlohmann::json::array({"blob"}));
  EXPECT_GE(j["failure"]["failures_by_constraint"]["soft_obstacle_strain"].get<int>(), 1);
}

// A rigid world: no soft_obstacles in the result, [] in the report.
TEST(SoftWorldRunTest, ARigidWorldReportsAnEmptyList) {
  Scene scene = blob_scene();
  scene.soft_obstacles.clear();
  const SoftRun run = run_on_double(scene);
  EXPECT_TRUE(run.result.stats.soft_obstacles.empty());
  const nlohmann::json j = nlohmann::json::parse(report_json(run.result));
  EXPECT_TRUE(j["soft_obstacles"].is_array());
  EXPECT_TRUE(j["soft_obstacles"].empty());
  EXPECT_TRUE(j["removed_edges"].empty());
}

}  // namespace
}  // namespace softplan::run
