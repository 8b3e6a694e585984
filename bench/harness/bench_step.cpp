#include "harness/bench_step.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::bench {
namespace {

constexpr double kDt = 1.0 / 600.0;  // s, as the "step" section
constexpr double kRadius = 0.5;      // m
constexpr int kSettleSteps = 30;     // the resting bodies settle into contact first
constexpr int kMeshTriangles = 100000;
// The targets of docs/performance.md, "Targets" (resting / free, same body, same run).
constexpr double kBoxTarget = 0.8;
constexpr double kMeshTarget = 0.6;

enum class Floor { kNone, kBox, kMesh };

// The "step" section's ball (stiffness scaled so semi-implicit Euler is stable at kDt whatever
// the node count), free without gravity or resting 2 mm above a floor.
Scene step_scene(int level, Floor floor) {
  Scene s;
  s.name = "bench_step";
  s.world.bounds = {{-5, -5, -5}, {5, 5, 5}};
  s.body.mesh = make_icosphere(level, kRadius);
  s.body.mass = 1.0;
  const double node_mass = 1.0 / static_cast<double>(s.body.mesh.vertices.size());
  s.body.stiffness = 0.1 * node_mass / (kDt * kDt);
  s.body.damping = 0.0;
  s.body.gas_amount = 10.0;
  s.simulation.dt = kDt;
  // One thread: the ratio is that of the contact work against the rest of the step (the threads'
  // own speed-up is the "threads" rows' business, and on a shared machine it is noise here).
  s.simulation.threads = 1;
  if (floor == Floor::kNone) {
    s.world.gravity = {0, 0, 0};
    return s;
  }
  s.obstacles.push_back(floor == Floor::kBox ? bench_box_floor()
                                             : bench_mesh_floor(kMeshTriangles));
  s.body.position = {0, kRadius + 0.002, 0};
  return s;
}

// This thread's CPU time (s). The rows run one thread per simulator, so on a shared machine the
// CPU time of the step is the figure (wall time adds whatever else ran on the core meanwhile).
double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU seconds of `steps` steps of `sim`; negative when a step failed.
double time_block(Simulator& sim, double dt, int steps) {
  const double start = thread_seconds();
  for (int i = 0; i < steps; ++i) {
    if (!sim.step(dt).ok()) return -1.0;
  }
  return thread_seconds() - start;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Simulators stepped in alternating blocks until `budget` seconds per simulator have passed (at
// least 5 rounds): per simulator its total seconds per step, and the median over rounds of
// each one's block time over the first's (the machine's load drifts less within a round).
struct Interleaved {
  std::vector<double> seconds_per_step;
  std::vector<double> median_over_first;  // ratio of block times (first simulator / this one)
  bool ok = true;
};

Interleaved interleave(std::vector<Simulator*> sims, double dt, double budget) {
  Interleaved out;
  const std::size_t k = sims.size();
  // Blocks of about a tenth of the budget, from a first step's time.
  const double probe = std::max(time_block(*sims[0], dt, 1), 1e-6);
  const int block = std::clamp(static_cast<int>(0.1 * budget / probe), 1, 1000);
  std::vector<double> total(k, 0.0);
  std::vector<std::vector<double>> ratios(k);
  int steps = 0;
  for (int round = 0; round < 5 || total[0] < budget; ++round) {
    std::vector<double> t(k);
    for (std::size_t s = 0; s < k; ++s) {
      t[s] = time_block(*sims[s], dt, block);
      if (t[s] < 0.0) {
        out.ok = false;
        return out;
      }
      total[s] += t[s];
    }
    for (std::size_t s = 0; s < k; ++s) ratios[s].push_back(t[0] / t[s]);
    steps += block;
  }
  for (std::size_t s = 0; s < k; ++s) {
    out.seconds_per_step.push_back(total[s] / steps);
    out.median_over_first.push_back(median(ratios[s]));
  }
  return out;
}

// The last step's "contacts" stage (s).
double contacts_stage_seconds(const StepStats& stats) {
  for (const StageTime& s : stats.stages) {
    if (s.name == "contacts") return s.seconds;
  }
  return 0.0;
}

std::unique_ptr<Simulator> make(const Scene& scene, std::string& error) {
  Result<std::unique_ptr<Simulator>> sim = make_scene_simulator("native", scene);
  if (!sim) {
    error = sim.diagnostics().front().to_string();
    return nullptr;
  }
  return std::move(sim).value();
}

void resting_rows(int level, double budget, const std::function<void(BenchRow)>& add) {
  std::array<std::unique_ptr<Simulator>, 3> sims;
  const std::array<Floor, 3> floors{Floor::kNone, Floor::kBox, Floor::kMesh};
  for (std::size_t k = 0; k < floors.size(); ++k) {
    std::string error;
    sims[k] = make(step_scene(level, floors[k]), error);
    if (!sims[k]) {
      add({"step", "native", "error", 0, 0, "", error});
      return;
    }
    if (floors[k] != Floor::kNone) {
      for (int i = 0; i < kSettleSteps && sims[k]->status().ok(); ++i) sims[k]->step(kDt);
    }
  }
  const Interleaved t = interleave({sims[0].get(), sims[1].get(), sims[2].get()}, kDt, budget);
  const auto n = static_cast<double>(sims[0]->model().node_count());
  if (!t.ok) {
    add({"step", "native", "resting", n, 0, "", "a step failed"});
    return;
  }
  const std::array<const char*, 3> names{"free (interleaved)", "resting box", "resting mesh"};
  for (std::size_t k = 0; k < 3; ++k) {
    const StepStats& stats = sims[k]->last_stats();
    const std::string contacts =
        k == 0 ? ""
               : std::to_string(stats.contact_count) + " contacts, contacts stage " +
                     std::to_string(std::lround(1e6 * contacts_stage_seconds(stats))) + " us";
    add({"step", "native", names[k], n, n / t.seconds_per_step[k], "vertex-steps/s", contacts});
  }
  const double box = t.median_over_first[1];
  const double mesh = t.median_over_first[2];
  add(with_target(
      {"ratio", "native", "resting box / free", n, box, "x", "median of blocks, thread CPU time"},
      "≥ 0.8", box >= kBoxTarget));
  add(with_target({"ratio", "native", "resting mesh / free", n, mesh, "x",
                   "median of blocks, thread CPU time, 100 k-triangle floor"},
                  "≥ 0.6", mesh >= kMeshTarget));
}

// two_balls' pair pressed together (the body 2 mm from the obstacle, both at rest, no gravity)
// against the body alone: the soft–soft contact stage beside the free step.
void soft_rows(double budget, const std::function<void(BenchRow)>& add) {
  Scene pair;
  pair.name = "bench_soft_pair";
  pair.world.gravity = {};
  pair.body.mesh = make_icosphere(3, 0.25);
  pair.body.mass = 0.5;
  pair.body.stiffness = 500.0;
  pair.body.damping = 0.05;
  pair.body.gas_amount = 5.0;
  pair.body.velocity = {0.2, 0, 0};
  pair.simulation.dt = 1e-4;
  SoftObstacle o;
  o.name = "target_ball";
  o.body = pair.body;
  o.body.velocity = {};
  o.body.position = {0.502, 0, 0};
  pair.soft_obstacles.push_back(o);
  Scene alone = pair;
  alone.soft_obstacles.clear();
  std::string error;
  std::unique_ptr<Simulator> a = make(alone, error);
  std::unique_ptr<Simulator> b = a ? make(pair, error) : nullptr;
  if (!b) {
    add({"step", "native", "soft pair", 0, 0, "", error});
    return;
  }
  for (int i = 0; i < 200; ++i) b->step(1e-4);  // until the balls touch
  const Interleaved t = interleave({a.get(), b.get()}, 1e-4, budget);
  if (!t.ok) {
    add({"step", "native", "soft pair", 642, 0, "", "a step failed"});
    return;
  }
  add({"step", "native", "soft pair pressed (two_balls)", 642, 1.0 / t.seconds_per_step[1],
       "steps/s", std::to_string(b->last_stats().contact_count) + " contacts"});
  add({"ratio", "native", "soft pair / body alone", 642, t.median_over_first[1], "x",
       "no target; 2 × 642 nodes against 642"});
}

}  // namespace

void bench_step_contact(bool quick, double budget, const std::function<void(BenchRow)>& add) {
  std::printf("native step resting on a box / 100 k-triangle mesh floor against free flight\n");
  (void)quick;  // the targets are at 642 and 10 242 nodes: both sizes run in --quick too
  for (const int level : {3, 5}) resting_rows(level, budget, add);
  soft_rows(budget, add);
}

}  // namespace softplan::bench
