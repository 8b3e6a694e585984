#include "harness/bench_soft.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::bench {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDt = 1e-4;        // s, stable on both backends at every size below
constexpr int kRobotLevel = 3;      // 642 nodes
constexpr int kWarmSteps = 300;     // until the contact has formed
constexpr double kPushForce = 5.0;  // N, total, along +x
// The targets of docs/performance.md, "Soft worlds".
constexpr double kNativeOverBulletTarget = 3.0;

// The robot, a 0.1 m ball, 1 mm from a 0.2 m soft ball of `obstacle_level` (0: none) anchored on
// its far side; no gravity, no rigid obstacles.
Scene push_scene(int obstacle_level) {
  Scene scene;
  scene.name = "bench_soft";
  scene.world.gravity = {};
  scene.body.mesh = make_icosphere(kRobotLevel, 0.1);
  scene.body.mass = 1.0;
  scene.body.stiffness = 1000.0;
  scene.body.damping = 0.05;
  scene.body.gas_amount = 10.0;
  scene.simulation.dt = kDt;
  if (obstacle_level > 0) {
    SoftObstacle o;
    o.name = "blob";
    o.body = scene.body;
    o.body.mesh = make_icosphere(obstacle_level, 0.2);
    o.body.position = {0.301, 0.0, 0.0};
    o.anchors = {{{0.4, -1.0, -1.0}, {1.0, 1.0, 1.0}}};
    scene.soft_obstacles.push_back(o);
  }
  return scene;
}

struct PushTiming {
  double steps_per_second = 0.0;
  double soft_stage_seconds = 0.0;  // per step, native's soft_contacts stage
  std::string error;
};

double stage_seconds(const StepStats& stats, std::string_view name) {
  for (const StageTime& s : stats.stages) {
    if (s.name == name) return s.seconds;
  }
  return 0.0;
}

PushTiming time_push(const std::string& backend, int obstacle_level, double budget) {
  PushTiming t;
  Result<std::unique_ptr<Simulator>> made =
      make_scene_simulator(backend, push_scene(obstacle_level));
  if (!made) {
    t.error = made.diagnostics().front().to_string();
    return t;
  }
  Simulator& sim = *made.value();
  const std::vector<Vec3> push(
      sim.positions().size(), Vec3{kPushForce / static_cast<double>(sim.positions().size()), 0, 0});
  const auto step = [&] {
    sim.set_external_forces(push);
    return sim.step(kDt).ok();
  };
  for (int s = 0; s < kWarmSteps; ++s) {
    if (!step()) {
      t.error = "unstable while the contact formed: " + sim.status().message;
      return t;
    }
  }
  int steps = 0;
  double soft = 0.0;
  const Clock::time_point start = Clock::now();
  double elapsed = 0.0;
  while (steps < 5 || elapsed < budget) {
    if (!step()) {
      t.error = "unstable: " + sim.status().message;
      return t;
    }
    soft += stage_seconds(sim.last_stats(), "soft_contacts");
    ++steps;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  t.steps_per_second = steps / elapsed;
  t.soft_stage_seconds = soft / steps;
  return t;
}

std::string mark(double value, double target) {
  char text[64];
  std::snprintf(text, sizeof text, "target >= %g: %s", target, value >= target ? "met" : "missed");
  return text;
}

}  // namespace

void bench_soft(bool quick, double budget, const std::function<void(BenchRow)>& add) {
  const std::vector<int> levels = quick ? std::vector<int>{3, 4} : std::vector<int>{3, 4, 5};
  std::vector<double> native_rate(levels.size(), 0.0);
  std::vector<double> native_stage(levels.size(), 0.0);
  for (const std::string backend : {"native", "bullet"}) {
    const PushTiming alone = time_push(backend, 0, budget);
    add({"soft", backend, "robot alone", 642, alone.steps_per_second, "steps/s", alone.error});
    for (std::size_t i = 0; i < levels.size(); ++i) {
      const int level = levels[i];
      if (backend == "bullet" && level > 4) continue;  // ~30 steps/s: minutes for a figure
      const auto n = static_cast<double>(icosphere_vertex_count(level));
      const PushTiming t = time_push(backend, level, budget);
      add({"soft", backend, "robot pushing into obstacle", n, t.steps_per_second, "steps/s",
           t.error});
      if (backend == "native") {
        native_rate[i] = t.steps_per_second;
        native_stage[i] = t.soft_stage_seconds;
        add({"soft", backend, "soft_contacts stage", n, 1e6 * t.soft_stage_seconds, "us/step", ""});
      } else if (level == 4 && t.steps_per_second > 0.0) {
        const double ratio = native_rate[i] / t.steps_per_second;
        add({"soft", "both", "native / bullet pushing", n, ratio, "x",
             mark(ratio, kNativeOverBulletTarget)});
      }
    }
  }
  // n log n: the stage's growth from the smallest obstacle to the largest against
  // (n1 log n1) / (n0 log n0); "met" when it grew no faster.
  const double n0 = static_cast<double>(icosphere_vertex_count(levels.front()));
  const double n1 = static_cast<double>(icosphere_vertex_count(levels.back()));
  if (native_stage.front() > 0.0) {
    const double growth = native_stage.back() / native_stage.front();
    const double allowed = (n1 * std::log(n1)) / (n0 * std::log(n0));
    char note[96];
    std::snprintf(note, sizeof note, "n log n allows %.3g: %s", allowed,
                  growth <= allowed ? "met" : "missed");
    add({"soft", "native", "soft_contacts growth", n1, growth, "x", note});
  }
}

}  // namespace softplan::bench
