// The free run through the run API: records, result, no files.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run/run_test_support.hpp"
#include "softplan/run/report_json.hpp"

namespace softplan::run {
namespace {

using test::drop_scene;
using test::make_context;

TEST(FreeRun, RecordsEveryStateAndSummarisesThem) {
  RunContext context = make_context(drop_scene(1e-3, 0.5));
  std::vector<StepRecord> records;
  StepCallback collect([&](const StepRecord& r) { records.push_back(r); });
  RunObserver* observers[] = {&collect};
  const RunResult r = run_free(context, observers);

  EXPECT_EQ(r.outcome, RunOutcome::kCompleted);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(exit_code(r.outcome), ExitCode::kSuccess);
  EXPECT_FALSE(r.planning.has_value());
  EXPECT_EQ(r.backend, "native");
  EXPECT_EQ(r.nodes, 162U);
  EXPECT_EQ(r.stats.steps, 500);
  EXPECT_NEAR(r.stats.sim_seconds, 0.5, 1e-9);
  ASSERT_EQ(records.size(), 501U);  // t = 0 and 500 steps
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i].index, static_cast<std::int64_t>(i));
    EXPECT_EQ(records[i].segment_from, -1);
    EXPECT_EQ(records[i].plan.roadmap, nullptr);
  }
  EXPECT_EQ(records.front().time, 0.0);
  EXPECT_EQ(records.back().time, r.stats.sim_seconds);
  // The result's extremes are the records' extremes, exactly.
  double min_v = records[0].volume_ratio;
  double max_s = records[0].max_spring_strain;
  bool contact = false;
  for (const StepRecord& rec : records) {
    min_v = std::min(min_v, rec.volume_ratio);
    max_s = std::max(max_s, rec.max_spring_strain);
    contact = contact || rec.contacts > 0;
  }
  EXPECT_EQ(r.stats.min_volume_ratio, min_v);
  EXPECT_EQ(r.stats.max_spring_strain, max_s);
  EXPECT_EQ(r.stats.final_volume_ratio, records.back().volume_ratio);
  EXPECT_EQ(r.stats.final_centroid, records.back().centroid);
  EXPECT_TRUE(contact);
  // Dropped from 0.2 m above the floor: after 0.5 s it has landed and sits above the floor.
  EXPECT_GT(r.stats.final_centroid.y, 0.25);
  EXPECT_LT(r.stats.final_centroid.y, 0.7);
  EXPECT_LT(r.stats.max_penetration, 0.005);
}

TEST(FreeRun, UnstableRunSaysWhere) {
  Scene scene = drop_scene(0.05, 2.0);  // far beyond the stability limit
  scene.body.stiffness = 5000.0;
  RunContext context = make_context(scene);
  const RunResult r = run_free(context);
  EXPECT_EQ(r.outcome, RunOutcome::kUnstable);
  EXPECT_EQ(exit_code(r.outcome), ExitCode::kUnstable);
  ASSERT_TRUE(r.instability.has_value());
  EXPECT_GE(r.instability->step, 1);
  EXPECT_EQ(r.instability->step, r.stats.steps + 1);  // the step that failed was rolled back
  EXPECT_FALSE(r.instability->quantity.empty());
  EXPECT_TRUE(std::isfinite(r.stats.final_volume_ratio));
}

// simulation.recovery_halvings: at twice its stable step the drop blows up; with recovery the run
// goes back to its last checkpoint at half the step, finishes max_time, and says so.
TEST(FreeRun, RecoveryHalvesTheStepFromTheLastCheckpoint) {
  Scene scene = drop_scene(1e-3, 1.0);
  scene.body.stiffness = 2000.0;  // semi-implicit Euler's limit ≈ 9e-4 s on this body
  scene.simulation.dt = 1.8e-3;
  const RunResult plain = run_free(*std::make_unique<RunContext>(make_context(scene)));
  EXPECT_EQ(plain.outcome, RunOutcome::kUnstable);
  EXPECT_EQ(plain.stats.recoveries, 0);
  scene.simulation.recovery_halvings = 3;
  RunContext context = make_context(scene);
  const RunResult r = run_free(context);
  EXPECT_EQ(r.outcome, RunOutcome::kCompleted) << r.message;
  EXPECT_GE(r.stats.recoveries, 1);
  EXPECT_LE(r.stats.recoveries, 3);
  EXPECT_EQ(r.stats.final_dt, 1.8e-3 / std::pow(2.0, r.stats.recoveries));
  EXPECT_NEAR(context.simulator().time(), 1.0, r.stats.final_dt);  // max_time, on its own clock
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("recovery_halvings"), std::string::npos);
}

