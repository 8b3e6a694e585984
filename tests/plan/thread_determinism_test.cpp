// Every plan owns its randomness: K plans with distinct seeds run in K threads at once give
// exactly what the same K plans give one after another (milestone bits, edges, paths, controls).
// Each planner kind and each sampler; the kinodynamic planners on a tiny budget. The runs start
// together (a latch) and the batch is repeated, so that a shared seed sequence shows up as a
// mismatch. A simulator's own threads (simulation.threads 2, a 10 242-node body on a floor) inside
// concurrent runs too. This binary is also the one the ThreadSanitizer step of scripts/test.sh
// runs.

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "geometry/generators.hpp"
#include "plan/kinodynamic.hpp"
#include "plan/roadmap.hpp"
#include "plan/roadmap_test_support.hpp"
#include "scene/obstacle_field.hpp"
#include "scene/scene_enums.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

constexpr int kRuns = 4;    // plans per batch, one thread each
constexpr int kRounds = 3;  // concurrent batches compared with the sequential one
constexpr int kPlansPerJob = 3;

// Runs job(0..kRuns-1) one after another, then kRounds times all at once, and expects every
// concurrent result equal to the sequential one. `same` compares two results. The threads spin
// until all have arrived (a latch would wake them one by one, microseconds apart, long enough
// for one to finish constructing its planner before the next starts); each job makes several
// plans, so that constructions overlap many times per round.
template <typename R>
void expect_threads_match_sequence(const std::function<R(int)>& job,
                                   const std::function<void(const R&, const R&, int)>& same) {
  std::vector<R> sequential;
  for (int i = 0; i < kRuns; ++i) sequential.push_back(job(i));
  for (int round = 0; round < kRounds; ++round) {
    std::vector<R> concurrent(kRuns);
    std::atomic<int> arrived{0};
    std::vector<std::thread> threads;
    for (int i = 0; i < kRuns; ++i)
      threads.emplace_back([&, i] {
        arrived.fetch_add(1);
        while (arrived.load() < kRuns) {
        }
        concurrent[static_cast<std::size_t>(i)] = job(i);
      });
    for (std::thread& t : threads) t.join();
    for (int i = 0; i < kRuns; ++i)
      same(sequential[static_cast<std::size_t>(i)], concurrent[static_cast<std::size_t>(i)], i);
  }
}

// Job i's seeds: kPlansPerJob of them, distinct across jobs.
unsigned seed_of(int job, int plan) {
  return 11U + 7U * static_cast<unsigned>(job * kPlansPerJob + plan);
}

// --- point-robot roadmaps ---------------------------------------------------------------------

// A unit box with a wall at x = 0 pierced by a 0.3 m square window: clutter for the samplers
// that look for obstacles, a narrow passage for the bridge test, and a path that needs a
// detour through the window.
bool clear(const Vec3& p) {
  const bool in_wall = std::abs(p.x) < 0.05;
  const bool in_window = std::abs(p.y) < 0.15 && std::abs(p.z) < 0.15;
  return !in_wall || in_window;
}
double clearance(const Vec3& p) {
  const double to_wall = std::abs(p.x) - 0.05;
  const double to_window_edge = 0.15 - std::max(std::abs(p.y), std::abs(p.z));
  return std::abs(p.x) < 0.05 ? std::min(to_window_edge, 0.05 - std::abs(p.x)) : to_wall;
}

struct RoadmapRun {
  RoadmapGraph graph;
  std::vector<MilestoneId> path;
  std::vector<MilestoneId> replanned;  // after a region on the first path was blocked
};

