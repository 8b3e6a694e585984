#pragma once
/// @file
/// What one step reports: physical quantities for monitoring and the time spent per named stage.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace softplan {

/// The wall time one named stage of a step took.
struct StageTime {
  std::string_view name;  ///< static string owned by the backend ("springs", "pressure", ...)
  double seconds = 0.0;   ///< wall time, s
};

/// What one step reports (Simulator::last_stats): volume, pressure, strain, energy, contacts,
/// penetration, the implicit solver's effort, sub-steps and the time per stage.
struct StepStats {
  double volume = 0.0;                  ///< m³, by the model's volume method
  double volume_ratio = 1.0;            ///< V / V0 (V0: the rest volume)
  double pressure = 0.0;                ///< Pa, nRT / V
  double max_spring_strain = 0.0;       ///< max over structural springs of (L − L0)/L0
  double kinetic_energy = 0.0;          ///< J, Σ ½ m v² over the nodes
  std::int32_t contact_count = 0;       ///< node-obstacle contacts this step
  std::int32_t edge_contact_count = 0;  ///< edge-edge contacts this step
  double max_penetration = 0.0;         ///< m, deepest node inside an obstacle after the step
  /// @name Implicit solver
  /// Implicit integrator: linear-solver (CG) iterations summed over the step's Newton iterations,
  /// the Newton iterations, the final velocity residual (m/s) and the largest relative residual a
  /// linear solve ended with.
  /// @{
  std::int32_t solver_iterations = 0;  ///< CG iterations summed over the Newton iterations
  std::int32_t newton_iterations = 0;  ///< Newton iterations of the step (0: explicit)
  double solver_residual = 0.0;        ///< m/s, the final velocity residual
  double linear_residual = 0.0;        ///< the largest relative residual a linear solve ended with
  /// @}
  /// @name Sub-steps
  /// Sub-steps the backend took for this step (Bullet's travel bound; native: dt: auto's
  /// re-estimate or a retry), and the retries (native: an unconverged implicit solve, retried from
  /// the step's start in twice the sub-steps, at most 4 times).
  /// @{
  std::int32_t substeps = 1;  ///< sub-steps the step was split into (1: not split)
  std::int32_t retries = 0;   ///< native: retries after an unconverged implicit solve (at most 4)
  /// @}
  std::vector<StageTime> stages;  ///< in execution order
  /// Native, with soft obstacles: the body's nodes in contact with a soft obstacle's surface this
  /// step (also counted in contact_count).
  std::int32_t soft_contact_count = 0;
};

/// Whether a simulator can go on (SimStatus::code).
enum class SimStatusCode { kOk, kUnstable };
/// @var SimStatusCode::kOk
/// The state is finite and within the guards; steps proceed.
//
/// @var SimStatusCode::kUnstable
/// A guard tripped (non-finite value, simulation.max_speed, simulation.max_volume_ratio or
/// runaway energy); the simulator refuses steps until restore().

/// Numerical trouble is a status, never an exception. Once unstable a simulator stays unstable
/// and refuses further steps until restore().
struct SimStatus {
  SimStatusCode code = SimStatusCode::kOk;  ///< kOk, or kUnstable once a guard has tripped
  std::int64_t step = 0;                    ///< the step in which it was detected
  std::int32_t node = -1;                   ///< the worst node, -1 if not node-specific
  std::string quantity;  ///< "position", "velocity", "speed", "volume_ratio", "energy"
  double value = 0.0;    ///< the offending value (may be NaN/inf)
  std::string message;   ///< one human-readable sentence

  /// Whether the simulator is stable (code is kOk).
  [[nodiscard]] bool ok() const { return code == SimStatusCode::kOk; }
};

}  // namespace softplan
