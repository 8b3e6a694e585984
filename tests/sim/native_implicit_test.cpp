// The implicit integrator's parts and its promises (docs/simulator.md, "Integrators"): the block
// pattern, the three linear solvers against a dense solve, Newton's fixed point being backward
// Euler's, the preconditioners agreeing, an unconverged solve retried and then reported, and the
// contact planes keeping a dropped ball out of the floor.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "sim/native/block_hessian.hpp"
#include "sim/native/force_kernels.hpp"
#include "sim/native/linear_solver.hpp"
#include "sim_test_support.hpp"

namespace softplan::test {
namespace {

using native::Block3;
using native::BlockHessian;
using native::LinearSolver;
using native::Preconditioner;

Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& m) { return Eigen::MatrixXd(m); }

// Every block the pattern promises is where add_coupling / add_off_diagonal / pin write it.
TEST(BlockHessianTest, BlocksLandWhereTheyBelong) {
  const Scene scene = empty_scene();
  const SoftBodyModel model = icosphere_model(scene, 0, 1.0);  // 12 nodes, 30 springs
  BlockHessian h(model);
  const auto n = static_cast<Eigen::Index>(3 * model.node_count());
  ASSERT_EQ(h.matrix().rows(), n);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(n, n);
  Block3 k;
  k << 2, 1, 0, 1, 3, 1, 0, 1, 4;
  const Spring& s = model.springs[5];
  h.add_coupling(h.spring_pair(5), k);
  expected.block<3, 3>(3 * s.i, 3 * s.i) += k;
  expected.block<3, 3>(3 * s.j, 3 * s.j) += k;
  expected.block<3, 3>(3 * s.i, 3 * s.j) -= k;
  expected.block<3, 3>(3 * s.j, 3 * s.i) -= k;
  Block3 b;
  b << 0, -1, 2, 1, 0, -3, -2, 3, 0;  // not symmetric: the transpose goes to the mirror block
  const Face& f = model.faces[3];
  const BlockHessian::FacePair& pair = h.face_pairs(3)[0];  // corners (f[0], f[1])
  h.add_off_diagonal(pair.pair, pair.forward, b);
  expected.block<3, 3>(3 * f[0], 3 * f[1]) += b;
  expected.block<3, 3>(3 * f[1], 3 * f[0]) += b.transpose();
  h.add_diagonal(7, Block3::Identity() * 5.0);
  expected.block<3, 3>(21, 21) += Block3::Identity() * 5.0;
  EXPECT_LT((dense(h.matrix()) - expected).cwiseAbs().maxCoeff(), 1e-15);
  // Pinning a node leaves only its diagonal in its rows and columns.
  h.pin(s.i, 9.0);
  expected.middleRows(3 * s.i, 3).setZero();
  expected.middleCols(3 * s.i, 3).setZero();
  expected.block<3, 3>(3 * s.i, 3 * s.i) = Block3::Identity() * 9.0;
  EXPECT_LT((dense(h.matrix()) - expected).cwiseAbs().maxCoeff(), 1e-15);
  h.set_zero();
  EXPECT_EQ(dense(h.matrix()).cwiseAbs().maxCoeff(), 0.0);
}

// (A + σuuᵀ)x = b on a spring-network matrix: every preconditioner reaches the dense solution,
// and a kept Cholesky factor solves the next, slightly different matrix too.
TEST(LinearSolverTest, EveryPreconditionerMatchesADenseSolve) {
  const Scene scene = empty_scene();
  const SoftBodyModel model = icosphere_model(scene, 1, 1.0);  // 42 nodes
  BlockHessian h(model);
  const auto build = [&](double stiffness) {
    h.set_zero();
    for (std::size_t i = 0; i < model.node_count(); ++i)
      h.add_diagonal(static_cast<std::int32_t>(i), Block3::Identity() * model.masses[i]);
    for (std::size_t s = 0; s < model.springs.size(); ++s) {
      const Vec3 d =
          model.rest_positions[model.springs[s].i] - model.rest_positions[model.springs[s].j];
      const Eigen::Vector3d u = Eigen::Vector3d(d.x, d.y, d.z).normalized();
      h.add_coupling(h.spring_pair(s), (u * u.transpose()) * stiffness);
    }
  };
  const Eigen::Index n = h.matrix().rows();
  UnitNoise noise(7);
  Eigen::VectorXd u(n);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    u[i] = noise();
    b[i] = noise();
  }
  const double sigma = 0.3;
  for (const Preconditioner p :
       {Preconditioner::kJacobi, Preconditioner::kIncompleteCholesky, Preconditioner::kCholesky}) {
    LinearSolver solver(p, h.matrix());
    for (const double stiffness : {2.0, 2.2}) {  // the second reuses a Cholesky factor
      build(stiffness);
      const Eigen::MatrixXd a = dense(h.matrix()) + sigma * u * u.transpose();
      const Eigen::VectorXd exact = a.ldlt().solve(b);
      Eigen::VectorXd x;
      const native::LinearSolveStats stats = solver.solve(h.matrix(), sigma, u, b, 1e-10, 2000, x);
      EXPECT_TRUE(stats.converged) << static_cast<int>(p);
      // The second matrix is solved with the first one's factor as the preconditioner.
      if (p == Preconditioner::kCholesky) {
        EXPECT_EQ(stats.refactored, stiffness == 2.0);
      }
      EXPECT_TRUE(stats.definite);
      EXPECT_LE(stats.residual, 1e-10);
      EXPECT_LT((x - exact).norm() / exact.norm(), 1e-7) << static_cast<int>(p);
    }
  }
}

