#include "harness/bench_threads.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::bench {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kRadius = 0.5;  // m, as the other sections' bodies
constexpr double kMass = 1.0;    // kg
constexpr double kDt = 1.0 / 600.0;
constexpr int kRepeats = 5;  // interleaved pairs; the median ratio is reported

// The step section's ball (k = 0.1 m_node / dt², so semi-implicit Euler is stable at any size),
// in free flight without gravity or landed on the box floor, at `threads`.
Scene threads_scene(int level, bool floor, Integrator integrator, int threads) {
  Scene s;
  s.name = "bench_threads";
  s.world.bounds = {{-5, -5, -5}, {5, 5, 5}};
  s.body.mesh = make_icosphere(level, kRadius);
  s.body.mass = kMass;
  const double node_mass = kMass / static_cast<double>(s.body.mesh.vertices.size());
  s.body.stiffness = 0.1 * node_mass / (kDt * kDt);
  s.body.damping = 0.0;  // a spring damper this fast would need a smaller dt
  s.body.gas_amount = 10.0;
  s.simulation.dt = kDt;
  s.simulation.integrator = integrator;
  s.simulation.threads = threads;
  if (floor) {
    s.obstacles.push_back(bench_box_floor());
    s.body.position = {0, kRadius + 0.002, 0};
  } else {
    s.world.gravity = {0, 0, 0};
  }
  return s;
}

// One simulator, warmed up (a floor body has landed), timed again and again.
struct Timed {
  std::unique_ptr<Simulator> sim;
  std::string error;
};

Timed make_timed(const Scene& scene, int warmup) {
  Result<std::unique_ptr<Simulator>> made = make_scene_simulator("native", scene);
  if (!made) return {nullptr, made.diagnostics().front().to_string()};
  Timed t{std::move(made).value(), ""};
  for (int i = 0; i < warmup && t.sim->step(kDt).ok(); ++i) {
  }
  if (!t.sim->status().ok()) t.error = t.sim->status().message;
  return t;
}

