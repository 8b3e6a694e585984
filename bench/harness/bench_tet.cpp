#include "harness/bench_tet.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "geometry/tet_generators.hpp"
#include "geometry/tet_topology.hpp"
#include "sim/native/stable_step.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::bench {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kSide = 0.24;       // m, the cube's edge
constexpr int kResolution = 12;      // 6 · 12³ = 10 368 elements
constexpr int kQuickResolution = 6;  // 1 296
constexpr double kYoungs = 1e6;      // Pa
constexpr double kPoisson = 0.3;
constexpr double kDensity = 1000.0;  // kg/m³
// Implicit steps over the semi-implicit stable step: the ends of the range the target is judged in.
constexpr double kImplicitFactors[] = {20.0, 50.0};
constexpr double kWarmSeconds = 0.01;  // simulated, untimed: the body settles onto the floor
// The targets of docs/performance.md, "Volumetric bodies".
constexpr double kImplicitOverSemiTarget = 10.0;
constexpr double kNativeOverBulletTarget = 2.0;

Scene tet_scene(ElasticModel model, int resolution, Integrator integrator) {
  Scene s;
  s.name = "bench_tet";
  s.world.bounds = {{-5, -5, -5}, {5, 5, 5}};
  MaterialSettings material;
  material.model = model;
  material.youngs_modulus = kYoungs;
  material.poisson_ratio = kPoisson;
  material.density = kDensity;
  s.body.material = material;
  s.body.tet_mesh = make_tet_box({kSide, kSide, kSide}, resolution);
  s.body.mesh = tet_surface_mesh(s.body.tet_mesh);
  s.obstacles.push_back(bench_box_floor());
  s.body.position = {0, 0.5 * kSide + 0.002, 0};
  s.simulation.integrator = integrator;
  return s;
}

// 0.9 × the semi-implicit limit of the body's stiffest mode (its elements linearised at rest, by
// power iteration: what `dt: auto` estimates), as the implicit section takes its steps.
double semi_implicit_dt(const Scene& scene) {
  Result<SoftBodyModel> model = build_soft_body_model(scene);
  if (!model) return 0.0;
  std::vector<Vec3> mode(model->node_count());
  const StableStepEstimate e =
      estimate_stable_step(model.value(), scene.simulation, model->rest_positions, mode, 60);
  return std::isfinite(e.semi_implicit_dt) ? 0.9 * e.semi_implicit_dt : 0.0;
}

struct Rate {
  double sim_per_wall = 0.0;  // simulated s per wall s
  double steps_per_second = 0.0;
  std::string error;
};

Rate measure(const std::string& backend, const Scene& scene, double dt, double budget) {
  Rate r;
  Result<std::unique_ptr<Simulator>> made = make_scene_simulator(backend, scene);
  if (!made) {
    r.error = made.diagnostics().front().to_string();
    return r;
  }
  Simulator& sim = *made.value();
  const int warmup = std::max(1, static_cast<int>(std::lround(kWarmSeconds / dt)));
  for (int i = 0; i < warmup; ++i) {
    if (!sim.step(dt).ok()) {
      r.error = "unstable while settling: " + sim.status().message;
      return r;
    }
  }
  int steps = 0;
  const Clock::time_point start = Clock::now();
  double elapsed = 0.0;
  while (steps < 5 || elapsed < budget) {
    if (!sim.step(dt).ok()) {
      r.error = "unstable: " + sim.status().message;
      return r;
    }
    ++steps;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  r.steps_per_second = steps / elapsed;
  r.sim_per_wall = steps * dt / elapsed;
  return r;
}

std::string mark(double value, double target) {
  char text[64];
  std::snprintf(text, sizeof text, "target >= %g: %s", target, value >= target ? "met" : "missed");
  return text;
}

std::string dt_note(double dt, const std::string& error) {
  if (!error.empty()) return error;
  char text[48];
  std::snprintf(text, sizeof text, "dt %.3g s", dt);
  return text;
}

// Native implicit at `dt`: its rates, and its simulated seconds per wall second over the
// semi-implicit figure `semi_per_wall` against the target.
void add_implicit_rows(const std::string& name, const Scene& implicit, double dt,
                       double semi_per_wall, double budget,
                       const std::function<void(BenchRow)>& add) {
  const auto elements = static_cast<double>(implicit.body.tet_mesh.tets.size());
  const Rate i = measure("native", implicit, dt, budget);
  add({"tet", "native", name + " implicit", elements, i.steps_per_second, "steps/s",
       dt_note(dt, i.error)});
  add({"tet", "native", name + " implicit", elements, i.sim_per_wall, "sim s / wall s",
       dt_note(dt, i.error)});
  if (semi_per_wall > 0.0 && i.sim_per_wall > 0.0) {
    const double ratio = i.sim_per_wall / semi_per_wall;
    add({"tet", "native", name + " implicit / semi-implicit", elements, ratio, "x",
         dt_note(dt, "") + ", " + mark(ratio, kImplicitOverSemiTarget)});
  }
}

}  // namespace

void bench_tet(bool quick, double budget, const std::function<void(BenchRow)>& add) {
  const int resolution = quick ? kQuickResolution : kResolution;
  for (const ElasticModel model : {ElasticModel::kCorotated, ElasticModel::kNeoHookean}) {
    const std::string name = model == ElasticModel::kCorotated ? "corotated" : "neo_hookean";
    const Scene semi = tet_scene(model, resolution, Integrator::kSemiImplicitEuler);
    const Scene implicit = tet_scene(model, resolution, Integrator::kImplicitEuler);
    const auto elements = static_cast<double>(semi.body.tet_mesh.tets.size());
    const double dt = semi_implicit_dt(semi);
    if (!(dt > 0.0)) {
      add({"tet", "native", name, elements, 0.0, "steps/s", "no stable step estimate"});
      continue;
    }
    const Rate s = measure("native", semi, dt, budget);
    add({"tet", "native", name + " semi-implicit", elements, s.steps_per_second, "steps/s",
         dt_note(dt, s.error)});
    add({"tet", "native", name + " semi-implicit", elements, s.sim_per_wall, "sim s / wall s",
         dt_note(dt, s.error)});
    for (const double factor : kImplicitFactors)
      add_implicit_rows(name, implicit, factor * dt, s.sim_per_wall, budget, add);
    // Bullet at the same step as native's semi-implicit, on the same body.
    const Rate b = measure("bullet", semi, dt, budget);
    add({"tet", "bullet", name, elements, b.steps_per_second, "steps/s", dt_note(dt, b.error)});
    if (s.steps_per_second > 0.0 && b.steps_per_second > 0.0) {
      const double ratio = s.steps_per_second / b.steps_per_second;
      add({"tet", "both", name + " native / bullet", elements, ratio, "x",
           mark(ratio, kNativeOverBulletTarget)});
    }
  }
}

}  // namespace softplan::bench
