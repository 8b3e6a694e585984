#pragma once
// The native backend: a data-oriented pressure soft body (Matyka 2003; docs/simulator.md). State
// is a handful of flat #V arrays; one step is a fixed list of named stages, each timed into
// StepStats:
//   clear_forces → external → gravity → springs → bending → pressure → elastic → integrate →
//   contacts → guard.
// `elastic` is a volumetric body's FEM forces (sim/native/elastic_kernels.hpp); it does nothing for
// a pressure body, and springs and pressure do nothing for a volumetric one (no springs, no gas).
// Integrators: semi-implicit (symplectic) Euler, classic RK4, linearised backward Euler. RK4 and
// backward Euler evaluate further forces inside the `integrate` stage. Nothing allocates per step.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/native/contacts.hpp"
#include "sim/native/force_kernels.hpp"
#include "sim/native/implicit_euler.hpp"
#include "sim/soft_body_model.hpp"
#include "sim/worker_pool.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::native {

// What the native backend takes from a scene.
struct NativeSettings {
  Vec3 gravity{0.0, -9.81, 0.0};  // m/s²
  double drag = 0.0;              // 1/s
  Integrator integrator = Integrator::kSemiImplicitEuler;
  ContactMode contact_mode = ContactMode::kContact;
  ContactSettings contacts;
  double max_speed = 200.0;  // m/s
  double max_volume_ratio = 100.0;
  int newton_iterations = 50;
  double newton_tolerance = 1e-5;  // m/s
  LinearSolverKind linear_solver = LinearSolverKind::kAuto;
  int cg_iterations = 500;
  double cg_tolerance = 1e-3;
  // dt: auto: the stable step is re-estimated as the body deforms and a step that the current
  // estimate does not allow is taken in sub-steps (docs/simulator.md, "dt: auto").
  bool dt_auto = false;
  SimulationSettings simulation;  // for the re-estimate (damping, drag, contact stiffness)
  Vec3 initial_velocity;          // m/s, every node
  // simulation.threads: 0 (auto) or a count; the simulator resolves it for its body's size
  // (resolve_threads) and owns the pool its stages share.
  int threads = 0;
  // The scene's moving obstacles (null or empty when none move), on the simulator's clock: the
  // run's one set, shared with its monitor (make_native_simulator sets it).
  std::shared_ptr<const MovingObstacles> moving;

  static NativeSettings from_scene(const Scene& scene);
};

// The preconditioner `kind` means for a body of `nodes` nodes (kAuto: by size, docs/performance.md
// "Implicit Euler").
// kAuto: conjugate gradients with the Jacobi preconditioner while the system is only moderately
// stiff (the ratio below at most kJacobiMaxStiffnessRatio: it then converges in tens of
// iterations, each far cheaper than a factorisation), else the kept Cholesky factor up to
// kCholeskyMaxNodes nodes (above that its fill and factorisation time grow too large); figures in
// docs/performance.md, "Implicit Euler". A volumetric body keeps Jacobi CG up to the higher ratio
// kJacobiMaxStiffnessRatioVolumetric (its tet lattice's factor fills in far more; figures in
// docs/simulator.md, "Volumetric bodies (FEM)").
inline constexpr std::size_t kCholeskyMaxNodes = 4000;
inline constexpr double kJacobiMaxStiffnessRatio = 2000.0;
inline constexpr double kJacobiMaxStiffnessRatioVolumetric = 1e4;
// max over nodes of dt²·(2 Σ k of its springs)/m: how far the stiffness outweighs the inertia in
// the system matrix (its Gershgorin bound relative to the mass).
[[nodiscard]] double implicit_stiffness_ratio(const SoftBodyModel& model, double dt);
[[nodiscard]] Preconditioner preconditioner_for(LinearSolverKind kind, const SoftBodyModel& model,
                                                double dt);

class NativeSimulator final : public Simulator {
 public:
  NativeSimulator(std::shared_ptr<const SoftBodyModel> model, const NativeSettings& settings,
                  std::shared_ptr<const ObstacleField> field);