// A body thrown through a 2 cm slab without swept contacts tunnels. The run is not
// `completed`: it ends `tunnelled` (exit 8), every node counted once, the penetration honest.
TEST(FreeRun, ABodyThroughAnObstacleEndsTunnelledNotCompleted) {
  RunContext context = make_context(test::slab_throw_scene(50.0, /*continuous_contacts=*/false));
  std::vector<StepRecord> records;
  StepCallback collect([&](const StepRecord& r) { records.push_back(r); });
  RunObserver* observers[] = {&collect};
  const RunResult r = run_free(context, observers);
  EXPECT_EQ(r.outcome, RunOutcome::kTunnelled) << r.message;
  EXPECT_FALSE(r.success());
  EXPECT_EQ(r.exit_status(), 8);
  EXPECT_EQ(exit_code(r.outcome), ExitCode::kTunnelled);
  EXPECT_EQ(r.stats.tunnelled_nodes, 162);  // every node went through
  EXPECT_GT(r.stats.final_centroid.x, 0.5) << "the body is on the far side";
  EXPECT_NE(r.message.find("162 of 162 body nodes passed through an obstacle"), std::string::npos)
      << r.message;
  // Per step: the counts add up to at least the distinct nodes, and the first one is dated.
  int per_step = 0;
  double deepest = 0.0;
  double first = -1.0;
  for (const StepRecord& rec : records) {
    per_step += rec.tunnelled_nodes;
    deepest = std::max(deepest, rec.max_penetration);
    if (rec.tunnelled_nodes > 0 && first < 0.0) first = rec.time;
  }
  EXPECT_GE(per_step, 162);
  EXPECT_GT(first, 0.0);
  EXPECT_EQ(r.stats.first_tunnel_time, first);
  EXPECT_EQ(r.stats.max_penetration, deepest);
  // At 50/600 m per step a node that came out behind the 2 cm slab is well past its entry face.
  EXPECT_GT(r.stats.max_penetration, 0.02);
  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["outcome"], "tunnelled");
  EXPECT_EQ(j["exit_code"], 8);
  EXPECT_EQ(j["tunnelled_nodes"], 162);
  EXPECT_EQ(j["success"], false);
}

// The same throw with the native backend's swept contacts: stopped at the slab, nothing through.
TEST(FreeRun, SweptContactsStopTheThrowAndTheRunCompletes) {
  RunContext context = make_context(test::slab_throw_scene(50.0, /*continuous_contacts=*/true));
  const RunResult r = run_free(context);
  EXPECT_EQ(r.outcome, RunOutcome::kCompleted) << r.message;
  EXPECT_EQ(r.stats.tunnelled_nodes, 0);
  EXPECT_LT(r.stats.final_centroid.x, 0.0);
  EXPECT_LT(r.stats.max_penetration, 0.005);
}

TEST(RunContext, UnknownBackendIsALocatedError) {
  RunOverrides overrides;
  overrides.backend = "no_such_backend";
  Result<RunContext> context = RunContext::create(drop_scene(1e-3, 0.01), overrides);
  ASSERT_FALSE(context.ok());
  EXPECT_EQ(context.diagnostics()[0].key, "--backend");
  EXPECT_NE(context.diagnostics()[0].message.find("expected one of: native, bullet"),
            std::string::npos);
  Scene scene = drop_scene(1e-3, 0.01);
  scene.simulation.backend = "physx";
  scene.simulation.backend_location = {"scene.yaml", 7, 12};
  const std::vector<Diagnostic> problems = check_runnable(scene);
  ASSERT_EQ(problems.size(), 1U);
  EXPECT_EQ(problems[0].to_string(),
            "scene.yaml:7:12: error: simulation.backend: unknown backend `physx`; expected one "
            "of: native, bullet");
}

// report.json's `threads` is what the simulator resolved: auto is 1 on this 162-node body, a count
// is kept, and Bullet steps on one thread whatever is asked; the trajectory is the same.
TEST(FreeRun, ReportsTheThreadsTheStepUsed) {
  const auto run_at = [](int threads, const std::string& backend) {
    Scene scene = drop_scene(1e-3, 0.05);
    scene.simulation.threads = threads;
    scene.simulation.backend = backend;
    RunContext context = make_context(scene);
    return run_free(context);
  };
  const RunResult automatic = run_at(0, "native");
  const RunResult two = run_at(2, "native");
  EXPECT_EQ(automatic.threads, 1);
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(nlohmann::json::parse(report_json(two))["threads"], 2);
  EXPECT_EQ(two.stats.final_centroid, automatic.stats.final_centroid);
  EXPECT_EQ(run_at(2, "bullet").threads, 1);
}

// One model and one field per run, shared by the simulator (not copied).
TEST(RunContext, SimulatorSharesTheContextsModel) {
  RunContext context = make_context(drop_scene(1e-3, 0.01));
  EXPECT_EQ(&context.simulator().model(), &context.model());
  EXPECT_EQ(context.shared_model().use_count(), 2);  // the context and the simulator
}

TEST(RunContext, OverridesApply) {
  Scene scene = test::load_small("narrow_gap.yaml");
  RunOverrides overrides;
  overrides.planner = PlannerKind::kLazyPrm;
  overrides.follower = FollowerKind::kDrag;
  overrides.seed = 7;
  const Scene s = apply_overrides(scene, overrides);
  EXPECT_EQ(s.planner.kind, PlannerKind::kLazyPrm);
  EXPECT_EQ(s.follower.kind, FollowerKind::kDrag);
  EXPECT_EQ(s.planner.seed, 7U);
  EXPECT_EQ(s.simulation.seed, 7U);
}

}  // namespace
}  // namespace softplan::run
