#include "harness/bench_kinodynamic.hpp"

#include <chrono>
#include <memory>
#include <string>

#include "geometry/generators.hpp"
#include "harness/data_directory.hpp"
#include "plan/kinodynamic.hpp"
#include "run/report_names.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/base/result.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::bench {
namespace {

using Clock = std::chrono::steady_clock;

// Stable for both sizes on both backends (the 10 242-node body's fastest mode needs it).
constexpr double kDt = 1e-4;

// A free, weightless ball of R = 0.5 m at the icosphere level (642 nodes at 3, 10 242 at 5).
Scene ball_scene(int level) {
  Scene s;
  s.name = "bench_kinodynamic";
  s.world.gravity = {0, 0, 0};
  s.body.mesh = make_icosphere(level, 0.5);
  s.body.stiffness = 200.0;
  s.body.gas_amount = 10.0;
  s.simulation.dt = kDt;
  return s;
}

// Mean seconds of `work` over repetitions that together take at least `budget` seconds.
template <class F>
double mean_seconds(double budget, F&& work) {
  std::int64_t reps = 0;
  const auto t0 = Clock::now();
  double elapsed = 0.0;
  do {
    work();
    ++reps;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (elapsed < budget || reps < 3);
  return elapsed / static_cast<double>(reps);
}

void snapshot_rows(const std::string& backend, int level,
                   const std::function<void(BenchRow)>& add) {
  Result<std::unique_ptr<Simulator>> made = make_scene_simulator(backend, ball_scene(level));
  if (!made.ok()) return;
  Simulator& sim = *made.value();
  for (int i = 0; i < 10; ++i) sim.step(kDt);  // a moving, non-rest state
  const double nodes = static_cast<double>(sim.model().node_count());
  const double step = mean_seconds(0.3, [&] { sim.step(kDt); });
  if (!sim.status().ok()) {  // an unstable simulator steps for free: no honest ratio
    add({"kinodynamic", backend, "step", nodes, 0.0, "s", "unstable: " + sim.status().message});
    return;
  }
  SimSnapshot kept = sim.snapshot();
  const double snapshot = mean_seconds(0.3, [&] { kept = sim.snapshot(); });
  const double restore = mean_seconds(0.3, [&] { (void)sim.restore(kept); });
  add({"kinodynamic", backend, "step", nodes, step, "s", "one step, dt 1e-4 s"});
  add({"kinodynamic", backend, "snapshot", nodes, snapshot, "s", "Simulator::snapshot()"});
  add({"kinodynamic", backend, "restore", nodes, restore, "s", "Simulator::restore()"});
  add({"kinodynamic", backend, "snapshot+restore / step", nodes, (snapshot + restore) / step,
       "ratio", "same run"});
}

// One KPIECE plan on the ledge scene (its 162-node body): propagations per second of wall time
// and the share of them a restore started (a continued chain needs none).
void propagation_rows(const std::function<void(BenchRow)>& add) {
  Result<Scene> scene = load_scene(data_directory() + "/scenes/ledge.yaml");
  if (!scene.ok()) return;
  scene->planner.kind = PlannerKind::kKpiece;
  Result<run::RunContext> context = run::RunContext::create(std::move(scene).value());
  if (!context.ok()) return;
  const run::RunResult r = run::run_scene(context.value());
  if (!r.planning || !r.planning->kinodynamic) return;
  const run::KinodynamicTrace& k = *r.planning->kinodynamic;
  const double nodes = static_cast<double>(r.nodes);
  const double seconds = r.planning->plan_seconds;
  add({"kinodynamic", "native", "ledge kpiece propagations/s", nodes,
       seconds > 0 ? static_cast<double>(k.propagations) / seconds : 0.0, "1/s",
       std::to_string(k.propagations) + " propagations, " +
           std::string(run::kRunOutcomes.name(r.outcome))});
  add({"kinodynamic", "native", "ledge kpiece restores/propagation", nodes,
       k.propagations > 0 ? static_cast<double>(k.restores) / static_cast<double>(k.propagations)
                          : 0.0,
       "ratio", "same run"});
}

}  // namespace

void bench_kinodynamic(bool quick, const std::function<void(BenchRow)>& add) {
  for (const char* backend : {"native", "bullet"}) {
    snapshot_rows(backend, 3, add);
    if (!quick) snapshot_rows(backend, 5, add);
  }
  propagation_rows(add);
}

}  // namespace softplan::bench