  [[nodiscard]] std::string_view backend_name() const override { return "native"; }
  [[nodiscard]] const SoftBodyModel& model() const override { return model_; }
  const SimStatus& step(double dt) override;
  [[nodiscard]] std::span<const Vec3> positions() const override { return state_.positions; }
  [[nodiscard]] std::span<const Vec3> velocities() const override { return state_.velocities; }
  [[nodiscard]] double time() const override { return state_.time; }
  [[nodiscard]] std::int64_t step_count() const override { return state_.step; }
  void set_external_forces(std::span<const Vec3> forces) override;
  void drive_node(std::int32_t node, const Vec3& target, const Vec3& velocity) override;
  void release_driven_node() override;
  [[nodiscard]] SimSnapshot snapshot() const override;
  [[nodiscard]] SnapshotCheck restore(const SimSnapshot& snapshot) override;
  // The stats of the last step; max_spring_strain and kinetic_energy are evaluated here, on first
  // read after a step (the same values as eager evaluation; not safe for concurrent readers).
  [[nodiscard]] const StepStats& last_stats() const override;
  [[nodiscard]] const SimStatus& status() const override { return status_; }
  [[nodiscard]] int threads() const override { return pool_->threads(); }

  [[nodiscard]] const NativeSettings& settings() const { return settings_; }
  [[nodiscard]] std::uint64_t fingerprint() const { return model_fingerprint_; }

  // @name The soft world's coupling (NativeWorld): after a step it corrects the state in place
  // through these and then calls coupled_changed(), which brings the step's stats (volume,
  // pressure, energy, strain) to the corrected state.
  // @{
  [[nodiscard]] std::span<Vec3> coupled_positions() { return state_.positions; }
  [[nodiscard]] std::span<Vec3> coupled_velocities() { return state_.velocities; }
  void coupled_changed();
  [[nodiscard]] std::int32_t driven_node() const { return driven_.node; }
  // @}

 private:
  enum Stage : int {
    kClearForces,
    kExternal,
    kGravity,
    kSprings,
    kBending,
    kPressure,
    kElastic,
    kIntegrate,
    kContacts,
    kGuard,
    kStageCount
  };
  static constexpr std::array<std::string_view, kStageCount> kStageNames{
      "clear_forces", "external", "gravity",   "springs",  "bending",
      "pressure",     "elastic",  "integrate", "contacts", "guard"};

  static constexpr int kMaxSubsteps = 1024;        // per step, retries included
  static constexpr int kMaxAutoSubsteps = 64;      // dt: auto's re-estimate alone
  static constexpr int kSolverHalvings = 4;        // retries of an unconverged implicit solve
  static constexpr double kSubstepFraction = 0.9;  // of the current stable step, at most
  static constexpr std::int64_t kReestimateSteps = 100;
  static constexpr double kReestimateVolumeChange = 0.05;  // of V0
  static constexpr int kColdIterations = 60;               // power iterations of the first estimate
  static constexpr int kWarmIterations = 8;                // of a re-estimate (warm-started)

  struct Driven {
    std::int32_t node = -1;
    Vec3 position;  // where the node is at the start of the next step, m
    Vec3 velocity;  // m/s
  };