// An indefinite matrix is reported, not solved.
TEST(LinearSolverTest, AnIndefiniteMatrixIsReported) {
  const Scene scene = empty_scene();
  const SoftBodyModel model = icosphere_model(scene, 0, 1.0);
  BlockHessian h(model);
  for (std::size_t i = 0; i < model.node_count(); ++i)
    h.add_diagonal(static_cast<std::int32_t>(i), Block3::Identity() * (i == 4 ? -1.0 : 1.0));
  Eigen::VectorXd b = Eigen::VectorXd::Ones(h.matrix().rows());
  for (const Preconditioner p : {Preconditioner::kJacobi, Preconditioner::kCholesky}) {
    LinearSolver solver(p, h.matrix());
    Eigen::VectorXd x;
    const native::LinearSolveStats stats =
        solver.solve(h.matrix(), 0.0, Eigen::VectorXd(), b, 1e-10, 100, x);
    EXPECT_FALSE(stats.definite) << static_cast<int>(p);
    EXPECT_FALSE(stats.converged);
  }
}

Scene implicit_scene(LinearSolverKind solver) {
  Scene scene = empty_scene();
  scene.body.damping = 0.0;  // F(x) alone: the fixed point below is checkable exactly
  scene.body.stiffness = 2e4;
  scene.body.gas_amount = 200.0;
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.simulation.integrator = Integrator::kImplicitEuler;
  scene.simulation.linear_solver = solver;
  scene.simulation.newton_tolerance = 1e-9;
  scene.body.velocity = {0.3, 0.0, -0.2};
  return scene;
}