// `between`: when set, a roadmap built (with another seed) between the steps of this plan.
RoadmapRun plan_roadmap(PlannerKind kind, SamplerKind sampler, unsigned seed,
                        Roadmap* between = nullptr) {
  RoadmapConfig config;
  config.kind = kind;
  config.sampler = sampler;
  config.bounds = {{-1, -1, -1}, {1, 1, 1}};
  config.clearance = clearance;
  config.sampler_std_dev = 0.1;
  config.motion_resolution = 0.02;
  config.seed = seed;
  config.rrt_max_iterations = 20'000;
  Roadmap roadmap(config, clear);
  RoadmapRun run;
  // The straight line crosses the wall: every path goes through the window.
  const MilestoneId start = roadmap.attach({-0.7, 0.5, 0.4}).value();
  const MilestoneId goal = roadmap.attach({0.7, 0.5, -0.4}).value();
  const auto meanwhile = [between, seed] {
    if (between == nullptr) return;
    RoadmapConfig other = between->config();
    other.seed = seed + 500U;
    Roadmap fresh(other, clear);  // constructed, and grown, while this plan is under way
    fresh.grow(20);
    between->grow(20);
  };
  meanwhile();
  run.path = find_path(roadmap, start, goal, 400, 100).path;
  meanwhile();
  if (run.path.size() > 2) {
    roadmap.block_region(roadmap.milestone(run.path[run.path.size() / 2]), 0.05);
    roadmap.reseed(seed + 1000U);
    run.replanned = find_path(roadmap, start, goal, 600, 100).path;
  }
  run.graph = roadmap.graph();
  return run;
}

struct RoadmapCase {
  PlannerKind kind;
  SamplerKind sampler;
};

class RoadmapThreadTest : public ::testing::TestWithParam<RoadmapCase> {};

TEST_P(RoadmapThreadTest, ConcurrentPlansEqualSequentialOnes) {
  const RoadmapCase c = GetParam();
  using Runs = std::vector<RoadmapRun>;
  const std::function<Runs(int)> job = [c](int i) {
    Runs runs;
    for (int k = 0; k < kPlansPerJob; ++k)
      runs.push_back(plan_roadmap(c.kind, c.sampler, seed_of(i, k)));
    return runs;
  };
  const std::function<void(const Runs&, const Runs&, int)> same = [](const Runs& a, const Runs& b,
                                                                     int i) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      SCOPED_TRACE("job " + std::to_string(i) + ", plan " + std::to_string(k));
      test::expect_same_graph(a[k].graph, b[k].graph);
      EXPECT_EQ(a[k].path, b[k].path);
      EXPECT_EQ(a[k].replanned, b[k].replanned);
    }
  };
  expect_threads_match_sequence(job, same);
}

// Without threads: a plan does not change when another plan is built and run in the middle of
// it (OMPL's process-wide seed sequence once made RRTConnect's per-query samplers, allocated
// lazily, depend on every roadmap constructed since).
TEST_P(RoadmapThreadTest, InterleavedPlansEqualSeparateOnes) {
  const RoadmapCase c = GetParam();
  const RoadmapRun alone = plan_roadmap(c.kind, c.sampler, seed_of(0, 0));
  RoadmapConfig config;
  config.kind = c.kind;
  config.sampler = c.sampler;
  config.bounds = {{-1, -1, -1}, {1, 1, 1}};
  config.clearance = clearance;
  config.seed = seed_of(0, 2);
  Roadmap other(config, clear);  // grown between the steps of the plan
  const RoadmapRun interleaved = plan_roadmap(c.kind, c.sampler, seed_of(0, 0), &other);
  test::expect_same_graph(alone.graph, interleaved.graph);
  EXPECT_EQ(alone.path, interleaved.path);
  EXPECT_EQ(alone.replanned, interleaved.replanned);
}

// The plans are not trivially equal: distinct seeds grow distinct roadmaps (so that a test of
// equality has something to compare).
TEST_P(RoadmapThreadTest, SeedsGiveDistinctRoadmaps) {
  const RoadmapCase c = GetParam();
  const RoadmapRun a = plan_roadmap(c.kind, c.sampler, seed_of(0, 0));
  const RoadmapRun b = plan_roadmap(c.kind, c.sampler, seed_of(0, 1));
  EXPECT_FALSE(test::same_bits(a.graph.milestones, b.graph.milestones));
}

