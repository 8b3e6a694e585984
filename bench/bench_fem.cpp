// Native FEM step speed: a ~12 k-element tet_box (1 × 0.5 × 0.5 m, resolution 20: 12 000 tets,
// 2 541 nodes) at E = 1 MPa, ν = 0.3, ρ = 1000 kg/m³, Kelvin–Voigt damping 1 ms, one end pinned,
// sagging under gravity. The semi-implicit step runs at 0.9 of its estimated stable step, the
// implicit one at 10, 25 and 50 times that step.
//   build/bin/bench_fem
// sim_seconds_per_second is simulated seconds per wall second (the target: the implicit
// integrator ≥ 10× the semi-implicit one).

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "geometry/tet_generators.hpp"
#include "geometry/tet_topology.hpp"
#include "sim/native/native_factory.hpp"
#include "sim/native/native_simulator.hpp"
#include "sim/native/stable_step.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

struct Setup {
  std::unique_ptr<Simulator> sim;
  double dt = 0.0;
  double stiffness_ratio = 0.0;  // native::implicit_stiffness_ratio at dt
};

Setup make_setup(ElasticModel elastic, Integrator integrator, double dt_factor,
                 double newton_tolerance = 1e-5,
                 LinearSolverKind solver = LinearSolverKind::kAuto) {
  Scene scene;
  scene.simulation.newton_tolerance = newton_tolerance;
  scene.simulation.linear_solver = solver;
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.simulation.integrator = integrator;
  scene.simulation.drag = 0.0;
  BodySettings body;
  body.material = MaterialSettings{elastic, 1e6, 0.3, 1000.0, 1e-3};
  body.tet_mesh = make_tet_box({1.0, 0.5, 0.5}, 20);
  body.mesh = tet_surface_mesh(body.tet_mesh);
  SoftBodyModel model = build_volumetric_model(body.tet_mesh, body);
  model.pinned.assign(model.node_count(), 0);
  for (std::size_t i = 0; i < model.node_count(); ++i) {
    if (model.rest_positions[i].x < -0.5 + 1e-9) {
      model.pinned[i] = 1;
      model.inverse_masses[i] = 0.0;
    }
  }
  std::vector<Vec3> mode(model.node_count());
  const double stable =
      estimate_stable_step(model, scene.simulation, model.rest_positions, mode, 60)
          .semi_implicit_dt;
  Setup s;
  s.dt = 0.9 * stable * dt_factor;
  s.stiffness_ratio = native::implicit_stiffness_ratio(model, s.dt);
  s.sim = std::move(make_native_simulator(scene, std::move(model))).value();
  return s;
}

void run(benchmark::State& state, ElasticModel elastic, Integrator integrator, double factor,
         double newton_tolerance = 1e-5, LinearSolverKind solver = LinearSolverKind::kAuto) {
  Setup s = make_setup(elastic, integrator, factor, newton_tolerance, solver);
  std::int64_t newton = 0;
  std::int64_t linear = 0;
  for (auto _ : state) {
    if (!s.sim->step(s.dt).ok()) {
      state.SkipWithError(s.sim->status().message.c_str());
      break;
    }
    newton += s.sim->last_stats().newton_iterations;
    linear += s.sim->last_stats().solver_iterations;
  }
  const auto steps = static_cast<double>(state.iterations());
  state.counters["dt_ms"] = s.dt * 1e3;
  state.counters["stiffness_ratio"] = s.stiffness_ratio;
  state.counters["sim_seconds_per_second"] =
      benchmark::Counter(s.dt * steps, benchmark::Counter::kIsRate);
  state.counters["newton_per_step"] = static_cast<double>(newton) / steps;
  state.counters["cg_per_step"] = static_cast<double>(linear) / steps;
}

void BM_FemSemiImplicit(benchmark::State& state) {
  run(state, static_cast<ElasticModel>(state.range(0)), Integrator::kSemiImplicitEuler, 1.0);
}
// Arguments: the model, the dt factor, −log10 of simulation.newton_tolerance (m/s), and the
// linear solver (0 auto, 1 Jacobi CG, 2 incomplete Cholesky CG, 3 Cholesky: LinearSolverKind).
void BM_FemImplicit(benchmark::State& state) {
  run(state, static_cast<ElasticModel>(state.range(0)), Integrator::kImplicitEuler,
      static_cast<double>(state.range(1)), std::pow(10.0, -static_cast<double>(state.range(2))),
      static_cast<LinearSolverKind>(state.range(3)));
}

BENCHMARK(BM_FemSemiImplicit)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FemImplicit)
    ->Args({0, 10, 5, 0})
    ->Args({0, 25, 5, 0})
    ->Args({0, 25, 5, 1})
    ->Args({0, 25, 5, 3})
    ->Args({0, 50, 5, 0})
    ->Args({0, 50, 5, 1})
    ->Args({0, 50, 5, 3})
    ->Args({0, 50, 3, 0})
    ->Args({0, 50, 3, 1})
    ->Args({0, 50, 3, 3})
    ->Args({0, 50, 3, 2})
    ->Args({0, 50, 2, 1})
    ->Args({0, 100, 3, 1})
    ->Args({0, 100, 3, 3})
    ->Args({1, 25, 5, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20);

}  // namespace
}  // namespace softplan
