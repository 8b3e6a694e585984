#include "sim/native/implicit_euler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/native/elastic_kernels.hpp"
#include "sim/native/force_kernels.hpp"

namespace softplan::native {
namespace {

constexpr double kArmijo = 1e-4;      // sufficient decrease of the line search
constexpr int kLineSearchSteps = 30;  // halvings before a search gives up
// Φ resolves a decrease above this fraction of |Φ| (a few hundred ulps).
constexpr double kEnergyResolution = 1e-13;

Vec3 vec_at(const Eigen::VectorXd& v, std::size_t i) {
  const auto k = static_cast<Eigen::Index>(3 * i);
  return {v[k], v[k + 1], v[k + 2]};
}
void set_at(Eigen::VectorXd& v, std::size_t i, const Vec3& value) {
  const auto k = static_cast<Eigen::Index>(3 * i);
  v[k] = value.x;
  v[k + 1] = value.y;
  v[k + 2] = value.z;
}
Eigen::Vector3d eigen(const Vec3& v) { return {v.x, v.y, v.z}; }
Block3 cross_matrix(const Vec3& w) {
  Block3 m;
  m << 0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0;
  return m;
}

}  // namespace

// The step's constants.
struct ImplicitEulerSolver::Problem {
  const SoftBodyModel& model;
  const ImplicitSettings& settings;
  double dt = 0.0;
  std::span<const Vec3> x0;
  std::span<const Vec3> v0;
  std::span<const Vec3> external;
  ContactResolver* repulsion = nullptr;
  std::span<const ContactResolver::ContactPlane> planes;
  std::int32_t driven_node = -1;
  // The force is the gradient of U (the thirds rule on the exact volume): line search on Φ.
  bool conservative = true;
  // Some node is pinned (model.pinned): its unknowns are held at x0 like the driven node's.
  bool pinned = false;
};

ImplicitEulerSolver::ImplicitEulerSolver(const SoftBodyModel& model, Preconditioner preconditioner,
                                         WorkerPool* pool)
    : pool_(pool), hessian_(model), linear_(preconditioner, hessian_.matrix(), pool) {
  const std::size_t n = model.node_count();
  axes_.resize(model.springs.size() + model.bending_springs.size());
  spring_blocks_.resize(axes_.size());
  positions_.resize(n);
  forces_.resize(n);
  previous_acceleration_.resize(n);
  volume_gradient_.resize(n);
  if (model.volumetric() && model.elastic_damping > 0.0) {
    rates_.resize(n);
    damping_forces_.resize(n);
  }
  const auto size = static_cast<Eigen::Index>(3 * n);
  for (Eigen::VectorXd* v :
       {&gradient_, &trial_gradient_, &x_, &trial_, &delta_, &volume_gradient_flat_, &rhs_}) {
    v->setZero(size);
  }
}

double ImplicitEulerSolver::evaluate(const Problem& p, const Eigen::VectorXd& x,
                                     bool with_gradient) {
  const SoftBodyModel& model = p.model;
  const std::size_t n = model.node_count();
  const double dt = p.dt;
  for (std::size_t i = 0; i < n; ++i) positions_[i] = vec_at(x, i);
  std::fill(forces_.begin(), forces_.end(), Vec3{});
  double potential = 0.0;  // U(x), J, relative to the rest lengths and V0
  const auto elastic = [&](const std::vector<Spring>& springs) {
    for (const Spring& s : springs) {
      const Vec3 d = positions_[s.i] - positions_[s.j];
      const double length = norm(d);
      const double stretch = length - s.rest_length;
      potential += 0.5 * s.stiffness * stretch * stretch;
      if (!(length > 0.0)) continue;
      const Vec3 force = d * (-s.stiffness * stretch / length);
      forces_[s.i] += force;
      forces_[s.j] -= force;
    }
  };
  elastic(model.springs);
  elastic(model.bending_springs);
  if (model.volumetric()) potential += add_elastic_forces(model, positions_, {}, forces_).energy;
  if (model.gas_amount != 0.0) {
    volume_ = model_volume(model, positions_);
    if (!(volume_ > 0.0)) return std::numeric_limits<double>::infinity();
    pressure_ = model.gas_amount / volume_;
    add_pressure_forces(model, pressure_, positions_, forces_);
    potential -= model.gas_amount * std::log(volume_ / model.rest_volume);
  }
  if (p.repulsion != nullptr) {
    p.repulsion->add_repulsion(positions_, forces_, p.driven_node, &repulsion_terms_, &potential);
  }
  // The contact planes' penalty, scaled so that dt²·k_c = kContactPenalty·m_i.
  for (const ContactResolver::ContactPlane& plane : p.planes) {
    const double gap = plane.offset - dot(plane.normal, positions_[plane.node]);
    if (!(gap > 0.0)) continue;
    const double k = kContactPenalty * model.masses[plane.node] / (dt * dt);
    potential += 0.5 * k * gap * gap;
    forces_[plane.node] += plane.normal * (k * gap);
  }
  // Inertia, drag, the constant forces' work (from x0, to keep the sum small) and U.
  double phi = 0.0;
  double work = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = positions_[i];
    const Vec3 inertial = xi - (p.x0[i] + p.v0[i] * dt);
    const Vec3 moved = xi - p.x0[i];
    const double m = model.masses[i];
    phi += 0.5 * m * (dot(inertial, inertial) + dt * p.settings.drag * dot(moved, moved));
    Vec3 constant = p.settings.gravity * m;
    if (!p.external.empty()) constant += p.external[i];
    work += dot(constant, moved);
    if (with_gradient) {
      const Vec3 g =
          inertial * m + moved * (dt * p.settings.drag * m) - (forces_[i] + constant) * (dt * dt);
      set_at(trial_gradient_, i, g);
    }
  }
  phi += dt * dt * (potential - work);
  add_damping(p, with_gradient, phi);
  if (with_gradient && p.driven_node >= 0) {
    set_at(trial_gradient_, static_cast<std::size_t>(p.driven_node), Vec3{});
  }
  if (with_gradient && p.pinned) {
    for (std::size_t i = 0; i < n; ++i) {
      if (model.pinned[i] != 0) set_at(trial_gradient_, i, Vec3{});
    }
  }
  return phi;
}