// The wall makes the search detour through the window, and the replan after a blocked region
// runs (uniform sampling finds the window within the budget).
TEST(RoadmapThreadTest, ThePlansDetourAndReplan) {
  const RoadmapRun run = plan_roadmap(PlannerKind::kPrm, SamplerKind::kUniform, seed_of(0, 0));
  EXPECT_GE(run.path.size(), 3U);
  EXPECT_GE(run.replanned.size(), 3U);
}

INSTANTIATE_TEST_SUITE_P(
    Planners, RoadmapThreadTest,
    ::testing::Values(RoadmapCase{PlannerKind::kPrm, SamplerKind::kUniform},
                      RoadmapCase{PlannerKind::kPrm, SamplerKind::kGaussian},
                      RoadmapCase{PlannerKind::kPrm, SamplerKind::kObstacleBased},
                      RoadmapCase{PlannerKind::kPrm, SamplerKind::kBridgeTest},
                      RoadmapCase{PlannerKind::kPrm, SamplerKind::kMaxClearance},
                      RoadmapCase{PlannerKind::kLazyPrm, SamplerKind::kUniform},
                      RoadmapCase{PlannerKind::kPrmStar, SamplerKind::kUniform},
                      RoadmapCase{PlannerKind::kRrtConnect, SamplerKind::kUniform}),
    [](const auto& param_info) {
      return std::string(kPlannerKinds.name(param_info.param.kind)) + "_" +
             std::string(kSamplerKinds.name(param_info.param.sampler));
    });

// --- soft obstacles ----------------------------------------------------------------------------

// A scene with a soft blob on the straight line (deformation_cost.hpp): its estimate is shared by
// the roadmap's closures, so concurrent plans must still be the sequential ones, weighed (cost)
// or planned around (avoid).
RoadmapRun plan_soft_scene(SoftObstaclePolicy policy, unsigned seed) {
  Scene scene;
  scene.world.bounds = {{-1, -1, -1}, {1, 1, 1}};
  scene.body.mesh = make_icosphere(1, 0.1);
  SoftObstacle blob;
  blob.name = "blob";
  blob.body.mesh = make_icosphere(2, 0.3);
  blob.body.gas_amount = 10.0;
  scene.soft_obstacles = {blob};
  scene.planner.soft_obstacles = policy;
  scene.planner.soft_cost = 10.0;
  scene.planner.clearance = 0.05;
  scene.planner.seed = seed;
  const ObstacleField field(scene.obstacles);
  Roadmap roadmap = make_scene_roadmap(scene, field);
  roadmap.grow(150);
  const MilestoneId start = roadmap.attach({-0.8, 0.0, 0.0}).value();
  const MilestoneId goal = roadmap.attach({0.8, 0.0, 0.0}).value();
  RoadmapRun run;
  run.path = find_path(roadmap, start, goal, 400, 100).path;
  run.graph = roadmap.graph();
  return run;
}

TEST(SoftRoadmapThreadTest, ConcurrentPlansEqualSequentialOnes) {
  for (const SoftObstaclePolicy policy : {SoftObstaclePolicy::kCost, SoftObstaclePolicy::kAvoid}) {
    using Runs = std::vector<RoadmapRun>;
    const std::function<Runs(int)> job = [policy](int i) {
      Runs runs;
      for (int k = 0; k < kPlansPerJob; ++k) runs.push_back(plan_soft_scene(policy, seed_of(i, k)));
      return runs;
    };
    const std::function<void(const Runs&, const Runs&, int)> same = [](const Runs& a, const Runs& b,
                                                                       int i) {
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k) {
        SCOPED_TRACE("job " + std::to_string(i) + ", plan " + std::to_string(k));
        test::expect_same_graph(a[k].graph, b[k].graph);
        EXPECT_EQ(a[k].path, b[k].path);
        EXPECT_GE(a[k].path.size(), 3U);  // round the blob, never straight through it
      }
    };
    expect_threads_match_sequence(job, same);
  }
}

