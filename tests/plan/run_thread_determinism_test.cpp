// The whole run API (run_scene: roadmap, follower, simulator, kinodynamic planner) in two threads
// at once gives the same trajectories and reports as the same two runs one after another, bit
// for bit (wall-clock timings aside). Lives with the plan tests because what it guards is the
// planners' seeding (src/plan/ompl_rng.hpp); the run layer has no randomness of its own.

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/run/report_json.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::run {
namespace {

struct RunRecord {
  std::vector<std::uint64_t> trajectory;  // the bits of every recorded state's numbers
  nlohmann::json report;                  // report.json without its wall-clock timings
  RunOutcome outcome = RunOutcome::kCompleted;
};

void append_bits(std::vector<std::uint64_t>& out, double v) {
  out.push_back(std::bit_cast<std::uint64_t>(v));
}

void strip_timings(nlohmann::json& j) {
  if (!j.is_object() && !j.is_array()) return;
  if (j.is_object()) {
    j.erase("wall_seconds");
    j.erase("plan_seconds");
    j.erase("scene");
  }
  for (nlohmann::json& child : j) strip_timings(child);
}

Scene load(const std::string& path) {
  Result<Scene> loaded = load_scene(std::string(SOFTPLAN_SOURCE_DIR) + "/" + path);
  EXPECT_TRUE(loaded.ok());
  return std::move(loaded).value();
}

RunRecord record_run(const Scene& scene, unsigned seed) {
  RunOverrides overrides;
  overrides.seed = seed;
  overrides.max_wall_seconds = 0.0;  // no wall-clock limit: the only non-deterministic end
  Result<RunContext> context = RunContext::create(scene, overrides);
  EXPECT_TRUE(context.ok());
  RunRecord record;
  StepCallback collect([&record](const StepRecord& r) {
    for (const double v : {r.time, r.centroid.x, r.centroid.y, r.centroid.z, r.volume_ratio,
                           r.max_spring_strain, r.kinetic_energy})
      append_bits(record.trajectory, v);
    record.trajectory.push_back(static_cast<std::uint64_t>(r.segment_from));
    record.trajectory.push_back(static_cast<std::uint64_t>(r.segment_to));
  });
  RunObserver* observers[] = {&collect};
  const RunResult result = run_scene(context.value(), {}, observers);
  record.outcome = result.outcome;
  record.report = nlohmann::json::parse(report_json(result));
  strip_timings(record.report);
  return record;
}

void expect_two_threads_match_sequence(const Scene& scene) {
  const unsigned seeds[2] = {1U, 2U};
  std::vector<RunRecord> sequential;
  for (const unsigned seed : seeds) sequential.push_back(record_run(scene, seed));
  std::vector<RunRecord> concurrent(2);
  std::atomic<int> arrived{0};  // spin, so that both start at once (thread_determinism_test.cpp)
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < 2; ++i)
    threads.emplace_back([&, i] {
      arrived.fetch_add(1);
      while (arrived.load() < 2) {
      }
      concurrent[i] = record_run(scene, seeds[i]);
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE("seed " + std::to_string(seeds[i]));
    EXPECT_EQ(sequential[i].outcome, concurrent[i].outcome);
    EXPECT_FALSE(sequential[i].trajectory.empty());
    EXPECT_TRUE(sequential[i].trajectory == concurrent[i].trajectory);
    EXPECT_EQ(sequential[i].report, concurrent[i].report);
  }
  // Two seeds, two motions: otherwise the comparison above would prove little.
  EXPECT_FALSE(sequential[0].trajectory == sequential[1].trajectory);
}

// A point-robot run that plans around a box and follows until simulation.max_time (exit 6).
TEST(RunThreadDeterminism, PlanningRunInTwoThreads) {
  Scene scene = load("tests/reliability/cases/time_runs_out.yaml");
  Obstacle box;
  box.kind = ObstacleKind::kBox;
  box.name = "block";
  box.half_extents = {0.1, 0.4, 0.4};
  scene.obstacles.push_back(box);
  scene.simulation.max_time = 0.3;
  expect_two_threads_match_sequence(scene);
}

// The kinodynamic RRT on the ledge, on a budget small enough for a unit test.
TEST(RunThreadDeterminism, KinodynamicRunInTwoThreads) {
  Scene scene = load("scenes/ledge.yaml");
  scene.planner.kind = PlannerKind::kKinodynamicRrt;
  scene.planner.kinodynamic.max_propagations = 200;
  expect_two_threads_match_sequence(scene);
}

}  // namespace
}  // namespace softplan::run
