#pragma once
// Backward Euler by Newton's method on the step's incremental potential (docs/simulator.md,
// "Integrators"). With y = x0 + dt·v0 and the unknown end positions x (v1 = (x − x0)/dt), one step
// minimises, in units of dt²·J,
//   Φ(x) = ½ Σ m_i |x_i − y_i|² + ½ dt·drag Σ m_i |x_i − x0_i|²
//          + dt² [U(x) − Σ (f_i + m_i g)·x_i] + ½ dt Σ_s c_s (û_s·(Δx_i − Δx_j))²,
// U = springs' ½k(L − L0)² + gas −nRT ln V + a volumetric body's Σ V0 Ψ(F) (its elements'
// Kelvin–Voigt damping is a dissipation potential like the springs', with F frozen at x0:
// sim/native/elastic_kernels.hpp) + the repulsion field's ½k(margin − d)², f the
// followers' external forces, Δx = x − x0 and û_s each spring's axis at x0 (the damping is
// linear in the velocity with the axes of the step's start, as in Baraff & Witkin 1998). ∇Φ = 0
// is exactly M(v1 − v0) = dt·F(x, v1). Each Newton iteration solves H δ = −∇Φ with
//   H = (1 + dt·drag) M + dt² K(x) + dt D,
// K the springs' stiffness with the transverse term clamped for compressed springs (definite), the
// elements' definite stiffness (corotated R K0 Rᵀ, Neo-Hookean projected), the
// gas law's Jacobian (its rank-one part nRT/V² ∇V∇Vᵀ applied exactly, its P ∂²V/∂x² part kept
// while the factor stays definite), and the repulsion's k n̂n̂ᵀ; then a backtracking line search
// on Φ. For the original report's valence rule or ellipsoid volume the force is not a gradient:
// the same Jacobian is an approximation and the line search is on ‖∇Φ‖ instead.
//
// Converged when every node's velocity residual |∇Φ_i| / (m_i dt) (m/s: the error of v1) is at
// most the tolerance. The step reports Newton and linear-solver iterations, the residual, and
// whether it converged; an unconverged step is the caller's to retry or fail, never silent.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/native/block_hessian.hpp"
#include "sim/native/contacts.hpp"
#include "sim/native/linear_solver.hpp"
#include "sim/soft_body_model.hpp"
#include "sim/worker_pool.hpp"

namespace softplan::native {

struct ImplicitSettings {
  Vec3 gravity;
  double drag = 0.0;               // 1/s
  int newton_iterations = 50;      // cap per step
  double newton_tolerance = 1e-5;  // m/s, velocity residual
  int linear_iterations = 500;     // CG cap per Newton iteration
  double linear_tolerance = 1e-3;  // relative residual of each linear solve (inexact Newton)
};

struct ImplicitStepStats {
  int newton_iterations = 0;
  int linear_iterations = 0;     // summed over the Newton iterations
  double residual = 0.0;         // m/s, the final velocity residual
  double linear_residual = 0.0;  // the largest relative residual a linear solve ended with
  int factorizations = 0;        // Cholesky factorisations this step
  bool converged = false;
};

class ImplicitEulerSolver {
 public:
  // `pool` (or null: serial) runs the Hessian's spring blocks and the CG kernels over fixed
  // blocks (bit-identical at any thread count); it must outlive the solver.
  ImplicitEulerSolver(const SoftBodyModel& model, Preconditioner preconditioner,
                      WorkerPool* pool = nullptr);

  // One step from (x0, v0) into (x1, v1). `external` (#V, N, or empty) acts over the whole step;
  // `repulsion` (or null) is the contact-free field; `planes` the obstacles the step can reach,
  // linearised (contact mode; each a one-sided penalty ½ k_c max(0, offset − n̂·x)² with
  // k_c = kContactPenalty·m_i/dt², so the solve does not drive nodes through what the contact
  // stage would push them back out of); `driven_node` (or −1) moves with `driven_velocity` (its
  // unknowns are pinned).
  static constexpr double kContactPenalty = 1e4;
  ImplicitStepStats step(const SoftBodyModel& model, const ImplicitSettings& settings, double dt,
                         std::span<const Vec3> x0, std::span<const Vec3> v0,
                         std::span<const Vec3> external, ContactResolver* repulsion,
                         std::span<const ContactResolver::ContactPlane> planes,
                         std::int32_t driven_node, const Vec3& driven_velocity, std::span<Vec3> x1,
                         std::span<Vec3> v1);

  [[nodiscard]] Preconditioner preconditioner() const { return linear_.preconditioner(); }

 private:
  struct Problem;  // the step's constants (implicit_euler.cpp)
  // Φ(x) and, when `gradient`, ∇Φ(x) (3#V) into gradient_; +inf where V ≤ 0.
  double evaluate(const Problem& problem, const Eigen::VectorXd& x, bool gradient);
  void assemble(const Problem& problem, const Eigen::VectorXd& x, bool volume_hessian);
  [[nodiscard]] double velocity_residual(const Problem& problem) const;
  // Adds the springs' damping along the step's start axes to `phi` (and its gradient).
  void add_damping(const Problem& problem, bool gradient, double& phi);
  // A volumetric body's Kelvin–Voigt damping (F at the step's start) into `phi` and its gradient.
  void add_element_damping(const Problem& problem, bool gradient, double& phi);
  // Every spring's and bending spring's 3×3 block of H at positions_ into spring_blocks_ (over
  // fixed blocks of springs on pool_), then scattered in spring order.
  void assemble_springs(const Problem& problem);
  // The elements' blocks of H at positions_.
  void assemble_elements(const Problem& problem);
  // axes_: every spring's unit axis at the step's start.
  void set_axes(const Problem& problem);
  // One Newton system at x_ solved into delta_; its counts go into `stats`.
  LinearSolveStats newton_direction(const Problem& problem, ImplicitStepStats& stats);
  // Backtracking from x_ along delta_; true when a point was accepted (x_, gradient_, `phi`).
  bool line_search(const Problem& problem, double slope, double& phi);
  // x1, v1 from the last iterate, the driven node's prescribed motion and the momentum fix.
  void finish_step(const Problem& problem, bool converged, const Vec3& driven_velocity,
                   std::span<Vec3> x1, std::span<Vec3> v1);

  // −P ∂²V/∂x² is in the Jacobian until a solve finds it indefinite; then it stays out for the
  // rest of the run (or until reset()): trying it again every step would cost a second
  // factorisation each time.
  bool volume_hessian_ = true;
  WorkerPool* pool_ = nullptr;
  BlockHessian hessian_;
  LinearSolver linear_;
  std::vector<Vec3> axes_;             // #S + #B: spring axes at x0 (the damping's)
  std::vector<Block3> spring_blocks_;  // #S + #B: each spring's block of H
  std::vector<Vec3> positions_;        // #V scratch: x as Vec3
  std::vector<Vec3> forces_;           // #V scratch
  std::vector<Vec3> volume_gradient_;
  std::vector<Vec3> rates_;                  // #V scratch: Δx/dt for the element damping
  std::vector<Vec3> damping_forces_;         // #V scratch
  std::vector<Vec3> previous_acceleration_;  // #V, m/s²: the last converged step's (v1 − v0)/dt
  bool has_previous_acceleration_ = false;
  std::vector<ContactResolver::RepulsionTerm> repulsion_terms_;
  Eigen::VectorXd gradient_, trial_gradient_, x_, trial_, delta_, volume_gradient_flat_, rhs_;
  double pressure_ = 0.0;  // Pa at the last evaluation
  double volume_ = 0.0;    // m³ at the last evaluation
};

}  // namespace softplan::native
