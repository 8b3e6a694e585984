#pragma once
// Linearised backward Euler (Baraff & Witkin 1998; docs/simulator.md, "Integrators"):
//   (M − dt² ∂F/∂x − dt ∂F/∂v) Δv = dt (F + dt ∂F/∂x v),  v += Δv,  x += dt v,
// solved matrix-free by conjugate gradients. ∂F/∂x holds the springs' 3×3 blocks (transverse term
// clamped at zero for compressed springs, so the blocks stay definite) and the exact-volume
// pressure Jacobian: P ∂²V/∂x² (local, per face) plus the rank-one P'(V) ∇V ∇Vᵀ (applied in O(n)).
// ∂F/∂v holds the spring damping −c ûûᵀ and the global drag −drag·M.
//
// Gravity is split off analytically: translations are in the null space of both Jacobians, so
// the uniform part of the right-hand side, dt·M·g, has the exact solution dt·g / (1 + dt·drag).
// CG then only sees internal and external forces; with equal masses its iterates keep Σ Δv = 0
// in exact arithmetic, so momentum is conserved to rounding (not to the CG tolerance).

#include <cstdint>
#include <span>
#include <vector>

#include "softplan/sim/soft_body_model.hpp"

namespace softplan::native {

struct ImplicitSettings {
  Vec3 gravity;
  double drag = 0.0;
  int cg_iterations = 100;
  double cg_tolerance = 1e-8;
};

class ImplicitEulerSolver {
 public:
  explicit ImplicitEulerSolver(const SoftBodyModel& model);

  // One step from (x0, v0) with forces f0 = F(x0, v0) (N, gravity included) into (x1, v1).
  // `driven_node` (or −1) keeps its velocity v0 (its row is filtered out of the system).
  // Returns the number of CG iterations used.
  int step(const SoftBodyModel& model, const ImplicitSettings& settings, double dt,
           std::span<const Vec3> x0, std::span<const Vec3> v0, std::span<const Vec3> f0,
           std::int32_t driven_node, std::span<Vec3> x1, std::span<Vec3> v1);

 private:
  struct SpringFrame {
    Vec3 axis;          // û
    double transverse;  // max(0, 1 − L0/L)
  };
  void prepare(const SoftBodyModel& model, std::span<const Vec3> x);
  // out = A p (the system matrix applied to p), driven node filtered.
  void apply(const SoftBodyModel& model, const ImplicitSettings& settings, double dt,
             std::span<const Vec3> x, std::span<const Vec3> p, std::int32_t driven_node,
             std::span<Vec3> out) const;
  // out += scale · (∂F/∂x) p, the springs' and pressure's stiffness.
  void add_stiffness_product(const SoftBodyModel& model, std::span<const Vec3> x,
                             std::span<const Vec3> p, double scale, std::span<Vec3> out) const;

  std::vector<SpringFrame> spring_frames_;
  std::vector<SpringFrame> bending_frames_;
  std::vector<Vec3> gradient_;  // ∇V
  std::vector<Vec3> rhs_;
  std::vector<Vec3> solution_;
  std::vector<Vec3> residual_;
  std::vector<Vec3> direction_;
  std::vector<Vec3> product_;
  double pressure_ = 0.0;
  double pressure_slope_ = 0.0;  // dP/dV, Pa/m³
};

}  // namespace softplan::native