// Damping along the step's start axes: ½ dt Σ c (û·(Δx_i − Δx_j))².
void ImplicitEulerSolver::add_damping(const Problem& p, bool with_gradient, double& phi) {
  const double dt = p.dt;
  const auto damping = [&](const std::vector<Spring>& springs, std::size_t axis_offset) {
    for (std::size_t s = 0; s < springs.size(); ++s) {
      const Spring& spring = springs[s];
      if (spring.damping == 0.0) continue;
      const Vec3& u = axes_[axis_offset + s];
      const double along =
          dot(u, (positions_[spring.i] - p.x0[spring.i]) - (positions_[spring.j] - p.x0[spring.j]));
      phi += 0.5 * dt * spring.damping * along * along;
      if (!with_gradient) continue;
      const Vec3 g = u * (dt * spring.damping * along);
      set_at(trial_gradient_, spring.i, vec_at(trial_gradient_, spring.i) + g);
      set_at(trial_gradient_, spring.j, vec_at(trial_gradient_, spring.j) - g);
    }
  };
  damping(p.model.springs, 0);
  damping(p.model.bending_springs, p.model.springs.size());
  if (p.model.volumetric() && p.model.elastic_damping > 0.0)
    add_element_damping(p, with_gradient, phi);
}

// Kelvin–Voigt damping with F frozen at x0: f_d = −C Δx/dt (C = −∂f_d/∂v), so its dissipation
// potential ½ dt ΔxᵀCΔx = −½ dt² Δx·f_d has the gradient −dt² f_d.
void ImplicitEulerSolver::add_element_damping(const Problem& p, bool with_gradient, double& phi) {
  const std::size_t n = p.model.node_count();
  for (std::size_t i = 0; i < n; ++i) {
    rates_[i] = (positions_[i] - p.x0[i]) * (1.0 / p.dt);
    damping_forces_[i] = Vec3{};
  }
  add_elastic_damping_forces(p.model, p.x0, rates_, damping_forces_);
  const double scale = p.dt * p.dt;
  for (std::size_t i = 0; i < n; ++i) {
    phi -= 0.5 * scale * dot(positions_[i] - p.x0[i], damping_forces_[i]);
    if (with_gradient)
      set_at(trial_gradient_, i, vec_at(trial_gradient_, i) - damping_forces_[i] * scale);
  }
}

