#include "softplan/run/run_context.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "plan/planner_registry.hpp"
#include "run/bounded_work.hpp"
#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/native/stable_step.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"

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

}  // namespace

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

Result<RunContext> RunContext::create(Scene scene, const RunOverrides& overrides) {
  return create(std::move(scene), overrides, PlannerRegistry{});
}

Result<RunContext> RunContext::create(Scene scene, const RunOverrides& overrides,
                                      const PlannerRegistry& planners) {
  RunContext context;
  context.scene_ = apply_overrides(std::move(scene), overrides);
  context.planners_ = std::make_shared<const PlannerRegistry>(planners);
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
    std::optional<StableStepEstimate> estimate;
    std::optional<Diagnostic> bad =
        resolve_auto_dt(context.scene_, model.value(), notices, estimate);
    if (bad) return *bad;
    if (estimate) context.stable_step_ = std::make_shared<const StableStepEstimate>(*estimate);
  }
  context.model_ = std::make_shared<const SoftBodyModel>(std::move(model).value());
  context.field_ = std::make_shared<const ObstacleField>(s.obstacles);
  context.moving_ = std::make_shared<const MovingObstacles>(s.obstacles);
  Result<std::unique_ptr<Simulator>> sim =
      make_simulator(s.simulation.backend, s, context.model_, context.field_, context.moving_);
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
