#pragma once
/// @file
/// RunContext: what one run shares, built once: the scene (with the caller's overrides applied),
/// the constant body model and the one ObstacleField (both shared with the simulator, the planner
/// and the monitor, never copied), the simulator, the run clock and the seed.

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
class MovingObstacles;
class ObstacleField;
class PlannerRegistry;
struct StableStepEstimate;
}  // namespace softplan

namespace softplan::run {

/// What a caller (the CLI's flags, a sweep, a test) changes of a loaded scene.
struct RunOverrides {
  std::string backend;                     ///< "" = scene.simulation.backend
  std::optional<PlannerKind> planner;      ///< planner.type
                                           ///< (empty: the scene's own)
  std::optional<FollowerKind> follower;    ///< follower.type
                                           ///< (empty: the scene's own)
  std::optional<unsigned> seed;            ///< planner.seed and simulation.seed
  std::optional<double> max_wall_seconds;  ///< simulation.max_wall_seconds (s, 0: no limit)
};

/// The scene with the overrides applied.
[[nodiscard]] Scene apply_overrides(Scene scene, const RunOverrides& overrides);

/// Every check a run makes on a scene before it builds anything: the work it implies (bounded), the
/// backend name (located at simulation.backend, or at `backend_key` for a name from elsewhere) and
/// the body model. The one validation path of `validate` and `run`.
[[nodiscard]] std::vector<Diagnostic> check_runnable(const Scene& scene,
                                                     const std::string& backend_key = {});

/// The cumulative clock of a run: simulated seconds advance with every step taken and never
/// rewind (a snapshot restore rewinds only the simulator's own clock).
struct RunClock {
  double time = 0.0;       ///< s, simulated time summed over every step taken
  std::int64_t steps = 0;  ///< steps taken
                           ///< (summed over the run, never rewound)
  /// Counts one step of dt seconds.
  void advance(double dt) {
    time += dt;
    ++steps;
  }
};

/// What one run shares, built once by create(): the scene with its overrides, the constant body
/// model, the obstacle field, the moving obstacles, the simulator, the run clock and the
/// interrupt flag (see the file comment). Movable, not copyable; a run drives it.
class RunContext {
 public:
  /// Builds the model, the field and the simulator for `scene` with `overrides`, looking the
  /// planner up among the built-in ones. Errors: an unknown backend, an unknown planner.type, a
  /// body the backend cannot take. Notices (a flipped mesh, Bullet's mapping) come with the value.
  static Result<RunContext> create(Scene scene, const RunOverrides& overrides = {});
  /// The same with the planners of `planners` (built-in and a caller's own; it must outlive the
  /// context).
  static Result<RunContext> create(Scene scene, const RunOverrides& overrides,
                                   const PlannerRegistry& planners);

  /// The scene with the overrides applied (and `dt: auto` resolved into simulation.dt).
  [[nodiscard]] const Scene& scene() const { return scene_; }
  /// Where the run looks planners up (the built-in ones unless create() was given others).
  [[nodiscard]] const PlannerRegistry& planners() const { return *planners_; }
  /// The constant body model (springs, masses, rest shape) built once from scene().body.
  [[nodiscard]] const SoftBodyModel& model() const { return *model_; }
  /// The same model as a shared pointer, for what outlives or shares it (planners, monitors).
  [[nodiscard]] const std::shared_ptr<const SoftBodyModel>& shared_model() const { return model_; }
  /// The static obstacles (moving ones are left out), shared with the simulator and planner.
  [[nodiscard]] const ObstacleField& obstacles() const { return *field_; }
  /// The obstacles with a `motion` (empty when none move), on the simulator's clock.
  [[nodiscard]] const MovingObstacles& moving_obstacles() const { return *moving_; }
  /// The run's simulator (the backend of RunOverrides::backend or simulation.backend).
  [[nodiscard]] Simulator& simulator() { return *sim_; }
  /// The run's simulator, read-only.
  [[nodiscard]] const Simulator& simulator() const { return *sim_; }
  /// Replaces the run's simulator with the caller's own (a test double, an embedder's backend):
  /// it must step this context's model() and the scene's soft obstacles in file order.
  void replace_simulator(std::unique_ptr<Simulator> sim) { sim_ = std::move(sim); }
  /// The run's cumulative clock, advanced by the drivers with every step.
  [[nodiscard]] RunClock& clock() { return clock_; }
  /// The run's cumulative clock, read-only.
  [[nodiscard]] const RunClock& clock() const { return clock_; }
  /// The run's seed: scene().planner.seed (after RunOverrides::seed).
  [[nodiscard]] unsigned seed() const { return scene_.planner.seed; }
  /// `simulation.dt: auto`: the estimate scene().simulation.dt was resolved from (else empty).
  [[nodiscard]] const StableStepEstimate* stable_step() const { return stable_step_.get(); }
  /// The warnings among create()'s diagnostics, as "key: message" (RunResult::warnings).
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }

  /// A flag that, once non-zero (a signal handler stores the signal's number; another thread any
  /// value), ends the run at its next step or planner sample with outcome kInterrupted and a
  /// complete result. Must outlive the run.
  void set_interrupt(const std::atomic<int>* flag) { interrupt_ = flag; }
  /// The flag set_interrupt() installed; nullptr when none.
  [[nodiscard]] const std::atomic<int>* interrupt() const { return interrupt_; }
  /// The flag's value (the signal's number when a handler set it); 0 when not interrupted.
  [[nodiscard]] int interrupt_signal() const {
    return interrupt_ != nullptr ? interrupt_->load(std::memory_order_relaxed) : 0;
  }
  /// Whether the flag is set (non-zero): the run should end now with kInterrupted.
  [[nodiscard]] bool interrupted() const {
    return interrupt_ != nullptr && interrupt_->load(std::memory_order_relaxed) != 0;
  }

  /// The run's wall-clock deadline: simulation.max_wall_seconds after `start`, or never.
  [[nodiscard]] std::chrono::steady_clock::time_point wall_deadline(
      std::chrono::steady_clock::time_point start) const;

 private:
  RunContext() = default;

  Scene scene_;
  std::shared_ptr<const PlannerRegistry> planners_;
  std::shared_ptr<const SoftBodyModel> model_;
  std::shared_ptr<const ObstacleField> field_;
  std::shared_ptr<const MovingObstacles> moving_;
  std::unique_ptr<Simulator> sim_;
  RunClock clock_;
  const std::atomic<int>* interrupt_ = nullptr;
  std::vector<std::string> warnings_;
  std::shared_ptr<const StableStepEstimate> stable_step_;
};

}  // namespace softplan::run
