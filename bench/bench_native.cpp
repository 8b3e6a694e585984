// Native backend step speed (issue 3: ≥ 30 M vertex-steps/s for the semi-implicit step of a
// 10 242-vertex icosphere, no contact, one thread; linear in vertex count).
//   build/bin/bench_native --benchmark_filter=NativeStep
// items_per_second is vertex-steps per second; the stage counters are the share of step time.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "sim/native/native_factory.hpp"
#include "softplan/geometry/generators.hpp"
#include "softplan/sim/simulator.hpp"
#include "softplan/sim/soft_body_model.hpp"

namespace softplan {
namespace {

struct Setup {
  std::unique_ptr<Simulator> sim;
  double dt = 0.0;
};

// Icosphere R = 1 m, M = 1 kg, k = 1000 N/m, c = 0.05, nRT = 10 J (physics.md's reference
// body), no obstacles, no gravity; dt a third of the explicit stability limit ≈ 0.8 √(m/k).
Setup make_setup(int level, Integrator integrator, std::vector<Obstacle> obstacles = {},
                 Vec3 gravity = {}) {
  Scene scene;
  scene.world.gravity = gravity;
  scene.obstacles = std::move(obstacles);
  scene.simulation.integrator = integrator;
  scene.body.mass = 1.0;
  scene.body.stiffness = 1000.0;
  scene.body.damping = 0.05;
  scene.body.gas_amount = 10.0;
  const TriMesh mesh = make_icosphere(level, 1.0);
  SoftBodyModel model = build_soft_body_model(mesh, scene.body);
  const double node_mass = model.masses.front();
  Setup s;
  s.dt = 0.27 * std::sqrt(node_mass / scene.body.stiffness);
  s.sim = std::move(make_native_simulator(scene, std::move(model))).value();
  return s;
}

void run_steps(benchmark::State& state, Setup& s) {
  const std::size_t n = s.sim->model().node_count();
  std::vector<double> stage_seconds(s.sim->last_stats().stages.size(), 0.0);
  for (auto _ : state) {
    if (!s.sim->step(s.dt).ok()) {
      state.SkipWithError(s.sim->status().message.c_str());
      break;
    }
    const auto& stages = s.sim->last_stats().stages;
    for (std::size_t k = 0; k < stages.size(); ++k) stage_seconds[k] += stages[k].seconds;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["vertices"] = static_cast<double>(n);
  double total = 0.0;
  for (const double t : stage_seconds) total += t;
  const auto& stages = s.sim->last_stats().stages;
  for (std::size_t k = 0; k < stages.size() && total > 0.0; ++k) {
    state.counters[std::string("%") + std::string(stages[k].name)] =
        100.0 * stage_seconds[k] / total;
  }
}

void BM_NativeStepSemiImplicit(benchmark::State& state) {
  Setup s = make_setup(static_cast<int>(state.range(0)), Integrator::kSemiImplicitEuler);
  run_steps(state, s);
}
// 642, 2 562, 10 242, 40 962, 163 842 vertices.
BENCHMARK(BM_NativeStepSemiImplicit)->DenseRange(3, 7)->Unit(benchmark::kMicrosecond);

void BM_NativeStepRk4(benchmark::State& state) {
  Setup s = make_setup(static_cast<int>(state.range(0)), Integrator::kRk4);
  run_steps(state, s);
}
BENCHMARK(BM_NativeStepRk4)->Arg(5)->Unit(benchmark::kMicrosecond);

void BM_NativeStepImplicit(benchmark::State& state) {
  Setup s = make_setup(static_cast<int>(state.range(0)), Integrator::kImplicitEuler);
  run_steps(state, s);
}
BENCHMARK(BM_NativeStepImplicit)->Arg(5)->Unit(benchmark::kMicrosecond);

// With contacts: the ball resting on a floor plane (vertex contacts, sweeps).
void BM_NativeStepOnPlane(benchmark::State& state) {
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.offset = -1.0;
  Setup s = make_setup(static_cast<int>(state.range(0)), Integrator::kSemiImplicitEuler, {floor},
                       {0.0, -9.81, 0.0});
  run_steps(state, s);
}
BENCHMARK(BM_NativeStepOnPlane)->Arg(3)->Arg(5)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace softplan
