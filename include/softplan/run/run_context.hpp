#pragma once
// RunContext: what one run shares, built once: the scene (with the caller's overrides applied),
// the constant body model and the one ObstacleField (both shared with the simulator, the planner
// and the monitor, never copied), the simulator, the run clock and the seed.

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "softplan/base/result.hpp"
#include "softplan/plan/planner_registry.hpp"
#include "softplan/scene/moving_obstacles.hpp"
#include "softplan/scene/obstacle_field.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/measured_step.hpp"
#include "softplan/sim/simulator.hpp"
#include "softplan/sim/soft_body_model.hpp"
#include "softplan/sim/stable_step.hpp"

namespace softplan::run {

// What a caller (the CLI's flags, a sweep, a test) changes of a loaded scene.
struct RunOverrides {
  std::string backend;                     // "" = scene.simulation.backend
  std::optional<PlannerKind> planner;      // planner.type
  std::optional<FollowerKind> follower;    // follower.type
  std::optional<unsigned> seed;            // planner.seed and simulation.seed
  std::optional<double> max_wall_seconds;  // simulation.max_wall_seconds (s, 0: no limit)
};

// The scene with the overrides applied.
[[nodiscard]] Scene apply_overrides(Scene scene, const RunOverrides& overrides);

// The work a scene implies, refused up front when it cannot finish (docs/reliability.md,
// "Bounded work"): a roadmap of planner.max_milestones that would not fit in this machine's
// memory (roadmap_bytes_estimate), a motion resolution that makes one edge check test more
// than kMaxStatesPerEdgeCheck states. Errors located at the scene file.
inline constexpr double kMaxStatesPerEdgeCheck = 1e7;
[[nodiscard]] double roadmap_bytes_estimate(const PlannerSettings& planner,
                                            const PlannerRegistry& planners = {});  // bytes
// The kinodynamic planners' snapshot store at planner.kinodynamic.max_propagations (bytes); a
// kinodynamic scene grows no roadmap, and is refused when this does not fit.
[[nodiscard]] double snapshot_store_bytes_estimate(const Scene& scene);
[[nodiscard]] std::vector<Diagnostic> check_bounded_work(const Scene& scene,
                                                         const PlannerRegistry& planners = {});

// Every check a run makes on a scene before it builds anything: check_bounded_work, the backend
// name (located at simulation.backend, or at `backend_key` for a name from elsewhere) and the body
// model. The one validation path of `validate` and `run`.
[[nodiscard]] std::vector<Diagnostic> check_runnable(const Scene& scene,
                                                     const std::string& backend_key = {});

// The cumulative clock of a run: simulated seconds advance with every step taken and never
// rewind (a snapshot restore rewinds only the simulator's own clock).
struct RunClock {
  double time = 0.0;       // s
  std::int64_t steps = 0;  // steps taken
  void advance(double dt) {
    time += dt;
    ++steps;
  }
};

class RunContext {
 public:
  // Builds the model, the field and the simulator for `scene` with `overrides`. Errors: an
  // unknown backend, a planner.type `planners` does not hold, a body the backend cannot take.
  // Notices (a flipped mesh, Bullet's mapping) come with the value. `planners` (its table) must
  // outlive the context.
  static Result<RunContext> create(Scene scene, const RunOverrides& overrides = {},
                                   const PlannerRegistry& planners = {});

  [[nodiscard]] const Scene& scene() const { return scene_; }
  // Where the run looks planners up, and the entry of scene().planner.kind in it.
  [[nodiscard]] const PlannerRegistry& planners() const { return planners_; }
  [[nodiscard]] const PlannerEntry& planner() const { return planners_.at(scene_.planner.kind); }
  [[nodiscard]] const SoftBodyModel& model() const { return *model_; }
  [[nodiscard]] const std::shared_ptr<const SoftBodyModel>& shared_model() const { return model_; }
  [[nodiscard]] const ObstacleField& obstacles() const { return *field_; }
  // The obstacles with a `motion` (empty when none move), on the simulator's clock.
  [[nodiscard]] const MovingObstacles& moving_obstacles() const { return *moving_; }
  // What every stepping loop of the run measures a step against (measured_step): the obstacles,
  // the moving ones, simulation.contact_margin.
  [[nodiscard]] StepWatch step_watch() const {
    return {field_.get(), moving_.get(), scene_.simulation.contact_margin};
  }
  [[nodiscard]] Simulator& simulator() { return *sim_; }
  [[nodiscard]] const Simulator& simulator() const { return *sim_; }
  [[nodiscard]] RunClock& clock() { return clock_; }
  [[nodiscard]] const RunClock& clock() const { return clock_; }
  [[nodiscard]] unsigned seed() const { return scene_.planner.seed; }
  // `simulation.dt: auto`: the estimate scene().simulation.dt was resolved from (else empty).
  [[nodiscard]] const std::optional<StableStepEstimate>& stable_step() const {
    return stable_step_;
  }
  // The warnings among create()'s diagnostics, as "key: message" (RunResult::warnings).
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }

  // A flag that, once non-zero (a signal handler stores the signal's number; another thread any
  // value), ends the run at its next step or planner sample with outcome kInterrupted and a
  // complete result. Must outlive the run.
  void set_interrupt(const std::atomic<int>* flag) { interrupt_ = flag; }
  [[nodiscard]] const std::atomic<int>* interrupt() const { return interrupt_; }
  [[nodiscard]] int interrupt_signal() const {
    return interrupt_ != nullptr ? interrupt_->load(std::memory_order_relaxed) : 0;
  }
  [[nodiscard]] bool interrupted() const {
    return interrupt_ != nullptr && interrupt_->load(std::memory_order_relaxed) != 0;
  }

  // The run's wall-clock deadline: simulation.max_wall_seconds after `start`, or never.
  [[nodiscard]] std::chrono::steady_clock::time_point wall_deadline(
      std::chrono::steady_clock::time_point start) const;

 private:
  RunContext() = default;

  Scene scene_;
  PlannerRegistry planners_;
  std::shared_ptr<const SoftBodyModel> model_;
  std::shared_ptr<const ObstacleField> field_;
  std::shared_ptr<const MovingObstacles> moving_;
  std::unique_ptr<Simulator> sim_;
  RunClock clock_;
  const std::atomic<int>* interrupt_ = nullptr;
  std::vector<std::string> warnings_;
  std::optional<StableStepEstimate> stable_step_;
};

}  // namespace softplan::run
