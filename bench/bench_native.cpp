// Native backend step speed (target: ≥ 30 M vertex-steps/s for the semi-implicit step of a
// 10 242-vertex icosphere, no contact, one thread; linear in vertex count).
//   build/bin/bench_native --benchmark_filter=NativeStep
// items_per_second is vertex-steps per second; the stage counters are the share of step time.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/native/native_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

struct Setup {
  std::unique_ptr<Simulator> sim;
  double dt = 0.0;
};

// Icosphere R = 1 m, M = 1 kg, k = 1000 N/m, c = 0.05, nRT = 10 J (the reference body of
// docs/simulator.md, "Reference derivations and figures"), no obstacles, no gravity; dt a third
// of the explicit stability limit ≈ 0.8 √(m/k).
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

// Steps only: the figure the target is about.
void run_steps(benchmark::State& state, Setup& s) {
  for (auto _ : state) {
    if (!s.sim->step(s.dt).ok()) {
      state.SkipWithError(s.sim->status().message.c_str());
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(s.sim->model().node_count()));
  state.counters["vertices"] = static_cast<double>(s.sim->model().node_count());
}

// Steps and reads last_stats() after each one (which evaluates the max strain), adding up the
// stage times: the counters "%stage" are each stage's share of the step.
void run_steps_with_stats(benchmark::State& state, Setup& s) {
  const std::size_t n = s.sim->model().node_count();
  std::vector<double> stage_seconds(s.sim->last_stats().stages.size(), 0.0);
  double strain_sum = 0.0;
  for (auto _ : state) {
    if (!s.sim->step(s.dt).ok()) {
      state.SkipWithError(s.sim->status().message.c_str());
      break;
    }
    const StepStats& stats = s.sim->last_stats();
    strain_sum += stats.max_spring_strain;
    for (std::size_t k = 0; k < stats.stages.size(); ++k) {
      stage_seconds[k] += stats.stages[k].seconds;
    }
  }
  benchmark::DoNotOptimize(strain_sum);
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

void BM_NativeStepSemiImplicitWithStats(benchmark::State& state) {
  Setup s = make_setup(static_cast<int>(state.range(0)), Integrator::kSemiImplicitEuler);
  run_steps_with_stats(state, s);
}
BENCHMARK(BM_NativeStepSemiImplicitWithStats)
    ->Arg(3)
    ->Arg(5)
    ->Arg(7)
    ->Unit(benchmark::kMicrosecond);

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

// Resting on a box floor (the analytic box plus its 12 triangles for sweeps and edge contacts):
// the contact case every real scene has. Settled for 200 steps before timing.
void BM_NativeStepOnBox(benchmark::State& state) {
  Obstacle floor;
  floor.kind = ObstacleKind::kBox;
  floor.center = {0, -1.5, 0};
  floor.half_extents = {4.5, 0.5, 4.5};
  Setup s = make_setup(static_cast<int>(state.range(0)), Integrator::kSemiImplicitEuler, {floor},
                       {0.0, -9.81, 0.0});
  for (int i = 0; i < 200; ++i) (void)s.sim->step(s.dt);
  run_steps(state, s);
}
BENCHMARK(BM_NativeStepOnBox)->Arg(3)->Arg(5)->Unit(benchmark::kMicrosecond);

// The yardstick: a bare loop over flat arrays with only clear, springs, exact volume, thirds-rule
// pressure and a semi-implicit update in place (no stages, stats, guard or contacts), the kind of
// loop the 33 M vertex-steps/s figure was measured with. Run beside the native step so that
// the ratio of the two comes from the same run on the same (shared, noisy) machine.
void BM_ReferenceLoop(benchmark::State& state) {
  Scene scene;
  scene.body.mass = 1.0;
  scene.body.stiffness = 1000.0;
  scene.body.damping = 0.05;
  scene.body.gas_amount = 10.0;
  const SoftBodyModel model =
      build_soft_body_model(make_icosphere(static_cast<int>(state.range(0)), 1.0), scene.body);
  const std::size_t n = model.node_count();
  std::vector<Vec3> x = model.rest_positions;
  std::vector<Vec3> v(n);
  std::vector<Vec3> f(n);
  const double dt = 0.27 * std::sqrt(model.masses.front() / scene.body.stiffness);
  for (auto _ : state) {
    std::fill(f.begin(), f.end(), Vec3{});
    for (const Spring& s : model.springs) {
      const Vec3 d = x[s.i] - x[s.j];
      const double length = std::sqrt(dot(d, d));
      const Vec3 u = d / length;
      const Vec3 force =
          u * (s.stiffness * (length - s.rest_length) + s.damping * dot(v[s.i] - v[s.j], u));
      f[s.i] -= force;
      f[s.j] += force;
    }
    double six_volume = 0.0;
    for (const Face& face : model.faces)
      six_volume += dot(x[face[0]], cross(x[face[1]], x[face[2]]));
    const double third = (model.gas_amount / (six_volume / 6.0)) / 6.0;
    for (const Face& face : model.faces) {
      const Vec3 share = cross(x[face[1]] - x[face[0]], x[face[2]] - x[face[0]]) * third;
      f[face[0]] += share;
      f[face[1]] += share;
      f[face[2]] += share;
    }
    for (std::size_t i = 0; i < n; ++i) {
      v[i] += f[i] * (dt * model.inverse_masses[i]);
      x[i] += v[i] * dt;
    }
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["vertices"] = static_cast<double>(n);
}
BENCHMARK(BM_ReferenceLoop)->DenseRange(3, 7)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace softplan