// dt² K(x) + dt C(x0) of every element, scattered into its corners' blocks.
void ImplicitEulerSolver::assemble_elements(const Problem& p) {
  const SoftBodyModel& model = p.model;
  const double dt = p.dt;
  const bool damped = model.elastic_damping > 0.0;
  ElementMatrix k;
  ElementMatrix c;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    element_stiffness(model, positions_, t, k);
    k *= dt * dt;
    if (damped) {
      element_damping(model, p.x0, t, c);
      k += dt * c;
    }
    const Tet& tet = model.tets[t];
    for (std::size_t a = 0; a < 4; ++a) {
      const auto at = static_cast<Eigen::Index>(3 * a);
      hessian_.add_diagonal(tet[a], k.block<3, 3>(at, at));
    }
    const std::array<BlockHessian::FacePair, 6>& pairs = hessian_.tet_pairs(t);
    for (std::size_t e = 0; e < kTetEdges.size(); ++e) {
      if (pairs[e].pair < 0) continue;
      const auto row = static_cast<Eigen::Index>(3 * kTetEdges[e][0]);
      const auto column = static_cast<Eigen::Index>(3 * kTetEdges[e][1]);
      hessian_.add_off_diagonal(pairs[e].pair, pairs[e].forward, k.block<3, 3>(row, column));
    }
  }
}

// Springs: dt² k [ûûᵀ + max(0, 1 − L0/L)(I − ûûᵀ)] + dt c û0û0ᵀ. The blocks are computed in
// parallel (each writes its own slot) and added in spring order, so H is the same at any thread
// count.
void ImplicitEulerSolver::assemble_springs(const Problem& p) {
  constexpr std::size_t kSpringBlock = 2048;
  const double dt = p.dt;
  const std::size_t structural = p.model.springs.size();
  const auto block_of = [&](const Spring& spring, std::size_t s) {
    const Vec3 d = positions_[spring.i] - positions_[spring.j];
    const double length = norm(d);
    Block3 k = Block3::Zero();
    if (length > 0.0) {
      const Eigen::Vector3d u = eigen(d * (1.0 / length));
      const double transverse = std::max(0.0, 1.0 - spring.rest_length / length);
      const Block3 axial = u * u.transpose();
      k = (axial + transverse * (Block3::Identity() - axial)) * (dt * dt * spring.stiffness);
    }
    if (spring.damping != 0.0) {
      const Eigen::Vector3d u0 = eigen(axes_[s]);
      k += (u0 * u0.transpose()) * (dt * spring.damping);
    }
    return k;
  };
  parallel_blocks(
      pool_, spring_blocks_.size(), kSpringBlock, [&](std::size_t begin, std::size_t end) {
        for (std::size_t s = begin; s < end; ++s) {
          const Spring& spring =
              s < structural ? p.model.springs[s] : p.model.bending_springs[s - structural];
          spring_blocks_[s] = block_of(spring, s);
        }
      });
  for (std::size_t s = 0; s < structural; ++s)
    hessian_.add_coupling(hessian_.spring_pair(s), spring_blocks_[s]);
  for (std::size_t s = structural; s < spring_blocks_.size(); ++s)
    hessian_.add_coupling(hessian_.bending_pair(s - structural), spring_blocks_[s]);
}