// --- kinodynamic planners ---------------------------------------------------------------------

constexpr double kDt = 1.0 / 250.0;

Scene free_scene() {
  Scene scene;
  scene.source_path = "<thread determinism test>";
  scene.world.bounds = {{-1, -1, -1}, {1.5, 1, 1}};
  scene.world.gravity = {0, 0, 0};
  scene.body.mesh = make_icosphere(1, 0.2);
  scene.body.mass = 0.5;
  scene.body.stiffness = 300.0;
  scene.body.gas_amount = 4.0;
  scene.simulation.dt = kDt;
  return scene;
}

KinodynamicProblem tiny_problem(PlannerKind kind, unsigned seed) {
  KinodynamicProblem p;
  p.kind = kind;
  p.settings.max_force = 4.0;
  p.settings.step_duration = 0.04;
  p.settings.max_steps = 4;
  p.settings.max_propagations = 150;  // a tiny budget: the tree, not the solution, is compared
  p.goal.goal = {1.2, 0.5, 0.0};
  p.goal.tolerance = 0.1;
  p.limits = {0.5, 0.5};
  p.bounds = {{-1, -1, -1}, {1.5, 1, 1}};
  p.dt = kDt;
  p.max_time = 10.0;
  p.seed = seed;
  return p;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

void expect_same_plan(const KinodynamicPlan& a, const KinodynamicPlan& b) {
  EXPECT_EQ(a.end, b.end);
  EXPECT_EQ(a.propagations, b.propagations);
  EXPECT_EQ(a.invalid_propagations, b.invalid_propagations);
  EXPECT_EQ(a.restores, b.restores);
  EXPECT_EQ(a.sim_steps, b.sim_steps);
  EXPECT_EQ(a.tree_states, b.tree_states);
  EXPECT_EQ(a.peak_snapshots, b.peak_snapshots);
  EXPECT_TRUE(same_bits(a.goal_distance, b.goal_distance));
  ASSERT_EQ(a.controls.size(), b.controls.size());
  for (std::size_t i = 0; i < a.controls.size(); ++i) {
    EXPECT_TRUE(same_bits(a.controls[i].control.force, b.controls[i].control.force)) << i;
    EXPECT_TRUE(same_bits(a.controls[i].control.squeeze, b.controls[i].control.squeeze)) << i;
    EXPECT_TRUE(same_bits(a.controls[i].control.torque, b.controls[i].control.torque)) << i;
    EXPECT_EQ(a.controls[i].steps, b.controls[i].steps) << i;
  }
}

class KinodynamicThreadTest : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(KinodynamicThreadTest, ConcurrentPlansEqualSequentialOnes) {
  const PlannerKind kind = GetParam();
  const Scene scene = free_scene();
  using Plans = std::vector<KinodynamicPlan>;
  const std::function<Plans(int)> job = [kind, &scene](int i) {
    Plans plans;
    for (int k = 0; k < kPlansPerJob; ++k) {
      Result<std::unique_ptr<Simulator>> sim = make_scene_simulator("native", scene);
      EXPECT_TRUE(sim.ok());
      plans.push_back(plan_kinodynamic(tiny_problem(kind, seed_of(i, k)), *sim.value()));
    }
    return plans;
  };
  const std::function<void(const Plans&, const Plans&, int)> same = [](const Plans& a,
                                                                       const Plans& b, int i) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      SCOPED_TRACE("job " + std::to_string(i) + ", plan " + std::to_string(k));
      expect_same_plan(a[k], b[k]);
    }
  };
  expect_threads_match_sequence(job, same);
}

