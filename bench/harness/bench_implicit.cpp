#include "harness/bench_implicit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "geometry/generators.hpp"
#include "harness/bench_suite.hpp"
#include "scene/scene_enums.hpp"
#include "sim/material_monitor.hpp"
#include "sim/native/stable_step.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::bench {
namespace {

using Clock = std::chrono::steady_clock;

// A ball of R = 0.5 m, 1 kg, the given subdivision level and stiffness, weightless and free
// (`floor` false) or dropped 2 mm onto a box floor under gravity.
Scene ball_scene(int level, double stiffness, double gas, bool floor) {
  Scene s;
  s.name = "bench_implicit";
  s.world.bounds = {{-5, -5, -5}, {5, 5, 5}};
  s.body.mesh = make_icosphere(level, 0.5);
  s.body.mass = 1.0;
  s.body.stiffness = stiffness;
  s.body.damping = 0.05;
  s.body.gas_amount = gas;
  if (!floor) {
    s.world.gravity = {0, 0, 0};
    return s;
  }
  s.obstacles.push_back(bench_box_floor());
  s.body.position = {0, 0.5 + 0.002, 0};
  return s;
}

struct Rate {
  double sim_per_wall = 0.0;  // simulated s per wall s
  double linear_per_step = 0.0;
  double newton_per_step = 0.0;
  int retried = 0;
  bool stable = true;
  std::string error;
};

// Steps `scene` at dt for at least `budget` s of wall time and `min_steps` steps (after
// `warmup` steps, not timed).
Rate measure(const std::string& backend, const Scene& scene, double dt, double budget,
             int min_steps, int warmup) {
  Rate r;
  Result<std::unique_ptr<Simulator>> made = make_scene_simulator(backend, scene);
  if (!made) {
    r.error = made.diagnostics().front().to_string();
    r.stable = false;
    return r;
  }
  Simulator& sim = *made.value();
  for (int i = 0; i < warmup && sim.status().ok(); ++i) sim.step(dt);
  int steps = 0;
  double linear = 0.0;
  double newton = 0.0;
  const Clock::time_point start = Clock::now();
  double elapsed = 0.0;
  while (steps < min_steps || elapsed < budget) {
    if (!sim.step(dt).ok()) {
      r.stable = false;
      r.error = sim.status().message;
      break;
    }
    ++steps;
    linear += sim.last_stats().solver_iterations;
    newton += sim.last_stats().newton_iterations;
    r.retried += sim.last_stats().retries > 0 ? 1 : 0;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  if (steps > 0 && elapsed > 0.0) {
    r.sim_per_wall = steps * dt / elapsed;
    r.linear_per_step = linear / steps;
    r.newton_per_step = newton / steps;
  }
  return r;
}

Scene with_solver(Scene scene, Integrator integrator, LinearSolverKind solver) {
  scene.simulation.integrator = integrator;
  scene.simulation.linear_solver = solver;
  return scene;
}

std::string solver_name(LinearSolverKind kind) { return std::string(kLinearSolvers.name(kind)); }

// k = 1000 N/m, 642 nodes: each integrator at 0.9 × its own largest stable step (the bisected
// figures of the stable_dt section: semi-implicit 9.8e-4 s on this body, taken from the model's
// estimate here so that the section stands alone) and backward Euler at 0.045 s (the figure the
// issue measured), weightless and settled, and dropped on a floor.
void soft_ball(bool quick, double budget, const std::function<void(BenchRow)>& add) {
  struct Case {
    bool floor;
    double warmup_seconds;  // simulated before the timing starts
    const char* name;
  };
  for (const Case c : {Case{false, 5.0, "free at rest"}, Case{false, 1.0, "free settled"},
                       Case{false, 0.0, "free from rest"}, Case{true, 0.0, "dropped on floor"},
                       Case{true, 3.0, "resting on floor"}}) {
    const Scene base = ball_scene(3, 1000.0, 10.0, c.floor);
    const std::string where = c.name;
    Result<SoftBodyModel> model = build_soft_body_model(base);
    if (!model) continue;
    std::vector<Vec3> mode(model->node_count());
    const StableStepEstimate e =
        estimate_stable_step(model.value(), base.simulation, model->rest_positions, mode, 60);
    const double semi_dt = 0.9 * e.semi_implicit_dt;
    const Rate semi = measure(
        "native", with_solver(base, Integrator::kSemiImplicitEuler, LinearSolverKind::kAuto),
        semi_dt, budget, 20, static_cast<int>(std::lround(c.warmup_seconds / semi_dt)));
    add({"implicit", "native", "semi_implicit " + where + ", k 1e3", 642, semi.sim_per_wall,
         "sim s / wall s", "dt " + std::to_string(semi_dt)});
    const double implicit_dt = 0.045;
    for (const LinearSolverKind solver :
         {LinearSolverKind::kAuto, LinearSolverKind::kJacobi, LinearSolverKind::kIncompleteCholesky,
          LinearSolverKind::kCholesky}) {
      if (quick && solver != LinearSolverKind::kAuto) continue;
      const Rate r =
          measure("native", with_solver(base, Integrator::kImplicitEuler, solver), implicit_dt,
                  budget, 10, static_cast<int>(std::lround(c.warmup_seconds / implicit_dt)));
      const std::string config = "implicit " + solver_name(solver) + " " + where + ", k 1e3";
      add({"implicit", "native", config, 642, r.sim_per_wall, "sim s / wall s",
           r.stable ? "newton/step " + std::to_string(r.newton_per_step) + ", cg/step " +
                          std::to_string(r.linear_per_step)
                    : "went unstable: " + r.error});
      if (solver == LinearSolverKind::kAuto && semi.sim_per_wall > 0.0) {
        add({"implicit", "native", "implicit/semi_implicit " + where + ", k 1e3", 642,
             r.sim_per_wall / semi.sim_per_wall, "x",
             "over a wall budget; the target rows time a simulated span"});
      }
    }
  }
}

// k = 1e5 N/m, 10 242 nodes (2 562 with --quick): backward Euler at dt = 1e-2 s against Bullet at
// its default 1/600 s with the same requested stiffness (it caps the link stiffness; the
// note says by how much).
void stiff_ball(bool quick, double budget, const std::function<void(BenchRow)>& add) {
  const int level = quick ? 4 : 5;
  const Scene base = ball_scene(level, 1e5, 10.0, false);
  const double nodes = static_cast<double>(base.body.mesh.vertices.size());
  const Rate bullet = measure("bullet", base, 1.0 / 600.0, budget, 5, 20);
  std::string cap;
  if (Result<std::unique_ptr<Simulator>> made = make_scene_simulator("bullet", base)) {
    for (const Diagnostic& d : made.diagnostics()) {
      if (d.message.find("stiff") != std::string::npos) cap = d.message;
    }
  }
  add({"implicit", "bullet", "bullet k 1e5, dt 1/600", nodes, bullet.sim_per_wall, "sim s / wall s",
       cap.empty() ? "no stiffness cap reported" : cap});
  for (const LinearSolverKind solver :
       {LinearSolverKind::kAuto, LinearSolverKind::kJacobi, LinearSolverKind::kCholesky}) {
    if (quick && solver != LinearSolverKind::kAuto) continue;
    const Rate r = measure("native", with_solver(base, Integrator::kImplicitEuler, solver), 1e-2,
                           budget, 5, 20);
    add({"implicit", "native", "implicit " + solver_name(solver) + " k 1e5, dt 1e-2", nodes,
         r.sim_per_wall, "sim s / wall s",
         r.stable ? "newton/step " + std::to_string(r.newton_per_step) + ", cg/step " +
                        std::to_string(r.linear_per_step)
                  : "went unstable: " + r.error});
    if (solver != LinearSolverKind::kJacobi && bullet.sim_per_wall > 0.0) {
      add({"implicit", "both", "implicit " + solver_name(solver) + "/bullet k 1e5", nodes,
           r.sim_per_wall / bullet.sim_per_wall, "x", "target >= 10"});
    }
  }
}

// k = 1e6 N/m, nRT = 1e4 J, 642 nodes dropped on a floor, 200 steps of 1e-2 s: the largest
// deviation of V/V0 from the uniform-scaling equilibrium s³ (docs/simulator.md), unconverged
// (retried) steps, iterations.
void rigid_ball(const std::function<void(BenchRow)>& add) {
  Scene scene = with_solver(ball_scene(3, 1e6, 1e4, true), Integrator::kImplicitEuler,
                            LinearSolverKind::kAuto);
  Result<std::unique_ptr<Simulator>> made = make_scene_simulator("native", scene);
  if (!made) return;
  Simulator& sim = *made.value();
  const SoftBodyModel& model = sim.model();
  double sum_l0_squared = 0.0;
  for (const Spring& s : model.springs) sum_l0_squared += s.rest_length * s.rest_length;
  // s(s − 1) = 3nRT / (k ΣL0²).
  const double q = 3.0 * model.gas_amount / (scene.body.stiffness * sum_l0_squared);
  const double s = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * q));
  const double expected = s * s * s;
  double worst = 0.0;
  int retried = 0;
  int unstable = 0;
  double newton = 0.0;
  double linear = 0.0;
  const int steps = 200;
  int taken = 0;
  for (; taken < steps; ++taken) {
    if (!sim.step(1e-2).ok()) {
      unstable = 1;
      break;
    }
    const double ratio = measure_material(model, sim.positions()).volume_ratio;
    worst = std::max(worst, std::abs(ratio / expected - 1.0));
    retried += sim.last_stats().retries > 0 ? 1 : 0;
    newton += sim.last_stats().newton_iterations;
    linear += sim.last_stats().solver_iterations;
  }
  const double per = taken > 0 ? 1.0 / taken : 0.0;
  add({"implicit", "native", "k 1e6 dt 1e-2: max |V/V_eq - 1|", 642, worst, "",
       "target <= 0.005; V_eq/V0 " + std::to_string(expected) +
           (unstable ? ", went unstable: " + sim.status().message : "")});
  add({"implicit", "native", "k 1e6 dt 1e-2: retried steps", 642, static_cast<double>(retried),
       "of 200", "target 0 (an unconverged solve is retried)"});
  add({"implicit", "native", "k 1e6 dt 1e-2: newton/step", 642, newton * per, "", ""});
  add({"implicit", "native", "k 1e6 dt 1e-2: cg/step", 642, linear * per, "", ""});
}