void ImplicitEulerSolver::assemble(const Problem& p, const Eigen::VectorXd& x,
                                   bool volume_hessian) {
  const SoftBodyModel& model = p.model;
  const double dt = p.dt;
  const std::size_t n = model.node_count();
  for (std::size_t i = 0; i < n; ++i) positions_[i] = vec_at(x, i);
  hessian_.set_zero();
  const double inertia = 1.0 + dt * p.settings.drag;
  for (std::size_t i = 0; i < n; ++i) {
    hessian_.add_diagonal(static_cast<std::int32_t>(i),
                          Block3::Identity() * (model.masses[i] * inertia));
  }
  assemble_springs(p);
  if (model.volumetric()) assemble_elements(p);
  // The gas law's −P ∂²V/∂x²: per face, ∂²V/∂x_a∂x_b = −(1/6)[x_c]× for each corner pair (a, b)
  // with c the third corner.
  if (model.gas_amount != 0.0 && volume_hessian) {
    const double scale = dt * dt * pressure_ / 6.0;
    for (std::size_t f = 0; f < model.faces.size(); ++f) {
      const Face& face = model.faces[f];
      for (int k = 0; k < 3; ++k) {
        const BlockHessian::FacePair& pair = hessian_.face_pairs(f)[static_cast<std::size_t>(k)];
        if (pair.pair < 0) continue;  // a degenerate face (two equal corners)
        const Vec3& opposite = positions_[face[(k + 2) % 3]];
        hessian_.add_off_diagonal(pair.pair, pair.forward, cross_matrix(opposite) * scale);
      }
    }
  }
  const double repulsion_scale =
      p.repulsion != nullptr ? dt * dt * p.repulsion->repulsion_stiffness() : 0.0;
  for (const ContactResolver::RepulsionTerm& term : repulsion_terms_) {
    const Eigen::Vector3d normal = eigen(term.normal);
    hessian_.add_diagonal(term.node, (normal * normal.transpose()) * repulsion_scale);
  }
  for (const ContactResolver::ContactPlane& plane : p.planes) {
    if (!(plane.offset - dot(plane.normal, positions_[plane.node]) > 0.0)) continue;
    const Eigen::Vector3d normal = eigen(plane.normal);
    hessian_.add_diagonal(
        plane.node, (normal * normal.transpose()) * (kContactPenalty * model.masses[plane.node]));
  }
  if (p.driven_node >= 0) {
    hessian_.pin(p.driven_node, model.masses[static_cast<std::size_t>(p.driven_node)] * inertia);
  }
  if (p.pinned) {
    for (std::size_t i = 0; i < model.node_count(); ++i) {
      if (model.pinned[i] != 0)
        hessian_.pin(static_cast<std::int32_t>(i), model.masses[i] * inertia);
    }
  }
}

double ImplicitEulerSolver::velocity_residual(const Problem& p) const {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.model.node_count(); ++i) {
    const double r = norm(vec_at(gradient_, i)) / (p.model.masses[i] * p.dt);
    if (!(r <= worst)) worst = r;  // NaN propagates
  }
  return worst;
}

void ImplicitEulerSolver::set_axes(const Problem& p) {
  const auto axes_of = [&](const std::vector<Spring>& springs, std::size_t offset) {
    for (std::size_t s = 0; s < springs.size(); ++s) {
      const Vec3 d = p.x0[springs[s].i] - p.x0[springs[s].j];
      const double length = norm(d);
      axes_[offset + s] = length > 0.0 ? d * (1.0 / length) : Vec3{};
    }
  };
  axes_of(p.model.springs, 0);
  axes_of(p.model.bending_springs, p.model.springs.size());
}

