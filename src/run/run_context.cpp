#include "softplan/run/run_context.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace softplan::run {
namespace {

// The backend name judged against the registry; located at the scene's key, or at the flag that
// named it (`backend_key`, e.g. "--backend").
std::optional<Diagnostic> check_backend(const Scene& scene, const std::string& backend_key) {
  const bool from_scene = backend_key.empty();
  return check_backend_name(scene.simulation.backend,
                            from_scene ? scene.simulation.backend_location : SourceLocation{},
                            from_scene ? "simulation.backend" : backend_key);
}

// Physical memory of this machine, bytes (0 when unknown).
double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string gigabytes(double bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g GB", bytes / 1e9);
  return buffer;
}

}  // namespace

double roadmap_bytes_estimate(const PlannerSettings& planner, const PlannerRegistry& planners) {
  const double n = planner.max_milestones;
  // PRM* connects to k = e(1 + 1/3) ln n neighbours (OMPL's PRM*).
  const double k = planners.at(planner.kind).traits.connection == RoadmapConnection::kStar
                       ? std::ceil(std::exp(1.0) * (4.0 / 3.0) * std::log(std::max(n, 2.0)))
                       : static_cast<double>(planner.k_nearest);
  // Measured with OMPL 1.5 PRM on plate_hole, 20 000 milestones: 441 B at k = 2, 1 285 B at
  // k = 10, 3 512 B at k = 30 per milestone (resident memory): 300 B + 110 B per neighbour.
  return n * (300.0 + 110.0 * k);
}

double snapshot_store_bytes_estimate(const Scene& scene) {
  // Every propagation may leave a tree state (KPIECE keeps intermediate ones), each holding a
  // snapshot of #V positions and velocities plus the backend's payload (Bullet's previous
  // positions and normals: about as much again) and ~200 B of OMPL state and tree node.
  const double nodes = static_cast<double>(scene.body.mesh.vertices.size());
  return scene.planner.kinodynamic.max_propagations * (nodes * 2.0 * 48.0 + 200.0);
}

std::vector<Diagnostic> check_bounded_work(const Scene& scene, const PlannerRegistry& planners) {
  std::vector<Diagnostic> out;
  if (!scene.task) return out;
  const SourceLocation where{scene.source_path, 0, 0};
  const double have = physical_memory_bytes();
  if (planners.at(scene.planner.kind).traits.kinodynamic) {
    const double store = snapshot_store_bytes_estimate(scene);
    if (have > 0.0 && store > 0.8 * have)
      out.push_back(make_error(
          where, "planner.kinodynamic.max_propagations",
          std::to_string(scene.planner.kinodynamic.max_propagations) + " propagations of a " +
              std::to_string(scene.body.mesh.vertices.size()) + "-node body may keep about " +
              gigabytes(store) + " of snapshots; this machine has " + gigabytes(have)));
    return out;  // no roadmap is grown
  }
  const double need = roadmap_bytes_estimate(scene.planner, planners);
  if (have > 0.0 && need > 0.8 * have) {
    out.push_back(make_error(where, "planner.max_milestones",
                             std::to_string(scene.planner.max_milestones) +
                                 " milestones need about " + gigabytes(need) +
                                 " for the roadmap; this machine has " + gigabytes(have)));
  }
  const double diagonal = norm(scene.world.bounds.max - scene.world.bounds.min);
  const double states = diagonal / scene.planner.motion_resolution;
  if (states > kMaxStatesPerEdgeCheck) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", states);
    out.push_back(make_error(where, "planner.motion_resolution",
                             "a straight-line check across the bounds would test " +
                                 std::string(text) +
                                 " states (more than 1e7): raise planner.motion_resolution"));
  }
  return out;
}

