// The native soft world's speed: the robot (642 nodes) pushed into an anchored soft ball obstacle
// of 642, 2 562 or 10 242 nodes (level 3, 4, 5), against the robot alone in free flight.
//   build/bin/bench_soft_world
// items_per_second is steps per second; "soft_contacts_us" the soft-soft contact stage per step,
// "soft_share" its share of the step's wall time, "soft_contacts" the robot's nodes in contact (the
// last step).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string_view>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/native/native_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

constexpr double kDt = 1e-4;  // s, stable for both bodies at every size below

Scene base_scene() {
  Scene scene;
  scene.world.gravity = {};
  scene.body.mass = 1.0;
  scene.body.stiffness = 1000.0;
  scene.body.damping = 0.05;
  scene.body.gas_amount = 10.0;
  scene.simulation.dt = kDt;
  return scene;
}

// The robot, a 0.1 m ball of 642 nodes, 1 mm from an obstacle ball of radius 0.2 m (level
// `obstacle_level`) anchored on its far side, pushed into it by 5 N; steps until the contact has
// formed before timing.
struct World {
  std::unique_ptr<Simulator> sim;
  std::vector<Vec3> push;
};

World make_world(int obstacle_level) {
  Scene scene = base_scene();
  World w;
  if (obstacle_level > 0) {
    SoftObstacle o;
    o.name = "blob";
    o.body = scene.body;
    o.body.mesh = make_icosphere(obstacle_level, 0.2);
    o.body.position = {0.301, 0.0, 0.0};
    o.anchors = {{{0.4, -1.0, -1.0}, {1.0, 1.0, 1.0}}};
    scene.soft_obstacles.push_back(o);
  }
  TriMesh robot = make_icosphere(3, 0.1);
  SoftBodyModel model = build_soft_body_model(robot, scene.body);
  w.push.assign(model.node_count(), Vec3{5.0 / static_cast<double>(model.node_count()), 0, 0});
  w.sim = std::move(make_native_simulator(scene, std::move(model))).value();
  return w;
}

double stage_seconds(const StepStats& stats, std::string_view name) {
  for (const StageTime& s : stats.stages) {
    if (s.name == name) return s.seconds;
  }
  return 0.0;
}

void run(benchmark::State& state, World& w, int warm_steps) {
  for (int s = 0; s < warm_steps; ++s) {
    w.sim->set_external_forces(w.push);
    w.sim->step(kDt);
  }
  double soft = 0.0;
  const auto started = std::chrono::steady_clock::now();
  for (auto _ : state) {
    w.sim->set_external_forces(w.push);
    if (!w.sim->step(kDt).ok()) {
      state.SkipWithError(w.sim->status().message.c_str());
      break;
    }
    soft += stage_seconds(w.sim->last_stats(), "soft_contacts");
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  state.SetItemsProcessed(state.iterations());
  // The stage's share of the wall time: on a loaded machine times the CPU time per step, it
  // estimates the stage's CPU time better than its wall time does.
  state.counters["soft_share"] = wall > 0.0 ? soft / wall : 0.0;
  state.counters["soft_contacts_us"] =
      1e6 * soft / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["soft_contacts"] = w.sim->last_stats().soft_contact_count;
}

void BM_SoftWorldPush(benchmark::State& state) {
  World w = make_world(static_cast<int>(state.range(0)));
  run(state, w, 1000);
}
BENCHMARK(BM_SoftWorldPush)->Arg(3)->Arg(4)->Arg(5)->Unit(benchmark::kMicrosecond);

void BM_RobotAloneFreeFlight(benchmark::State& state) {
  World w = make_world(0);
  run(state, w, 0);
}
BENCHMARK(BM_RobotAloneFreeFlight)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace softplan
