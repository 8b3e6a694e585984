#pragma once
/// @file
/// What one step reports: physical quantities for monitoring and the time spent per named stage.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace softplan {

struct StageTime {
  std::string_view name;  ///< static string owned by the backend ("springs", "pressure", ...)
  double seconds = 0.0;
};

struct StepStats {
  double volume = 0.0;                  ///< m³, by the model's volume method
  double volume_ratio = 1.0;            ///< V / V0
  double pressure = 0.0;                ///< Pa, nRT / V
  double max_spring_strain = 0.0;       ///< max over structural springs of (L − L0)/L0
  double kinetic_energy = 0.0;          ///< J
  std::int32_t contact_count = 0;       ///< node-obstacle contacts this step
  std::int32_t edge_contact_count = 0;  ///< edge-edge contacts this step
  double max_penetration = 0.0;         ///< m, deepest node inside an obstacle after the step
  /// Implicit integrator: linear-solver (CG) iterations summed over the step's Newton iterations,
  /// the Newton iterations, the final velocity residual (m/s) and the largest relative residual a
  /// linear solve ended with.
  std::int32_t solver_iterations = 0;
  std::int32_t newton_iterations = 0;
  double solver_residual = 0.0;
  double linear_residual = 0.0;
  /// Sub-steps the backend took for this step (Bullet's travel bound; native: dt: auto's
  /// re-estimate or a retry), and the retries (native: an unconverged implicit solve, retried from
  /// the step's start in twice the sub-steps, at most 4 times).
  std::int32_t substeps = 1;
  std::int32_t retries = 0;
  std::vector<StageTime> stages;  ///< in execution order
};

enum class SimStatusCode { kOk, kUnstable };

/// Numerical trouble is a status, never an exception. Once unstable a simulator stays unstable
/// and refuses further steps until restore().
struct SimStatus {
  SimStatusCode code = SimStatusCode::kOk;
  std::int64_t step = 0;   ///< the step in which it was detected
  std::int32_t node = -1;  ///< the worst node, -1 if not node-specific
  std::string quantity;    ///< "position", "velocity", "speed", "volume_ratio", "energy"
  double value = 0.0;      ///< the offending value (may be NaN/inf)
  std::string message;     ///< one human-readable sentence

  [[nodiscard]] bool ok() const { return code == SimStatusCode::kOk; }
};

}  // namespace softplan