Scene apply_overrides(Scene scene, const RunOverrides& overrides) {
  if (!overrides.backend.empty()) scene.simulation.backend = overrides.backend;
  if (overrides.planner) scene.planner.kind = *overrides.planner;
  if (overrides.follower) scene.follower.kind = *overrides.follower;
  if (overrides.seed) {
    scene.planner.seed = *overrides.seed;
    scene.simulation.seed = *overrides.seed;
  }
  if (overrides.max_wall_seconds) scene.simulation.max_wall_seconds = *overrides.max_wall_seconds;
  return scene;
}

std::chrono::steady_clock::time_point RunContext::wall_deadline(
    std::chrono::steady_clock::time_point start) const {
  const double budget = scene_.simulation.max_wall_seconds;
  // Beyond ~30 years the budget is no limit (and the duration below would overflow).
  if (!(budget > 0.0) || budget > 1e9) return std::chrono::steady_clock::time_point::max();
  return start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(budget));
}

std::vector<Diagnostic> check_runnable(const Scene& scene, const std::string& backend_key) {
  std::vector<Diagnostic> diagnostics = check_bounded_work(scene);
  if (std::optional<Diagnostic> bad = check_backend(scene, backend_key))
    diagnostics.push_back(std::move(*bad));
  Result<SoftBodyModel> model = build_soft_body_model(scene);
  if (!model.ok()) {
    diagnostics.insert(diagnostics.end(), model.diagnostics().begin(), model.diagnostics().end());
  } else if (scene.simulation.dt_auto) {
    // The same resolution a run makes: a dt: auto that would need too many steps is refused here.
    Scene resolved = scene;
    std::vector<Diagnostic> notices;
    std::optional<StableStepEstimate> estimate;
    if (std::optional<Diagnostic> bad = resolve_auto_dt(resolved, model.value(), notices, estimate))
      diagnostics.push_back(std::move(*bad));
  }
  return diagnostics;
}

Result<RunContext> RunContext::create(Scene scene, const RunOverrides& overrides,
                                      const PlannerRegistry& planners) {
  RunContext context;
  context.scene_ = apply_overrides(std::move(scene), overrides);
  context.planners_ = planners;
  const Scene& s = context.scene_;
  if (std::optional<Diagnostic> bad =
          check_backend(s, overrides.backend.empty() ? "" : "--backend"))
    return *bad;
  if (planners.find(s.planner.kind) == nullptr)
    return make_error(SourceLocation{s.source_path, 0, 0}, "planner.type",
                      "the planner is not in the run's planner registry");
  if (std::vector<Diagnostic> unbounded = check_bounded_work(s, planners); !unbounded.empty())
    return Result<RunContext>::failure(std::move(unbounded));
  Result<SoftBodyModel> model = build_soft_body_model(s);
  if (!model.ok()) return Result<RunContext>::failure(model.diagnostics());
  std::vector<Diagnostic> notices = model.diagnostics();
  if (context.scene_.simulation.dt_auto) {
    std::optional<Diagnostic> bad =
        resolve_auto_dt(context.scene_, model.value(), notices, context.stable_step_);
    if (bad) return *bad;
  }
  context.model_ = std::make_shared<const SoftBodyModel>(std::move(model).value());
  context.field_ = std::make_shared<const ObstacleField>(s.obstacles);
  context.moving_ = std::make_shared<const MovingObstacles>(s.obstacles);
  Result<std::unique_ptr<Simulator>> sim =
      make_simulator(s.simulation.backend, s, context.model_, context.field_);
  notices.insert(notices.end(), sim.diagnostics().begin(), sim.diagnostics().end());
  if (!sim.ok()) return Result<RunContext>::failure(std::move(notices));
  context.sim_ = std::move(sim).value();
  for (const Diagnostic& d : notices) {
    if (d.severity == Severity::kWarning)
      context.warnings_.push_back(d.key.empty() ? d.message : d.key + ": " + d.message);
  }
  return Result<RunContext>(std::move(context), std::move(notices));
}

}  // namespace softplan::run
