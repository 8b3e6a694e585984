#include "sim/native/implicit_euler.hpp"

#include <algorithm>
#include <cmath>

#include "sim/native/force_kernels.hpp"

namespace softplan::native {
namespace {

double dot_all(std::span<const Vec3> a, std::span<const Vec3> b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += dot(a[i], b[i]);
  return sum;
}

}  // namespace

ImplicitEulerSolver::ImplicitEulerSolver(const SoftBodyModel& model) {
  const std::size_t n = model.node_count();
  spring_frames_.resize(model.springs.size());
  bending_frames_.resize(model.bending_springs.size());
  gradient_.resize(n);
  rhs_.resize(n);
  solution_.resize(n);
  residual_.resize(n);
  direction_.resize(n);
  product_.resize(n);
}

void ImplicitEulerSolver::prepare(const SoftBodyModel& model, std::span<const Vec3> x) {
  const auto frames_of = [&](const std::vector<Spring>& springs, std::vector<SpringFrame>& out) {
    for (std::size_t s = 0; s < springs.size(); ++s) {
      const Vec3 d = x[springs[s].i] - x[springs[s].j];
      const double length = norm(d);
      if (!(length > 0.0)) {
        out[s] = {Vec3{}, 0.0};
        continue;
      }
      out[s] = {d * (1.0 / length), std::max(0.0, 1.0 - springs[s].rest_length / length)};
    }
  };
  frames_of(model.springs, spring_frames_);
  frames_of(model.bending_springs, bending_frames_);
  volume_gradient(x, model.faces, gradient_);
  // The Jacobian of the exact-volume gas law; for the original report's ellipsoid volume or valence
  // rule it is an approximation, which changes the step's accuracy, not its fixed points.
  const double volume = exact_volume(x, model.faces);
  pressure_ = volume != 0.0 ? model.gas_amount / volume : 0.0;
  pressure_slope_ = volume != 0.0 ? -pressure_ / volume : 0.0;
}

void ImplicitEulerSolver::add_stiffness_product(const SoftBodyModel& model, std::span<const Vec3> x,
                                                std::span<const Vec3> p, double scale,
                                                std::span<Vec3> out) const {
  // Springs: (K p)_i = −k [û(û·δ) + τ(δ − û(û·δ))] with δ = p_i − p_j, and −(K p)_i at j.
  const auto springs_of = [&](const std::vector<Spring>& springs,
                              const std::vector<SpringFrame>& frames) {
    for (std::size_t s = 0; s < springs.size(); ++s) {
      const Spring& spring = springs[s];
      const Vec3 delta = p[spring.i] - p[spring.j];
      const Vec3& u = frames[s].axis;
      const Vec3 axial = u * dot(u, delta);
      const Vec3 term =
          (axial + (delta - axial) * frames[s].transverse) * (-spring.stiffness * scale);
      out[spring.i] += term;
      out[spring.j] -= term;
    }
  };
  springs_of(model.springs, spring_frames_);
  springs_of(model.bending_springs, bending_frames_);
  if (model.gas_amount == 0.0) return;
  // Pressure F_i = P(V) ∇_i V: (K p)_i = P'(V) ∇_i V (∇V·p) + P (∂²V/∂x² p)_i.
  const double coupling = scale * pressure_slope_ * dot_all(gradient_, p);
  for (std::size_t i = 0; i < p.size(); ++i) out[i] += gradient_[i] * coupling;
  // The Hessian part per face: the derivative of volume_gradient's face term (1/6)(b − a) × (c − a)
  // along p, given to each of the face's vertices.
  const double face_scale = scale * pressure_ / 6.0;
  for (const Face& f : model.faces) {
    const Vec3& a = x[f[0]];
    const Vec3& pa = p[f[0]];
    const Vec3 term =
        (cross(p[f[1]] - pa, x[f[2]] - a) + cross(x[f[1]] - a, p[f[2]] - pa)) * face_scale;
    out[f[0]] += term;
    out[f[1]] += term;
    out[f[2]] += term;
  }
}

void ImplicitEulerSolver::apply(const SoftBodyModel& model, const ImplicitSettings& settings,
                                double dt, std::span<const Vec3> x, std::span<const Vec3> p,
                                std::int32_t driven_node, std::span<Vec3> out) const {
  // A p = (1 + dt·drag) M p − dt² K p − dt D p, with D p = −c û(û·δ) per spring.
  const std::size_t n = p.size();
  const double diagonal_scale = 1.0 + dt * settings.drag;
  for (std::size_t i = 0; i < n; ++i) out[i] = p[i] * (model.masses[i] * diagonal_scale);
  add_stiffness_product(model, x, p, -dt * dt, out);
  const auto damping_of = [&](const std::vector<Spring>& springs,
                              const std::vector<SpringFrame>& frames) {
    for (std::size_t s = 0; s < springs.size(); ++s) {
      const Spring& spring = springs[s];
      if (spring.damping == 0.0) continue;
      const Vec3& u = frames[s].axis;
      const Vec3 term = u * (dt * spring.damping * dot(u, p[spring.i] - p[spring.j]));
      out[spring.i] += term;
      out[spring.j] -= term;
    }
  };
  damping_of(model.springs, spring_frames_);
  damping_of(model.bending_springs, bending_frames_);
  if (driven_node >= 0) out[driven_node] = Vec3{};
}

int ImplicitEulerSolver::step(const SoftBodyModel& model, const ImplicitSettings& settings,
                              double dt, std::span<const Vec3> x0, std::span<const Vec3> v0,
                              std::span<const Vec3> f0, std::int32_t driven_node,
                              std::span<Vec3> x1, std::span<Vec3> v1) {
  const std::size_t n = x0.size();
  prepare(model, x0);
  // rhs = dt (F − M g) + dt² K v0 (gravity is solved analytically below).
  for (std::size_t i = 0; i < n; ++i) {
    rhs_[i] = (f0[i] - settings.gravity * model.masses[i]) * dt;
  }
  add_stiffness_product(model, x0, v0, dt * dt, rhs_);
  if (driven_node >= 0) rhs_[driven_node] = Vec3{};

  // Conjugate gradients from Δv = 0.
  for (std::size_t i = 0; i < n; ++i) {
    solution_[i] = Vec3{};
    residual_[i] = rhs_[i];
    direction_[i] = rhs_[i];
  }
  double rr = dot_all(residual_, residual_);
  const double threshold = settings.cg_tolerance * settings.cg_tolerance * rr;
  int iterations = 0;
  while (rr > threshold && iterations < settings.cg_iterations) {
    apply(model, settings, dt, x0, direction_, driven_node, product_);
    const double curvature = dot_all(direction_, product_);
    if (!(curvature > 0.0)) break;  // not definite along p: keep the last iterate
    const double alpha = rr / curvature;
    for (std::size_t i = 0; i < n; ++i) {
      solution_[i] += direction_[i] * alpha;
      residual_[i] -= product_[i] * alpha;
    }
    const double rr_next = dot_all(residual_, residual_);
    const double beta = rr_next / rr;
    rr = rr_next;
    for (std::size_t i = 0; i < n; ++i) direction_[i] = residual_[i] + direction_[i] * beta;
    ++iterations;
  }

  const Vec3 gravity_change = settings.gravity * (dt / (1.0 + dt * settings.drag));
  for (std::size_t i = 0; i < n; ++i) {
    v1[i] = v0[i] + solution_[i] + gravity_change;
    x1[i] = x0[i] + v1[i] * dt;
  }
  if (driven_node >= 0) {
    v1[driven_node] = v0[driven_node];
    x1[driven_node] = x0[driven_node] + v0[driven_node] * dt;
  }
  return iterations;
}

}  // namespace softplan::native
