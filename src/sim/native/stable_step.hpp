#pragma once
// The stable time step of a body, estimated from its model (docs/simulator.md, "dt: auto").
// An explicit integrator is stable while dt·ω_max stays inside its stability region, ω_max² the
// largest eigenvalue of M⁻¹K: K is the stiffness of the springs (the transverse term of stretched
// springs included), of the gas (nRT/V² ∇V∇Vᵀ − P ∂²V/∂x²) and of the repulsion field (its
// stiffness at every node, since any node may enter it). ω_max comes from power iterations on
// M^(−1/2) K M^(−1/2). The damped limits for the mode x'' + γx' + ω²x = 0, with
// γ = ω² max_s(c_s/k_s) + drag and ζ = γ/(2ω):
//   semi-implicit Euler (and Bullet, whose links are stepped the same way): 2(√(ζ² + 1) − ζ)/ω;
//   RK4: 2√2 (√(ζ² + 1) − ζ)/ω (its imaginary-axis limit, damped the same way: an approximation);
//   backward Euler: none; `dt: auto` takes min(kImplicitMaxDt, kImplicitExplicitRatio × the
//   semi-implicit limit), a resolution choice (modes with ω·dt ≫ 1 are damped away), not a
//   stability bound.
// Units: SI (positions m, ω rad/s, dt s).

#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "sim/soft_body_model.hpp"
#include "softplan/base/diagnostic.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

inline constexpr double kImplicitMaxDt = 0.01;          // s
inline constexpr double kImplicitExplicitRatio = 25.0;  // × the semi-implicit limit

struct StableStepEstimate {
  double omega_max = 0.0;     // rad/s
  double damping_rate = 0.0;  // γ, 1/s, of that mode
  // s: the integrator's limit for that mode (infinity for backward Euler).
  double stable_dt = std::numeric_limits<double>::infinity();
  double semi_implicit_dt = std::numeric_limits<double>::infinity();  // s, for reference
  double dt = 0.0;  // s, what `dt: auto` takes (safety × stable_dt, or the implicit rule)
  int iterations = 0;
};

// ω_max² (1/s²) at positions `x` (#V by 3) by `iterations` power iterations from `vector` (#V;
// all zero: a fixed alternating start), which is left holding the last iterate (a warm start for
// the next call). `contact_stiffness` (N/m) is added at every node.
[[nodiscard]] double largest_stiffness_eigenvalue(const SoftBodyModel& model,
                                                  std::span<const Vec3> x, double contact_stiffness,
                                                  std::span<Vec3> vector, int iterations);

// The damped stability limits for a mode of ω (rad/s) and damping rate γ (1/s).
[[nodiscard]] double semi_implicit_limit(double omega, double gamma);
[[nodiscard]] double rk4_limit(double omega, double gamma);

// The estimate for `integrator` at positions x with the scene's damping, drag, contact mode and
// dt_safety.
[[nodiscard]] StableStepEstimate estimate_stable_step(const SoftBodyModel& model,
                                                      const SimulationSettings& simulation,
                                                      std::span<const Vec3> x,
                                                      std::span<Vec3> vector, int iterations);

// `simulation.dt: auto`: sets scene.simulation.dt to the estimate at the model's rest shape
// (kAutoDtIterations cold power iterations), at most max_time, keeps the estimate in `estimate`
// and adds a notice saying what it chose. An error, located at simulation.dt, when that step
// makes more than kMaxSimulationSteps steps of max_time. Every path that runs a scene with
// dt: auto calls this once its model is built (run::RunContext::create does).
inline constexpr int kAutoDtIterations = 60;
[[nodiscard]] std::optional<Diagnostic> resolve_auto_dt(
    Scene& scene, const SoftBodyModel& model, std::vector<Diagnostic>& notices,
    std::optional<StableStepEstimate>& estimate);

// The scene with dt: auto resolved (its own model built for the estimate); unchanged when dt was
// given. For callers that build a simulator from a scene without a run::RunContext.
[[nodiscard]] Result<Scene> resolve_scene_dt(Scene scene);

}  // namespace softplan
