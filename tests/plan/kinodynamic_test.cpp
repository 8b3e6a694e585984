// The kinodynamic planners (kinodynamic.hpp) on a native body in free space: statistical success
// over fixed seeds, determinism for a seed, exact replay of the plan, the budget and the interrupt.

#include "plan/kinodynamic.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <memory>

#include "geometry/generators.hpp"
#include "scene/scene_enums.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

constexpr double kDt = 1.0 / 500.0;

Scene free_scene() {
  Scene scene;
  scene.source_path = "<kinodynamic test>";
  scene.world.bounds = {{-1, -1, -1}, {1.5, 1, 1}};
  scene.world.gravity = {0, 0, 0};
  scene.body.mesh = make_icosphere(1, 0.2);
  scene.body.mass = 0.5;
  scene.body.stiffness = 300.0;
  scene.body.gas_amount = 4.0;
  scene.simulation.dt = kDt;
  return scene;
}

KinodynamicProblem free_problem(PlannerKind kind, unsigned seed) {
  KinodynamicProblem p;
  p.kind = kind;
  p.settings.max_force = 4.0;
  p.settings.step_duration = 0.05;
  p.settings.max_steps = 6;
  p.settings.max_propagations = 3000;
  p.goal.goal = {0.6, 0.0, 0.0};
  p.goal.tolerance = 0.2;
  p.limits = {0.5, 0.5};
  p.bounds = {{-1, -1, -1}, {1.5, 1, 1}};
  p.dt = kDt;
  p.max_time = 10.0;
  p.seed = seed;
  return p;
}

std::unique_ptr<Simulator> make_body(const Scene& scene) {
  Result<std::unique_ptr<Simulator>> sim = make_scene_simulator("native", scene);
  EXPECT_TRUE(sim.ok());
  return std::move(sim).value();
}

// Replays the plan from the simulator's current state; true when the goal test passes at the
// end of the last control (where the planner judged it).
bool replay_reaches_goal(Simulator& sim, const KinodynamicPlan& plan,
                         const KinodynamicProblem& problem) {
  std::vector<Vec3> forces(sim.model().node_count());
  for (const ControlStep& c : plan.controls) {
    for (int k = 0; k < c.steps * plan.sim_steps_per_step; ++k) {
      std::fill(forces.begin(), forces.end(), Vec3{});
      add_control_forces(sim.model(), sim.positions(), c.control, forces);
      sim.set_external_forces(forces);
      if (!sim.step(problem.dt).ok()) return false;
    }
  }
  return goal_reached(problem.goal, sim.model(), sim.positions(),
                      mass_centroid(sim.model(), sim.positions()));
}

class KinodynamicPlannerTest : public ::testing::TestWithParam<PlannerKind> {};

// Over seeds 1..8, RRT and SST make exact plans for at least 7 (measured: all 8), KPIECE, which
// never steers toward the goal, for at least 2 (measured: 3); every exact plan replays into the
// goal. and every exact plan replays into the goal.
TEST_P(KinodynamicPlannerTest, ReachesAGoalInFreeSpaceAndReplaysExactly) {
  const Scene scene = free_scene();
  int solved = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const std::unique_ptr<Simulator> sim = make_body(scene);
    const SimSnapshot start = sim->snapshot();
    const KinodynamicProblem problem = free_problem(GetParam(), seed);
    const KinodynamicPlan plan = plan_kinodynamic(problem, *sim);
    EXPECT_LE(plan.propagations, problem.settings.max_propagations);
    EXPECT_GE(plan.peak_snapshots, 1U);
    if (!plan.solved()) continue;
    ++solved;
    EXPECT_FALSE(plan.controls.empty());
    for (const ControlStep& c : plan.controls) {
      EXPECT_LE(norm(c.control.force), problem.settings.max_force * (1 + 1e-12));
      EXPECT_GE(c.steps, problem.settings.min_steps);
      EXPECT_LE(c.steps, problem.settings.max_steps);
    }
    ASSERT_TRUE(sim->restore(start).ok());
    EXPECT_TRUE(replay_reaches_goal(*sim, plan, problem)) << "seed " << seed;
  }
  EXPECT_GE(solved, GetParam() == PlannerKind::kKpiece ? 2 : 7) << kPlannerKinds.name(GetParam());
  std::printf("%s: %d of 8 seeds solved\n", std::string(kPlannerKinds.name(GetParam())).c_str(),
              solved);
}