LinearSolveStats ImplicitEulerSolver::newton_direction(const Problem& p, ImplicitStepStats& stats) {
  const SoftBodyModel& model = p.model;
  const ImplicitSettings& settings = p.settings;
  const std::size_t n = model.node_count();
  const double dt = p.dt;
  double sigma = 0.0;
  if (model.gas_amount != 0.0) {
    volume_gradient(positions_, model.faces, volume_gradient_);
    for (std::size_t i = 0; i < n; ++i) set_at(volume_gradient_flat_, i, volume_gradient_[i]);
    if (p.driven_node >= 0)
      set_at(volume_gradient_flat_, static_cast<std::size_t>(p.driven_node), {});
    if (p.pinned) {
      for (std::size_t i = 0; i < n; ++i) {
        if (model.pinned[i] != 0) set_at(volume_gradient_flat_, i, {});
      }
    }
    sigma = dt * dt * model.gas_amount / (volume_ * volume_);
  }
  assemble(p, x_, volume_hessian_);
  rhs_ = -gradient_;
  LinearSolveStats solve =
      linear_.solve(hessian_.matrix(), sigma, volume_gradient_flat_, rhs_,
                    settings.linear_tolerance, settings.linear_iterations, delta_);
  if (!solve.definite && volume_hessian_) {
    // −P ∂²V/∂x² made the system indefinite: drop it (the rest is definite) and solve again.
    stats.linear_iterations += solve.iterations;
    stats.factorizations += solve.refactored ? 1 : 0;
    volume_hessian_ = false;
    linear_.invalidate();
    assemble(p, x_, volume_hessian_);
    solve = linear_.solve(hessian_.matrix(), sigma, volume_gradient_flat_, rhs_,
                          settings.linear_tolerance, settings.linear_iterations, delta_);
  }
  stats.linear_iterations += solve.iterations;
  stats.factorizations += solve.refactored ? 1 : 0;
  stats.linear_residual = std::max(stats.linear_residual, solve.residual);
  return solve;
}

bool ImplicitEulerSolver::line_search(const Problem& p, double slope, double& phi) {
  // Backtracking on Φ when the force is its gradient and the decrease the step promises is
  // above Φ's rounding; else (the valence rule, the ellipsoid volume, or the last iterations of
  // a converging solve, where Φ no longer resolves the change) on ‖∇Φ‖.
  const bool on_energy = p.conservative && -slope > kEnergyResolution * std::abs(phi);
  const double merit = on_energy ? phi : gradient_.squaredNorm();
  double alpha = 1.0;
  for (int k = 0; k < kLineSearchSteps; ++k, alpha *= 0.5) {
    trial_ = x_ + alpha * delta_;
    const double trial_phi = evaluate(p, trial_, true);
    if (!std::isfinite(trial_phi)) continue;
    const double trial_merit = on_energy ? trial_phi : trial_gradient_.squaredNorm();
    const double allowed = on_energy ? merit + kArmijo * alpha * slope : merit;
    if (trial_merit <= allowed) {
      x_.swap(trial_);
      gradient_.swap(trial_gradient_);
      phi = trial_phi;
      return true;
    }
  }
  return false;
}

void ImplicitEulerSolver::finish_step(const Problem& p, bool converged, const Vec3& driven_velocity,
                                      std::span<Vec3> x1, std::span<Vec3> v1) {
  const SoftBodyModel& model = p.model;
  const std::size_t n = model.node_count();
  const double dt = p.dt;
  const std::span<const Vec3> x0 = p.x0;
  const std::span<const Vec3> v0 = p.v0;
  // evaluate() leaves positions_ at its last argument; the iterate is x_.
  for (std::size_t i = 0; i < n; ++i) {
    x1[i] = vec_at(x_, i);
    v1[i] = (x1[i] - x0[i]) * (1.0 / dt);
    if (converged) previous_acceleration_[i] = (v1[i] - v0[i]) * (1.0 / dt);
  }
  has_previous_acceleration_ = has_previous_acceleration_ || converged;
  if (p.driven_node >= 0) {
    const auto d = static_cast<std::size_t>(p.driven_node);
    v1[d] = driven_velocity;
    x1[d] = x0[d] + driven_velocity * dt;
  } else if (p.conservative && repulsion_terms_.empty() && p.planes.empty() && !p.pinned) {
    // Internal forces sum to zero, so the exact step changes the momentum by
    // dt (M g + Σ f − drag P1): put the solver's small error in it back uniformly (a translation,
    // which changes no internal force).
    Vec3 p0{}, p1{}, applied = p.settings.gravity * model.total_mass;
    for (std::size_t i = 0; i < n; ++i) {
      p0 += v0[i] * model.masses[i];
      p1 += v1[i] * model.masses[i];
      if (!p.external.empty()) applied += p.external[i];
    }
    const Vec3 exact = (p0 + applied * dt) * (1.0 / (1.0 + dt * p.settings.drag));
    const Vec3 shift = (exact - p1) * (1.0 / model.total_mass);
    for (std::size_t i = 0; i < n; ++i) {
      v1[i] += shift;
      x1[i] = x0[i] + v1[i] * dt;
    }
  }
  if (p.pinned) {
    for (std::size_t i = 0; i < n; ++i) {
      if (model.pinned[i] == 0) continue;
      x1[i] = x0[i];
      v1[i] = Vec3{};
    }
  }
}