// Seconds per step over at least `budget` s of wall time and 3 steps; 0 when it went unstable.
double seconds_per_step(Simulator& sim, double budget) {
  int steps = 0;
  const Clock::time_point start = Clock::now();
  double elapsed = 0.0;
  while (steps < 3 || elapsed < budget) {
    if (!sim.step(kDt).ok()) return 0.0;
    ++steps;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return elapsed / steps;
}

struct Pair {
  double base = 0.0;     // s per step, the baseline's median
  double other = 0.0;    // s per step, the other's median
  double ratio = 0.0;    // median of base/other over the interleaved repeats (> 1: faster)
  int base_threads = 0;  // what the simulators resolved
  int other_threads = 0;
  std::string error;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// The two scenes' simulators timed in turn kRepeats times (so that a burst of load on a shared
// machine hits both), compared by their median ratio.
Pair compare(const Scene& base_scene, const Scene& other_scene, int warmup, double budget) {
  Pair p;
  Timed base = make_timed(base_scene, warmup);
  Timed other = make_timed(other_scene, warmup);
  if (!base.error.empty() || !other.error.empty()) {
    p.error = base.error.empty() ? other.error : base.error;
    return p;
  }
  p.base_threads = base.sim->threads();
  p.other_threads = other.sim->threads();
  std::vector<double> bases;
  std::vector<double> others;
  std::vector<double> ratios;
  for (int r = 0; r < kRepeats; ++r) {
    // Alternately first: a load that rises or falls during a pair does not favour one side.
    double b = 0.0;
    double o = 0.0;
    if (r % 2 == 0) {
      b = seconds_per_step(*base.sim, budget);
      o = seconds_per_step(*other.sim, budget);
    } else {
      o = seconds_per_step(*other.sim, budget);
      b = seconds_per_step(*base.sim, budget);
    }
    if (b <= 0.0 || o <= 0.0) {
      p.error = "unstable while timed";
      return p;
    }
    bases.push_back(b);
    others.push_back(o);
    ratios.push_back(b / o);
  }
  p.base = median(bases);
  p.other = median(others);
  p.ratio = median(ratios);
  return p;
}

std::string threads_note(const Pair& p) {
  return std::to_string(p.base_threads) + " vs " + std::to_string(p.other_threads) +
         " threads resolved, " + std::to_string(std::thread::hardware_concurrency()) +
         " hardware threads, median of " + std::to_string(kRepeats) + " interleaved";
}

struct SpeedupCase {
  const char* config;
  bool floor;
  Integrator integrator;
  double target;
};

// Threads 2 against 1 at 10 242 nodes: the rates of each and their ratio, with its target.
void speedups(double budget, const std::function<void(BenchRow)>& add) {
  constexpr int kLevel = 5;  // 10 242 nodes
  const SpeedupCase cases[] = {{"free", false, Integrator::kSemiImplicitEuler, 1.7},
                               {"resting", true, Integrator::kSemiImplicitEuler, 1.7},
                               {"free implicit", false, Integrator::kImplicitEuler, 1.6}};
  for (const SpeedupCase& c : cases) {
    const Scene one = threads_scene(kLevel, c.floor, c.integrator, 1);
    const Scene two = threads_scene(kLevel, c.floor, c.integrator, 2);
    const double nodes = static_cast<double>(one.body.mesh.vertices.size());
    // A floor body lands first (0.15 s simulated); the implicit step is slow: a few steps do.
    const bool implicit = c.integrator == Integrator::kImplicitEuler;
    const int warmup = c.floor ? 90 : (implicit ? 2 : 10);
    const Pair p = compare(one, two, warmup, implicit ? 2.0 * budget : budget);
    const std::string config = std::string(c.config) + " 2 threads/1";
    char target[48];
    std::snprintf(target, sizeof target, "≥ %.1f× at 10 242 nodes", c.target);
    if (!p.error.empty()) {
      add(with_target({"threads", "native", config, nodes, 0, "x", p.error}, target, false));
      continue;
    }
    const std::string unit = implicit ? "steps/s" : "vertex-steps/s";
    const double per = implicit ? 1.0 : nodes;
    add({"threads", "native", std::string(c.config) + " 1 thread", nodes, per / p.base, unit, ""});
    add({"threads", "native", std::string(c.config) + " 2 threads", nodes, per / p.other, unit,
         ""});
    add(with_target({"threads", "native", config, nodes, p.ratio, "x", threads_note(p)}, target,
                    p.ratio >= c.target));
  }
}

// `auto` against 1 thread where auto must pick 1 (162 and 642 nodes): never slower beyond noise.
void auto_rows(double budget, const std::function<void(BenchRow)>& add) {
  constexpr double kTarget = 0.97;
  for (const int level : {2, 3}) {
    for (const bool floor : {false, true}) {
      const Scene one = threads_scene(level, floor, Integrator::kSemiImplicitEuler, 1);
      const Scene automatic = threads_scene(level, floor, Integrator::kSemiImplicitEuler, 0);
      const double nodes = static_cast<double>(one.body.mesh.vertices.size());
      const Pair p = compare(one, automatic, floor ? 90 : 10, budget);
      const std::string config = std::string(floor ? "resting" : "free") + " auto/1 thread";
      const std::string target = "≥ 0.97× (auto never slower)";
      if (!p.error.empty()) {
        add(with_target({"threads", "native", config, nodes, 0, "x", p.error}, target, false));
        continue;
      }
      add(with_target({"threads", "native", config, nodes, p.ratio, "x", threads_note(p)}, target,
                      p.ratio >= kTarget));
    }
  }
}

}  // namespace

void bench_threads(bool quick, double budget, const std::function<void(BenchRow)>& add) {
  std::printf("threads: simulation.threads 2 against 1, and auto against 1 on small bodies\n");
  // --quick keeps the sizes (the targets are of them) and times each figure for less.
  speedups(quick ? budget : 2.0 * budget, add);
  auto_rows(budget, add);
}

}  // namespace softplan::bench