// What Newton converged to is backward Euler's step: M (v1 − v0) = dt F(x1) with x1 = x0 + dt v1,
// to the tolerance, at a dt 8× semi-implicit Euler's limit.
TEST(ImplicitNewton, TheConvergedStepIsBackwardEuler) {
  const Scene scene = implicit_scene(LinearSolverKind::kAuto);
  auto sim = make_native(scene, icosphere_model(scene, 2, 0.5));
  const SoftBodyModel& model = sim->model();
  const double dt = 4e-3;
  std::vector<Vec3> x0;
  std::vector<Vec3> v0;
  std::vector<Vec3> force(model.node_count());
  const std::vector<Vec3> zero(model.node_count());
  const native::SpringArrays springs = native::SpringArrays::from(model.springs);
  for (int step = 0; step < 10; ++step) {
    x0.assign(sim->positions().begin(), sim->positions().end());
    v0.assign(sim->velocities().begin(), sim->velocities().end());
    ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
    const std::span<const Vec3> x1 = sim->positions();
    const std::span<const Vec3> v1 = sim->velocities();
    std::fill(force.begin(), force.end(), Vec3{});
    native::add_gravity_and_drag(model.masses, scene.world.gravity, 0.0, zero, force);
    native::add_spring_forces(springs, x1, zero, force);
    native::add_pressure_forces(model, model.gas_amount / native::exact_volume(x1, model.faces), x1,
                                force);
    double worst = 0.0;
    for (std::size_t i = 0; i < model.node_count(); ++i) {
      ASSERT_LT(norm(x1[i] - (x0[i] + v1[i] * dt)), 1e-12);
      worst = std::max(worst, norm(v1[i] - v0[i] - force[i] * (dt / model.masses[i])));
    }
    // The momentum correction moves every velocity by the same tiny amount: a few tolerances.
    EXPECT_LT(worst, 10 * scene.simulation.newton_tolerance) << "step " << step;
    EXPECT_LE(sim->last_stats().solver_residual, scene.simulation.newton_tolerance);
    if (step == 0) {
      EXPECT_GT(sim->last_stats().newton_iterations, 0);
    }
  }
}

// The three preconditioners solve the same Newton systems: the same trajectory to the tolerance.
TEST(ImplicitNewton, PreconditionersAgree) {
  std::vector<std::vector<Vec3>> ends;
  for (const LinearSolverKind solver :
       {LinearSolverKind::kJacobi, LinearSolverKind::kIncompleteCholesky,
        LinearSolverKind::kCholesky}) {
    const Scene scene = implicit_scene(solver);
    auto sim = make_native(scene, icosphere_model(scene, 2, 0.5));
    for (int step = 0; step < 20; ++step)
      ASSERT_TRUE(sim->step(1e-2).ok()) << sim->status().message;
    ends.emplace_back(sim->positions().begin(), sim->positions().end());
  }
  for (std::size_t k = 1; k < ends.size(); ++k) {
    double worst = 0.0;
    for (std::size_t i = 0; i < ends[0].size(); ++i)
      worst = std::max(worst, norm(ends[k][i] - ends[0][i]));
    EXPECT_LT(worst, 1e-8) << "solver " << k;  // 20 steps of 1e-2 s at a 1e-9 m/s residual
  }
}

// A solve that cannot converge is retried in 2, 4, 8, 16 sub-steps and then reported as a status
// ("solver"), the state rolled back to the start of the step.
TEST(ImplicitNewton, AnUnconvergedSolveIsRetriedThenReported) {
  Scene scene = implicit_scene(LinearSolverKind::kAuto);
  scene.simulation.newton_iterations = 1;
  scene.simulation.newton_tolerance = 1e-14;  // below what one iteration reaches
  auto sim = make_native(scene, icosphere_model(scene, 2, 0.5));
  const std::vector<Vec3> before(sim->positions().begin(), sim->positions().end());
  const SimStatus& status = sim->step(1e-2);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.quantity, "solver");
  EXPECT_NE(status.message.find("did not converge"), std::string::npos) << status.message;
  EXPECT_NE(status.message.find("retried from the step's start in up to 16 sub-steps"),
            std::string::npos)
      << status.message;
  EXPECT_EQ(sim->step_count(), 0);
  for (std::size_t i = 0; i < before.size(); ++i) ASSERT_EQ(sim->positions()[i], before[i]);
  // A reachable tolerance converges in one iteration of the same kind once the step is split.
  scene.simulation.newton_iterations = 2;
  scene.simulation.newton_tolerance = 1e-3;
  auto retried = make_native(scene, icosphere_model(scene, 2, 0.5));
  ASSERT_TRUE(retried->step(0.05).ok()) << retried->status().message;
  std::printf("two Newton iterations a sub-step: %d retries, %d sub-steps\n",
              retried->last_stats().retries, retried->last_stats().substeps);
  EXPECT_GT(retried->last_stats().retries, 0);
  EXPECT_EQ(retried->last_stats().substeps, 1 << retried->last_stats().retries);
}