// The same seed plans the same controls, bit for bit.
TEST_P(KinodynamicPlannerTest, IsDeterministicForASeed) {
  const Scene scene = free_scene();
  const KinodynamicProblem problem = free_problem(GetParam(), 7);
  const std::unique_ptr<Simulator> a = make_body(scene);
  const std::unique_ptr<Simulator> b = make_body(scene);
  const KinodynamicPlan pa = plan_kinodynamic(problem, *a);
  const KinodynamicPlan pb = plan_kinodynamic(problem, *b);
  ASSERT_EQ(pa.controls.size(), pb.controls.size());
  EXPECT_EQ(pa.propagations, pb.propagations);
  for (std::size_t i = 0; i < pa.controls.size(); ++i) {
    EXPECT_EQ(pa.controls[i].control.force, pb.controls[i].control.force);
    EXPECT_EQ(pa.controls[i].steps, pb.controls[i].steps);
  }
}

INSTANTIATE_TEST_SUITE_P(Planners, KinodynamicPlannerTest,
                         ::testing::Values(PlannerKind::kKinodynamicRrt, PlannerKind::kSst,
                                           PlannerKind::kKpiece),
                         [](const auto& planner) {
                           return std::string(kPlannerKinds.name(planner.param));
                         });

// A goal out of reach within the budget: the plan ends at the budget, honestly not solved.
TEST(KinodynamicTest, BudgetEndsPlanning) {
  const Scene scene = free_scene();
  const std::unique_ptr<Simulator> sim = make_body(scene);
  KinodynamicProblem problem = free_problem(PlannerKind::kKinodynamicRrt, 1);
  problem.settings.max_propagations = 20;
  problem.goal.goal = {1.4, 0.9, 0.9};
  problem.goal.tolerance = 0.01;
  const KinodynamicPlan plan = plan_kinodynamic(problem, *sim);
  EXPECT_EQ(plan.end, KinodynamicEnd::kBudget);
  EXPECT_EQ(plan.propagations, 20);  // checked inside an extension too, not only between them
  EXPECT_GT(plan.goal_distance, 0.01);
}

TEST(KinodynamicTest, InterruptEndsPlanning) {
  const Scene scene = free_scene();
  const std::unique_ptr<Simulator> sim = make_body(scene);
  std::atomic<int> flag{2};
  PlanningStop stop;
  stop.interrupt = &flag;
  const KinodynamicPlan plan = plan_kinodynamic(free_problem(PlannerKind::kSst, 1), *sim, stop);
  EXPECT_EQ(plan.end, KinodynamicEnd::kInterrupted);
  EXPECT_EQ(plan.propagations, 0);
}

// A start faster than kinodynamic.max_speed is still a start (OMPL drops a start outside its
// state bounds; the bounds widen to hold it).
TEST(KinodynamicTest, AFastStartIsPlannedFrom) {
  Scene scene = free_scene();
  scene.body.velocity = {3.0, 0, 0};  // above max_speed (2 m/s)
  const std::unique_ptr<Simulator> sim = make_body(scene);
  KinodynamicProblem problem = free_problem(PlannerKind::kKinodynamicRrt, 1);
  problem.settings.max_propagations = 50;
  const KinodynamicPlan plan = plan_kinodynamic(problem, *sim);
  EXPECT_GT(plan.propagations, 0);
  EXPECT_GT(plan.tree_states, 1U);
}

// A strain limit the body breaks under any push: nothing valid is ever propagated.
TEST(KinodynamicTest, MaterialLimitsInvalidateMotions) {
  const Scene scene = free_scene();
  const std::unique_ptr<Simulator> sim = make_body(scene);
  KinodynamicProblem problem = free_problem(PlannerKind::kKinodynamicRrt, 3);
  problem.limits.min_volume_ratio = 0.999999;  // the body's rest volume drifts more than this
  problem.limits.max_spring_strain = 1e-9;
  problem.settings.max_propagations = 200;
  const KinodynamicPlan plan = plan_kinodynamic(problem, *sim);
  EXPECT_FALSE(plan.solved());
  EXPECT_EQ(plan.invalid_propagations, plan.propagations);
  EXPECT_TRUE(plan.controls.empty());
}

TEST(KinodynamicTest, ControlForcesAddUp) {
  BodySettings body;
  const SoftBodyModel model = build_soft_body_model(make_icosphere(2, 0.3), body);
  std::vector<Vec3> f(model.node_count());
  BodyControl control;
  control.force = {1, 2, 3};
  control.squeeze = 2.0;
  control.torque = {0, 0, 0.5};
  add_control_forces(model, model.rest_positions, control, f);
  Vec3 total;
  for (const Vec3& v : f) total += v;
  EXPECT_LT(norm(total - control.force), 1e-12);  // squeeze and torque add no net force
  KinodynamicSettings s;
  s.step_duration = 0.05;
  EXPECT_EQ(sim_steps_per_step(s, 0.01), 5);
  EXPECT_EQ(sim_steps_per_step(s, 0.2), 1);
}

}  // namespace
}  // namespace softplan