ImplicitStepStats ImplicitEulerSolver::step(
    const SoftBodyModel& model, const ImplicitSettings& settings, double dt,
    std::span<const Vec3> x0, std::span<const Vec3> v0, std::span<const Vec3> external,
    ContactResolver* repulsion, std::span<const ContactResolver::ContactPlane> planes,
    std::int32_t driven_node, const Vec3& driven_velocity, std::span<Vec3> x1, std::span<Vec3> v1) {
  const std::size_t n = model.node_count();
  Problem p{model,
            settings,
            dt,
            x0,
            v0,
            external,
            repulsion,
            planes,
            driven_node,
            model.pressure_distribution == PressureDistribution::kThirds &&
                model.volume_method == VolumeMethod::kExact,
            std::any_of(model.pinned.begin(), model.pinned.end(),
                        [](std::uint8_t flag) { return flag != 0; })};
  set_axes(p);

  // Start at x0 + dt·v0 + dt²·a with a = g/(1 + dt·drag), gravity's exact uniform part
  // (translations are in the null space of every internal force, so a body in free flight starts
  // at its answer). Within reach of an obstacle the acceleration the previous converged solve
  // found, (v1 − v0)/dt before the contact stage's response, is tried too and kept when its
  // residual is smaller: a body resting on the floor then starts at the sag it had the step before
  // instead of re-finding it (15.6 instead of 21 Newton iterations a step over the first second of
  // a drop), while at an impact, where the last step's acceleration is no guide, gravity's guess
  // wins.
  const Vec3 uniform = settings.gravity * (1.0 / (1.0 + dt * settings.drag));
  const auto start_at = [&](bool extrapolate) {
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 a = extrapolate ? previous_acceleration_[i] : uniform;
      set_at(x_, i, x0[i] + (v0[i] + a * dt) * dt);
    }
    if (driven_node >= 0) {
      const auto d = static_cast<std::size_t>(driven_node);
      set_at(x_, d, x0[d] + driven_velocity * dt);
    }
    if (p.pinned) {
      for (std::size_t i = 0; i < n; ++i) {
        if (model.pinned[i] != 0) set_at(x_, i, x0[i]);
      }
    }
    repulsion_terms_.clear();
    const double value = evaluate(p, x_, true);
    gradient_.swap(trial_gradient_);
    return value;
  };
  ImplicitStepStats stats;
  double phi = start_at(false);
  if (!planes.empty() && has_previous_acceleration_) {
    const double gravity_residual = velocity_residual(p);
    phi = start_at(true);
    // Back to gravity's guess, evaluated again: evaluate() keeps the point's volume and terms.
    if (!(velocity_residual(p) < gravity_residual)) phi = start_at(false);
  }
  for (;;) {
    stats.residual =
        std::isfinite(phi) ? velocity_residual(p) : std::numeric_limits<double>::infinity();
    if (stats.residual <= settings.newton_tolerance) {
      stats.converged = true;
      break;
    }
    if (!std::isfinite(stats.residual) || stats.newton_iterations >= settings.newton_iterations)
      break;
    ++stats.newton_iterations;
    const LinearSolveStats solve = newton_direction(p, stats);
    const double slope = gradient_.dot(delta_);
    if (!solve.definite || !(slope < 0.0)) break;  // no descent direction: unconverged
    if (!line_search(p, slope, phi)) break;
  }
  finish_step(p, stats.converged, driven_velocity, x1, v1);
  return stats;
}

}  // namespace softplan::native