// Backward Euler at 0.045 s (45× semi-implicit Euler's limit for this body) drops a ball onto a
// box floor: the contact planes keep the solve from driving nodes through it; it comes to rest.
TEST(ImplicitNewton, ADroppedBallRestsOnTheFloorAtALargeStep) {
  Scene scene = empty_scene();
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.simulation.integrator = Integrator::kImplicitEuler;
  Obstacle floor;
  floor.kind = ObstacleKind::kBox;
  floor.name = "floor";
  floor.center = {0, -0.5, 0};
  floor.half_extents = {4.5, 0.5, 4.5};
  scene.obstacles.push_back(floor);
  auto sim = make_native(scene, icosphere_model(scene, 3, 0.5, {0, 0.52, 0}));
  for (int step = 0; step < 60; ++step) ASSERT_TRUE(sim->step(0.045).ok()) << sim->status().message;
  double lowest = 1e9;
  for (const Vec3& p : sim->positions()) lowest = std::min(lowest, p.y);
  EXPECT_GT(lowest, -1e-3);  // never more than 1 mm into the floor
  // Measured 4e-10 J after these 2.7 s (the landing's transient is over by 1.5 s).
  EXPECT_LT(sim->last_stats().kinetic_energy, 1e-6);
  EXPECT_GT(sim->last_stats().volume_ratio, 0.9);
}

Scene floor_scene(int threads) {
  Scene scene = empty_scene();
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.simulation.integrator = Integrator::kImplicitEuler;
  scene.simulation.threads = threads;
  Obstacle floor;
  floor.kind = ObstacleKind::kBox;
  floor.name = "floor";
  floor.center = {0, -0.5, 0};
  floor.half_extents = {4.5, 0.5, 4.5};
  scene.obstacles.push_back(floor);
  return scene;
}

// The body's mechanical energy: kinetic, gravity's (height above the floor), the springs' and
// the gas's (−nRT ln V/V0), J.
double mechanical_energy(const Simulator& sim, const Scene& scene) {
  const SoftBodyModel& model = sim.model();
  double energy = 0.0;
  for (std::size_t i = 0; i < model.node_count(); ++i) {
    const Vec3& v = sim.velocities()[i];
    energy += model.masses[i] * (0.5 * dot(v, v) - dot(scene.world.gravity, sim.positions()[i]));
  }
  std::vector<Spring> springs = model.springs;
  springs.insert(springs.end(), model.bending_springs.begin(), model.bending_springs.end());
  for (const Spring& s : springs) {
    const double stretch = norm(sim.positions()[s.i] - sim.positions()[s.j]) - s.rest_length;
    energy += 0.5 * s.stiffness * stretch * stretch;
  }
  const double volume = native::exact_volume(sim.positions(), model.faces);
  return energy - model.gas_amount * std::log(volume / model.rest_volume);
}

// A body resting on the floor at 0.045 s: no node leaves the contact margin's band above the floor
// (none goes into it, none is held more than the margin above it) and the energy never grows.
TEST(ImplicitNewton, ARestingBodyStaysInTheMarginAndLosesEnergy) {
  const Scene scene = floor_scene(1);
  auto sim = make_native(scene, icosphere_model(scene, 3, 0.5, {0, 0.502, 0}));
  const double dt = 0.045;
  for (int step = 0; step < 40; ++step) ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
  const double margin = scene.simulation.contact_margin;
  double previous = mechanical_energy(*sim, scene);
  const double start = previous;
  for (int step = 0; step < 40; ++step) {
    ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
    double lowest = 1e9;
    for (const Vec3& p : sim->positions()) lowest = std::min(lowest, p.y);
    EXPECT_GE(lowest, 0.0) << "step " << step;            // not into the floor
    EXPECT_LE(lowest, margin + 1e-9) << "step " << step;  // still resting on it
    EXPECT_LE(sim->last_stats().max_penetration, 0.0);
    const double energy = mechanical_energy(*sim, scene);
    // Backward Euler only dissipates; the contact pass's projection moves nodes by < 1e-9 m at
    // rest: 1e-9 J of slack (the energy is ~5 J, its rounding ~1e-15 J).
    EXPECT_LE(energy, previous + 1e-9) << "step " << step;
    previous = energy;
  }
  EXPECT_LE(previous, start);
}