// Steps `scene` at dt: `warmup` steps untimed, then `steps` steps timed (a fixed simulated span,
// not a wall budget, so that a landing's transient or a start's factorisation is all counted).
Rate measure_span(const Scene& scene, double dt, int warmup, int steps) {
  Rate r;
  Result<std::unique_ptr<Simulator>> made = make_scene_simulator("native", scene);
  if (!made) {
    r.error = made.diagnostics().front().to_string();
    r.stable = false;
    return r;
  }
  Simulator& sim = *made.value();
  for (int i = 0; i < warmup && sim.status().ok(); ++i) sim.step(dt);
  double linear = 0.0;
  double newton = 0.0;
  int taken = 0;
  const Clock::time_point start = Clock::now();
  for (; taken < steps; ++taken) {
    if (!sim.step(dt).ok()) {
      r.stable = false;
      r.error = sim.status().message;
      break;
    }
    linear += sim.last_stats().solver_iterations;
    newton += sim.last_stats().newton_iterations;
    r.retried += sim.last_stats().retries > 0 ? 1 : 0;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  if (taken > 0 && elapsed > 0.0) {
    r.sim_per_wall = taken * dt / elapsed;
    r.linear_per_step = linear / taken;
    r.newton_per_step = newton / taken;
  }
  return r;
}

// The speed targets at 642 nodes, k 1e3: implicit (auto, dt 0.045 s) over semi-implicit (0.9 of
// its estimated stable step), simulated s per wall s, each over the same simulated span: a free
// body from rest over 20 s (semi-implicit timed over its first 2 s with --quick: its step costs
// the same throughout), a body resting on the box floor (after 3 s), and the landing (timed from
// the drop, 2 mm above the floor, over 2 s: the transient lasts ~1.5 s at this dt).
void speed_targets(bool quick, const std::function<void(BenchRow)>& add) {
  struct Case {
    const char* name;
    bool floor;
    double warmup;  // s, simulated before the timing starts
    double span;    // s, simulated while timed
    double semi_span;
    double target;  // implicit / semi-implicit
  };
  const double implicit_dt = 0.045;
  for (const Case c :
       {Case{"free from rest over 20 s", false, 0.0, 20.0, quick ? 2.0 : 20.0, 5.0},
        Case{"resting on floor", true, 3.0, quick ? 2.0 : 5.0, quick ? 2.0 : 5.0, 3.0},
        Case{"through a landing", true, 0.0, 2.0, 2.0, 1.0}}) {
    const Scene base = ball_scene(3, 1000.0, 10.0, c.floor);
    Result<SoftBodyModel> model = build_soft_body_model(base);
    if (!model) continue;
    std::vector<Vec3> mode(model->node_count());
    const double semi_dt =
        0.9 * estimate_stable_step(model.value(), base.simulation, model->rest_positions, mode, 60)
                  .semi_implicit_dt;
    const auto steps_of = [](double seconds, double dt) {
      return static_cast<int>(std::lround(seconds / dt));
    };
    const Rate semi =
        measure_span(with_solver(base, Integrator::kSemiImplicitEuler, LinearSolverKind::kAuto),
                     semi_dt, steps_of(c.warmup, semi_dt), steps_of(c.semi_span, semi_dt));
    const Rate implicit =
        measure_span(with_solver(base, Integrator::kImplicitEuler, LinearSolverKind::kAuto),
                     implicit_dt, steps_of(c.warmup, implicit_dt), steps_of(c.span, implicit_dt));
    const double ratio = semi.sim_per_wall > 0.0 ? implicit.sim_per_wall / semi.sim_per_wall : 0.0;
    char note[200];
    std::snprintf(note, sizeof note,
                  "semi %.3g, implicit %.3g sim s / wall s; newton/step %.2f, cg/step %.1f, "
                  "retried steps %d%s",
                  semi.sim_per_wall, implicit.sim_per_wall, implicit.newton_per_step,
                  implicit.linear_per_step, implicit.retried, implicit.stable ? "" : ", unstable");
    char target[80];
    std::snprintf(target, sizeof target, ">= %.0fx semi-implicit", c.target);
    add(with_target(
        {"implicit", "native", std::string("implicit/semi_implicit ") + c.name + ", k 1e3, target",
         642, ratio, "x", note},
        target, implicit.stable && ratio >= c.target));
  }
}

// The implicit step at 2 threads over 1 (k 1e5, dt 1e-2, Jacobi-PCG: the CG kernels and the
// spring blocks of the Hessian run on the pool), 10 242 nodes (2 562 with --quick; the target is
// stated for 10 242). Both runs end bit-identical (tests/sim/native_implicit_test.cpp).
void thread_target(bool quick, const std::function<void(BenchRow)>& add) {
  const int level = quick ? 4 : 5;
  // Jacobi forced: `auto` picks it at 10 242 nodes, the kept Cholesky factor (whose triangular
  // solves are serial) at 2 562.
  Scene base = with_solver(ball_scene(level, 1e5, 10.0, false), Integrator::kImplicitEuler,
                           LinearSolverKind::kJacobi);
  const double nodes = static_cast<double>(base.body.mesh.vertices.size());
  const int steps = quick ? 6 : 12;
  base.simulation.threads = 1;
  const Rate one = measure_span(base, 1e-2, 2, steps);
  base.simulation.threads = 2;
  const Rate two = measure_span(base, 1e-2, 2, steps);
  const double ratio = one.sim_per_wall > 0.0 ? two.sim_per_wall / one.sim_per_wall : 0.0;
  add(with_target(
      {"implicit", "native", "implicit 2 threads / 1, k 1e5, dt 1e-2, target", nodes, ratio, "x",
       "1 thread " + std::to_string(one.sim_per_wall) + ", 2 threads " +
           std::to_string(two.sim_per_wall) + " sim s / wall s; cg/step " +
           std::to_string(two.linear_per_step)},
      ">= 1.6x at 10242 nodes", one.stable && two.stable && ratio >= 1.6));
}

}  // namespace

void bench_implicit(bool quick, double budget, const std::function<void(BenchRow)>& add) {
  std::printf("implicit Euler (Newton on Eigen) against the explicit integrators and Bullet\n");
  speed_targets(quick, add);
  thread_target(quick, add);
  soft_ball(quick, budget, add);
  stiff_ball(quick, budget, add);
  rigid_ball(add);
}

}  // namespace softplan::bench