// Distinct seeds explore distinct trees (the equality above compares something).
TEST_P(KinodynamicThreadTest, SeedsGiveDistinctPlans) {
  const Scene scene = free_scene();
  std::vector<KinodynamicPlan> plans;
  for (const unsigned seed : {3U, 8U}) {
    Result<std::unique_ptr<Simulator>> sim = make_scene_simulator("native", scene);
    ASSERT_TRUE(sim.ok());
    plans.push_back(plan_kinodynamic(tiny_problem(GetParam(), seed), *sim.value()));
  }
  ASSERT_FALSE(plans[0].controls.empty());
  ASSERT_FALSE(plans[1].controls.empty());
  EXPECT_FALSE(same_bits(plans[0].controls[0].control.force, plans[1].controls[0].control.force));
}

// --- a simulator's own threads ----------------------------------------------------------------

constexpr int kBodySteps = 12;
constexpr double kBodyDt = 1e-4;  // s, well inside the stable step of 10 242 nodes at k = 300

// A 10 242-node ball (icosphere level 5) just touching a box floor under gravity, thrown sideways
// at a speed of its own per job: its steps have forces, contacts and friction to split.
Scene floor_scene(int job, int threads) {
  Scene scene = free_scene();
  scene.body.mesh = make_icosphere(5, 0.2);
  scene.body.velocity = {0.1 * (job + 1), 0.0, -0.05};
  scene.world.gravity = {0, 0, -9.81};
  Obstacle floor;
  floor.kind = ObstacleKind::kBox;
  floor.name = "floor";
  floor.center = {0.0, 0.0, -0.7};
  floor.half_extents = {1.0, 1.0, 0.5};  // top at z = -0.2, the ball's bottom
  scene.obstacles.push_back(floor);
  scene.simulation.dt = kBodyDt;
  scene.simulation.threads = threads;
  return scene;
}

struct BodyState {
  std::vector<Vec3> positions;
  std::vector<Vec3> velocities;
  int threads = 0;
};

BodyState step_body(int job, int threads) {
  Result<std::unique_ptr<Simulator>> made =
      make_scene_simulator("native", floor_scene(job, threads));
  EXPECT_TRUE(made.ok());
  if (!made.ok()) return {};
  Simulator& sim = *made.value();
  for (int n = 0; n < kBodySteps; ++n) EXPECT_TRUE(sim.step(kBodyDt).ok()) << n;
  return {{sim.positions().begin(), sim.positions().end()},
          {sim.velocities().begin(), sim.velocities().end()},
          sim.threads()};
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

// Each run steps its body on 2 threads of its own while the other runs do the same: the states
// are those of the same runs one after another, and those of 1 thread.
TEST(SimulatorThreadTest, TwoThreadBodiesInConcurrentRunsEqualSequentialAndOneThread) {
  const std::function<BodyState(int)> job = [](int i) { return step_body(i, 2); };
  const std::function<void(const BodyState&, const BodyState&, int)> same =
      [](const BodyState& a, const BodyState& b, int i) {
        SCOPED_TRACE("job " + std::to_string(i));
        ASSERT_EQ(a.positions.size(), 10242u);
        EXPECT_EQ(a.threads, 2);
        EXPECT_EQ(b.threads, 2);
        EXPECT_TRUE(same_bits(a.positions, b.positions));
        EXPECT_TRUE(same_bits(a.velocities, b.velocities));
      };
  expect_threads_match_sequence(job, same);
  const BodyState two = step_body(1, 2);
  const BodyState one = step_body(1, 1);
  EXPECT_EQ(one.threads, 1);
  EXPECT_TRUE(same_bits(one.positions, two.positions));
  EXPECT_TRUE(same_bits(one.velocities, two.velocities));
  // The jobs differ (the equality above compares something).
  EXPECT_FALSE(same_bits(step_body(0, 2).positions, two.positions));
}

INSTANTIATE_TEST_SUITE_P(Planners, KinodynamicThreadTest,
                         ::testing::Values(PlannerKind::kKinodynamicRrt, PlannerKind::kSst,
                                           PlannerKind::kKpiece),
                         [](const auto& param_info) {
                           return std::string(kPlannerKinds.name(param_info.param));
                         });

}  // namespace
}  // namespace softplan