// A body dropped 0.2 m onto the floor at 0.045 s lands (the contact planes in the solve, then the
// contact pass) and comes to rest with every node inside the margin's band above the floor; the
// contact forces are along the floor's normal and the friction opposes sliding, so no momentum
// along the floor's tangent appears: the body starts with none and is symmetric about the normal.
TEST(ImplicitNewton, ALandingComesToRestInTheMarginWithoutTangentialMomentum) {
  const Scene scene = floor_scene(1);
  auto sim = make_native(scene, icosphere_model(scene, 3, 0.5, {0, 0.7, 0}));
  const SoftBodyModel& model = sim->model();
  const double dt = 0.045;
  const double margin = scene.simulation.contact_margin;
  // The scale tangential momentum is measured against: the weight's impulse over the run.
  const int steps = 80;
  const double impulse = model.total_mass * 9.81 * dt * steps;
  double worst_tangential = 0.0;
  for (int step = 0; step < steps; ++step) {
    ASSERT_TRUE(sim->step(dt).ok()) << "step " << step << ": " << sim->status().message;
    Vec3 momentum{};
    for (std::size_t i = 0; i < model.node_count(); ++i)
      momentum += sim->velocities()[i] * model.masses[i];
    worst_tangential = std::max(worst_tangential, std::hypot(momentum.x, momentum.z));
  }
  double lowest = 1e9;
  for (const Vec3& p : sim->positions()) lowest = std::min(lowest, p.y);
  EXPECT_GE(lowest, 0.0);
  EXPECT_LE(lowest, margin + 1e-9);
  EXPECT_LE(sim->last_stats().max_penetration, 0.0);
  EXPECT_LT(sim->last_stats().kinetic_energy, 1e-6);  // at rest after 3.6 s
  // Measured 3e-11 kg·m/s (rounding) against an impulse of 35 kg·m/s.
  EXPECT_LE(worst_tangential, 1e-9 * impulse);
}

// The implicit step on the pool (the Hessian's spring blocks, the CG kernels) is bit-identical at
// 1, 2 and 3 threads: a weightless 2 562-node body inflating and drifting (6 CG blocks, 4 spring
// blocks) with Jacobi-PCG and with the kept Cholesky factor, and a 642-node body landing on the
// floor (2 CG blocks).
TEST(ImplicitNewton, BitIdenticalAtAnyThreadCount) {
  struct Case {
    int level;
    bool floor;
    LinearSolverKind solver;
    double dt;
  };
  for (const Case c : {Case{4, false, LinearSolverKind::kJacobi, 0.02},
                       Case{4, false, LinearSolverKind::kCholesky, 0.02},
                       Case{3, true, LinearSolverKind::kAuto, 0.045}}) {
    std::vector<std::vector<Vec3>> ends;
    for (const int threads : {1, 2, 3}) {
      Scene scene = floor_scene(threads);
      if (!c.floor) {
        scene.obstacles.clear();
        scene.world.gravity = {0.0, 0.0, 0.0};
        scene.body.velocity = {0.3, 0.0, -0.2};
      }
      scene.simulation.linear_solver = c.solver;
      auto sim = make_native(scene, icosphere_model(scene, c.level, 0.5, {0, 0.502, 0}));
      for (int step = 0; step < 4; ++step)
        ASSERT_TRUE(sim->step(c.dt).ok()) << sim->status().message;
      EXPECT_GT(sim->last_stats().solver_iterations, 0);
      if (c.floor) {
        EXPECT_GT(sim->last_stats().contact_count, 0);
      }
      ends.emplace_back(sim->positions().begin(), sim->positions().end());
      ends.emplace_back(sim->velocities().begin(), sim->velocities().end());
    }
    for (std::size_t k = 2; k < ends.size(); ++k) {
      for (std::size_t i = 0; i < ends[k].size(); ++i)
        ASSERT_EQ(ends[k][i], ends[k % 2][i]) << "run " << k / 2 << " node " << i;
    }
  }
}

}  // namespace
}  // namespace softplan::test