  // All forces F(x, v) into `forces` (used by the RK4 stages; the step itself runs the same
  // kernels stage by stage).
  void evaluate_forces(std::span<const Vec3> x, std::span<const Vec3> v, std::span<Vec3> forces);
  void integrate_semi_implicit(double dt);
  void integrate_rk4(double dt);
  // False (status_ set, next_* unusable) when the Newton solve did not converge.
  bool integrate_implicit(double dt, std::int64_t step_number);
  // One step of h through every stage; false (status_ set, the state rolled back to its start)
  // on trouble.
  bool advance(double h, std::int64_t step_number);
  // When each stage of a step began (and, last, when the step ended).
  using StageMarks = std::array<std::chrono::steady_clock::time_point, kStageCount + 1>;
  // advance()'s force stages, from clearing the forces to the pressure, each marked in `marks`;
  // returns the repulsion's contacts (none in contact mode).
  ContactCounts add_step_forces(StageMarks& marks);
  // add_step_forces' springs, bending, pressure and elastic stages (explicit integrators only).
  void add_spring_stages(std::span<const Vec3> x, std::span<const Vec3> v, StageMarks& marks);
  // advance()'s integrator stage into next_*; false when the implicit solve failed.
  bool integrate(double h, std::int64_t step_number);
  // Sub-steps the current stable-step estimate asks of a step of dt (dt: auto; else 1).
  int planned_substeps(double dt);
  // Whether the failure just seen may be retried in twice the sub-steps (`substeps` now).
  [[nodiscard]] bool may_retry(int substeps, int retries) const;
  // Checks the integrated state in next_*; fills stats_. False (and status_ set) on trouble.
  bool guard(std::int64_t step_number);
  // A volumetric body's elements at the integrated state: false (status_ set) when one has
  // det F ≤ kMinElementVolumeRatio.
  bool elements_healthy(std::int64_t step_number);
  static constexpr double kMinElementVolumeRatio = 0.0;
  void refresh_stats();
  // Puts the pinned nodes of the integrated state (next_*) back where they started, at rest.
  void hold_pinned();
  void mark_unstable(std::int64_t step_number, std::int32_t node, std::string quantity,
                     double value, const std::string& message);

  std::shared_ptr<const SoftBodyModel> shared_model_;  // the run's constant model, not a copy
  const SoftBodyModel& model_;
  std::uint64_t model_fingerprint_;
  NativeSettings settings_;
  std::shared_ptr<const ObstacleField> field_;  // the run's one field; the resolver points into it
  ContactResolver contacts_;
  // The step's threads (settings_.threads resolved); every parallel stage splits its work into
  // fixed blocks, so the result does not depend on the count (sim/worker_pool.hpp).
  std::unique_ptr<WorkerPool> pool_;
  double substep_time_ = 0.0;  // s, the clock at the start of the sub-step advance() takes
  std::unique_ptr<ImplicitEulerSolver> implicit_;  // the implicit integrator only
  SpringKernel springs_;                           // model_.springs' kernel
  SpringKernel bending_springs_;                   // model_.bending_springs' kernel
  PressureKernel pressure_;                        // model_.faces' volume and pressure kernel
  NodeColumns x_columns_, v_columns_;              // the force stages' x and v as columns
  // The guard's per-block partials (sums of |v|² and of the coordinates, the fastest node),
  // combined in block order.
  struct GuardPartial {
    double speed_sum = 0.0;
    double position_sum = 0.0;
    double max_speed_sq = 0.0;
    std::int32_t fastest = -1;
  };
  std::vector<GuardPartial> guard_partials_;
  SimState state_;
  // The integrator writes next_*; after the step they are swapped with state_, so next_* hold the
  // start-of-step state (continuous contacts sweep from it; the guard rolls back to it).
  std::vector<Vec3> next_positions_;
  std::vector<Vec3> next_velocities_;
  std::vector<Vec3> forces_;
  std::vector<Vec3> external_;
  bool external_pending_ = false;
  Driven driven_;
  // Volume of state_.positions, valid until the positions change outside a step (restore, drive).
  double cached_volume_ = 0.0;
  bool volume_valid_ = false;
  // RK4 scratch: stage state, stage forces.
  std::vector<Vec3> stage_positions_;
  std::vector<Vec3> stage_velocities_;
  std::vector<Vec3> stage_forces_;
  // dt: auto's re-estimate: the power iteration's warm start, the current stable step and the
  // state it was estimated at.
  std::vector<Vec3> mode_;
  double stable_dt_ = 0.0;
  double estimate_volume_ratio_ = 1.0;
  std::int64_t estimate_step_ = 0;
  // The start of a step taken in sub-steps (a retry starts from it).
  std::vector<Vec3> start_positions_;
  std::vector<Vec3> start_velocities_;
  bool solver_failed_ = false;
  std::vector<ContactResolver::ContactPlane>
      contact_planes_;  // implicit, contact mode  // the last failure was an unconverged solve
  mutable StepStats stats_;
  mutable bool strain_pending_ = false;   // stats_.max_spring_strain is not yet of this state
  mutable bool kinetic_pending_ = false;  // stats_.kinetic_energy is not yet of this state
  SimStatus status_;
};

}  // namespace softplan::native
