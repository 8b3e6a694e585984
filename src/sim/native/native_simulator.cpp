#include "sim/native/native_simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "sim/native/elastic_kernels.hpp"
#include "sim/native/force_kernels.hpp"
#include "sim/native/native_factory.hpp"
#include "sim/native/native_world.hpp"
#include "sim/native/stable_step.hpp"
#include "sim/snapshot_check.hpp"
#include "sim/unstable_status.hpp"

namespace softplan {
namespace native {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// What a snapshot carries beside the state: the controls that shape the next step.
struct SnapshotExtra final : SnapshotPayload {
  std::int32_t driven_node = -1;
  Vec3 driven_position;
  Vec3 driven_velocity;
  bool external_pending = false;
  std::vector<Vec3> external;
};

std::string format_number(double value) { return status_number(value); }

// Σ m_i |v_i|², in node order (the guard's sum before it moved to last_stats()).
double twice_kinetic(std::span<const double> masses, std::span<const Vec3> velocities) {
  double kinetic = 0.0;
  for (std::size_t i = 0; i < velocities.size(); ++i) {
    kinetic += masses[i] * squared_norm(velocities[i]);
  }
  return kinetic;
}

}  // namespace

NativeSettings NativeSettings::from_scene(const Scene& scene) {
  const SimulationSettings& sim = scene.simulation;
  NativeSettings s;
  s.gravity = scene.world.gravity;
  s.drag = sim.drag;
  s.integrator = sim.integrator;
  s.contact_mode = sim.contact_mode;
  s.contacts.margin = sim.contact_margin;
  s.contacts.repulsion_stiffness = sim.repulsion_stiffness;
  s.contacts.edge_contacts = sim.edge_contacts;
  s.contacts.continuous = sim.continuous_contacts;
  s.max_speed = sim.max_speed;
  s.max_volume_ratio = sim.max_volume_ratio;
  s.newton_iterations = sim.newton_iterations;
  s.newton_tolerance = sim.newton_tolerance;
  s.linear_solver = sim.linear_solver;
  s.cg_iterations = sim.cg_iterations;
  s.cg_tolerance = sim.cg_tolerance;
  s.dt_auto = sim.dt_auto;
  s.simulation = sim;
  s.initial_velocity = scene.body.velocity;
  s.threads = sim.threads;
  return s;
}

double implicit_stiffness_ratio(const SoftBodyModel& model, double dt) {
  std::vector<double> stiffness(model.node_count(), 0.0);
  for (const std::vector<Spring>* springs : {&model.springs, &model.bending_springs}) {
    for (const Spring& s : *springs) {
      stiffness[static_cast<std::size_t>(s.i)] += s.stiffness;
      stiffness[static_cast<std::size_t>(s.j)] += s.stiffness;
    }
  }
  double ratio = 0.0;
  // A tet's node: its diagonal block's bound V0 (λ + 2μ)|b|² per element, doubled like the
  // springs' Σ k for the off-diagonal blocks.
  if (model.volumetric()) add_node_stiffness_bound(model, stiffness);
  for (std::size_t i = 0; i < stiffness.size(); ++i) {
    ratio = std::max(ratio, 2.0 * dt * dt * stiffness[i] * model.inverse_masses[i]);
  }
  return ratio;
}

Preconditioner preconditioner_for(LinearSolverKind kind, const SoftBodyModel& model, double dt) {
  switch (kind) {
    case LinearSolverKind::kJacobi:
      return Preconditioner::kJacobi;
    case LinearSolverKind::kIncompleteCholesky:
      return Preconditioner::kIncompleteCholesky;
    case LinearSolverKind::kCholesky:
      return Preconditioner::kCholesky;
    case LinearSolverKind::kAuto:
      break;
  }
  // A volumetric body: a 3-D lattice's factor fills in far more than a surface mesh's, so Jacobi
  // CG stays the faster to a higher ratio (docs/simulator.md, "Volumetric bodies (FEM)").
  const double ratio_limit =
      model.volumetric() ? kJacobiMaxStiffnessRatioVolumetric : kJacobiMaxStiffnessRatio;
  const bool stiff = implicit_stiffness_ratio(model, dt) > ratio_limit;
  return stiff && model.node_count() <= kCholeskyMaxNodes ? Preconditioner::kCholesky
                                                          : Preconditioner::kJacobi;
}

NativeSimulator::NativeSimulator(std::shared_ptr<const SoftBodyModel> model,
                                 const NativeSettings& settings,
                                 std::shared_ptr<const ObstacleField> field)
    : shared_model_(std::move(model)),
      model_(*shared_model_),
      model_fingerprint_(model_fingerprint(model_)),
      settings_(settings),
      field_(std::move(field)),
      contacts_(*field_, model_, settings.contacts, settings.moving.get()),
      springs_(model_.springs, model_.node_count()),
      bending_springs_(model_.bending_springs, model_.node_count()),
      pressure_(model_) {
  const std::size_t n = model_.node_count();
  pool_ = std::make_unique<WorkerPool>(resolve_threads(settings_.threads, n));
  state_.positions = model_.rest_positions;
  state_.velocities.assign(n, settings_.initial_velocity);
  for (std::size_t i = 0; i < model_.pinned.size(); ++i) {
    if (model_.pinned[i] != 0) state_.velocities[i] = Vec3{};
  }
  next_positions_.resize(n);
  next_velocities_.resize(n);
  forces_.resize(n);
  external_.resize(n);
  if (settings_.dt_auto) mode_.resize(n);
  if (settings_.integrator == Integrator::kRk4) {
    stage_positions_.resize(n);
    stage_velocities_.resize(n);
    stage_forces_.resize(n);
  }
  stats_.stages.reserve(kStageCount);
  for (const std::string_view name : kStageNames) stats_.stages.push_back({name, 0.0});
  refresh_stats();
}

const StepStats& NativeSimulator::last_stats() const {
  if (strain_pending_) {
    stats_.max_spring_strain = max_spring_strain(springs_.arrays(), state_.positions);
    strain_pending_ = false;
  }
  if (kinetic_pending_) {
    stats_.kinetic_energy = 0.5 * twice_kinetic(model_.masses, state_.velocities);
    kinetic_pending_ = false;
  }
  return stats_;
}

void NativeSimulator::set_external_forces(std::span<const Vec3> forces) {
  // Extra entries are ignored, missing ones are zero: the span is meant to be #V long.
  const std::size_t n = std::min(forces.size(), external_.size());
  std::copy_n(forces.begin(), n, external_.begin());
  std::fill(external_.begin() + static_cast<std::ptrdiff_t>(n), external_.end(), Vec3{});
  external_pending_ = true;
}

void NativeSimulator::drive_node(std::int32_t node, const Vec3& target, const Vec3& velocity) {
  if (node < 0 || static_cast<std::size_t>(node) >= model_.node_count()) return;
  driven_ = {node, target, velocity};
}

void NativeSimulator::release_driven_node() { driven_ = Driven{}; }

SimSnapshot NativeSimulator::snapshot() const {
  auto extra = std::make_shared<SnapshotExtra>();
  extra->driven_node = driven_.node;
  extra->driven_position = driven_.position;
  extra->driven_velocity = driven_.velocity;
  extra->external_pending = external_pending_;
  if (external_pending_) extra->external = external_;
  return SimSnapshot{std::string(backend_name()), model_fingerprint_, state_, std::move(extra)};
}

SnapshotCheck NativeSimulator::restore(const SimSnapshot& snapshot) {
  if (dynamic_cast<const WorldSnapshotPayload*>(snapshot.backend_data.get()) != nullptr) {
    return {
        "a snapshot of a world with soft obstacles cannot restore into a simulator of the body "
        "alone"};
  }
  SnapshotCheck check =
      check_snapshot(snapshot, backend_name(), model_fingerprint_, model_.node_count());
  if (!check.ok()) return check;
  const auto* extra = dynamic_cast<const SnapshotExtra*>(snapshot.backend_data.get());
  if (extra == nullptr || (extra->external_pending && extra->external.size() != external_.size()))
    return {"the snapshot's native payload is missing or malformed"};
  state_ = snapshot.state;
  driven_ = {extra->driven_node, extra->driven_position, extra->driven_velocity};
  external_pending_ = extra->external_pending;
  if (external_pending_) external_ = extra->external;
  volume_valid_ = false;
  status_ = SimStatus{};
  // What the integrator kept from the steps before (the re-estimated stable step, the implicit
  // solver's factor and Jacobian form) starts afresh: a restored state continues the same way
  // whichever simulator it is restored into.
  stable_dt_ = 0.0;
  estimate_step_ = state_.step;
  implicit_.reset();
  refresh_stats();
  return check;
}

void NativeSimulator::evaluate_forces(std::span<const Vec3> x, std::span<const Vec3> v,
                                      std::span<Vec3> forces) {
  std::fill(forces.begin(), forces.end(), Vec3{});
  if (external_pending_) {
    for (std::size_t i = 0; i < forces.size(); ++i) forces[i] += external_[i];
  }
  if (settings_.contact_mode == ContactMode::kRepulsion) {
    contacts_.add_repulsion(x, forces, driven_.node);
  }
  add_gravity_and_drag(model_.masses, settings_.gravity, settings_.drag, v, forces);
  WorkerPool* pool = pool_.get();
  const bool columns = pool->threads() > 1;  // as add_spring_stages
  if (columns) {
    x_columns_.assign(x, pool);
    v_columns_.assign(v, pool);
  }
  for (SpringKernel* kernel : {&springs_, &bending_springs_}) {
    if (columns) {
      kernel->add_forces(x_columns_, v_columns_, forces, pool);
    } else {
      add_spring_forces(kernel->arrays(), x, v, forces);
    }
  }
  if (model_.gas_amount != 0.0) {
    const double pressure = model_.gas_amount / pressure_.volume(model_, x, pool);
    if (columns) {
      pressure_.add_forces(model_, pressure, x_columns_, forces, pool);
    } else {
      add_pressure_forces(model_, pressure, x, forces);
    }
  }
  if (model_.volumetric()) add_elastic_forces(model_, x, v, forces);
}

const SimStatus& NativeSimulator::step(double dt) {
  if (!status_.ok()) return status_;
  const std::int64_t step_number = state_.step + 1;
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    mark_unstable(step_number, -1, "dt", dt, "the time step must be positive and finite");
    return status_;
  }
  int substeps = planned_substeps(dt);
  int retries = 0;
  const Driven driven_at_start = driven_;
  const double start_time = state_.time;
  for (;;) {
    stats_.solver_iterations = 0;
    stats_.newton_iterations = 0;
    stats_.solver_residual = 0.0;
    stats_.linear_residual = 0.0;
    for (StageTime& stage : stats_.stages) stage.seconds = 0.0;
    // One step rolls itself back on trouble; a step in sub-steps needs its start kept.
    if (substeps > 1) {
      start_positions_ = state_.positions;
      start_velocities_ = state_.velocities;
    }
    const double h = dt / substeps;
    bool healthy = true;
    for (int k = 0; k < substeps && healthy; ++k) {
      substep_time_ = start_time + k * h;
      contacts_.set_time(substep_time_);
      healthy = advance(h, step_number);
    }
    if (healthy) break;
    if (substeps > 1) {
      state_.positions = start_positions_;
      state_.velocities = start_velocities_;
      volume_valid_ = false;
    }
    driven_ = driven_at_start;
    if (!may_retry(substeps, retries)) {
      if (retries > 0) {
        status_.message +=
            " (retried from the step's start in up to " + std::to_string(substeps) + " sub-steps)";
      }
      if (substeps > 1) refresh_stats();  // of the state handed back, not of a sub-step
      return status_;
    }
    status_ = SimStatus{};
    substeps *= 2;
    ++retries;
  }
  stats_.substeps = substeps;
  stats_.retries = retries;
  external_pending_ = false;
  state_.time = start_time + dt;
  state_.step = step_number;
  return status_;
}

bool NativeSimulator::may_retry(int substeps, int retries) const {
  // Only an unconverged solve: a guard trip means an instability that has usually grown over
  // many steps, which splitting the last one does not undo (simulation.recovery_halvings
  // restores an earlier snapshot instead, in the run layer).
  return solver_failed_ && 2 * substeps <= kMaxSubsteps && retries < kSolverHalvings;
}

int NativeSimulator::planned_substeps(double dt) {
  if (!settings_.dt_auto || settings_.integrator == Integrator::kImplicitEuler) return 1;
  // Re-estimated every kReestimateSteps steps, or sooner when the volume moved by more than
  // kReestimateVolumeChange of V0 (pressure and stretch shift ω_max).
  const bool stale =
      state_.step - estimate_step_ >= kReestimateSteps ||
      std::abs(stats_.volume_ratio - estimate_volume_ratio_) > kReestimateVolumeChange;
  if (stale || !(stable_dt_ > 0.0)) {
    const int iterations = stable_dt_ > 0.0 ? kWarmIterations : kColdIterations;
    stable_dt_ =
        estimate_stable_step(model_, settings_.simulation, state_.positions, mode_, iterations)
            .stable_dt;
    estimate_step_ = state_.step;
    estimate_volume_ratio_ = stats_.volume_ratio;
  }
  if (!(stable_dt_ > 0.0) || !std::isfinite(stable_dt_)) return 1;
  // Never more than kSubstepFraction of the current estimate (or dt_safety, when the user chose
  // more): at the rest shape dt: auto's own step is taken whole.
  const double fraction = std::max(kSubstepFraction, settings_.simulation.dt_safety);
  const double needed = std::ceil(dt / (fraction * stable_dt_) - 1e-9);
  return static_cast<int>(std::clamp(needed, 1.0, static_cast<double>(kMaxAutoSubsteps)));
}

ContactCounts NativeSimulator::add_step_forces(StageMarks& marks) {
  const std::span<const Vec3> x = state_.positions;
  const std::span<const Vec3> v = state_.velocities;
  // Backward Euler evaluates its own forces at its iterates: the force stages have nothing to do.
  const bool explicit_forces = settings_.integrator != Integrator::kImplicitEuler;

  marks[kClearForces] = Clock::now();
  // Without external or repulsion forces the gravity stage writes the forces instead of adding to
  // them, and clearing is folded into it (one pass over the forces less).
  const bool forces_start_at_gravity =
      !external_pending_ && settings_.contact_mode != ContactMode::kRepulsion;
  if (!forces_start_at_gravity) std::fill(forces_.begin(), forces_.end(), Vec3{});

  marks[kExternal] = Clock::now();
  WorkerPool* pool = pool_.get();
  const std::size_t n = forces_.size();
  ContactCounts repulsion;
  if (external_pending_ && explicit_forces) {
    parallel_blocks(pool, n, kForceBlock, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) forces_[i] += external_[i];
    });
  }
  if (settings_.contact_mode == ContactMode::kRepulsion) {
    repulsion = contacts_.add_repulsion(x, forces_, driven_.node);
  }

  marks[kGravity] = Clock::now();
  if (explicit_forces) {
    parallel_blocks(pool, n, kForceBlock, [&](std::size_t begin, std::size_t end) {
      const std::size_t size = end - begin;
      add_gravity_and_drag(std::span<const double>(model_.masses).subspan(begin, size),
                           settings_.gravity, settings_.drag, v.subspan(begin, size),
                           std::span<Vec3>(forces_).subspan(begin, size), forces_start_at_gravity);
    });
  }

  marks[kSprings] = Clock::now();
  if (explicit_forces) {
    add_spring_stages(x, v, marks);
  } else {
    marks[kBending] = marks[kPressure] = marks[kElastic] = Clock::now();
  }
  return repulsion;
}

void NativeSimulator::add_spring_stages(std::span<const Vec3> x, std::span<const Vec3> v,
                                        StageMarks& marks) {
  WorkerPool* pool = pool_.get();
  const bool pressurised = model_.gas_amount != 0.0;
  // On one thread the scalar scatter is the faster (docs/performance.md, "SIMD and threaded
  // kernels": the per-node gather costs more than the vector passes save); on several, the
  // structure-of-arrays passes split into blocks. Both give the same bits.
  const bool columns = pool->threads() > 1;
  if (columns) {
    x_columns_.assign(x, pool);
    v_columns_.assign(v, pool);
  }
  for (SpringKernel* kernel : {&springs_, &bending_springs_}) {
    if (kernel == &bending_springs_) marks[kBending] = Clock::now();
    if (columns) {
      kernel->add_forces(x_columns_, v_columns_, forces_, pool);
    } else {
      add_spring_forces(kernel->arrays(), x, v, forces_);
    }
  }

  marks[kPressure] = Clock::now();
  if (pressurised) {
    if (!volume_valid_) cached_volume_ = pressure_.volume(model_, x, pool);
    const double pressure = model_.gas_amount / cached_volume_;
    if (columns) {
      pressure_.add_forces(model_, pressure, x_columns_, forces_, pool);
    } else {
      add_pressure_forces(model_, pressure, x, forces_);
    }
  }

  marks[kElastic] = Clock::now();
  if (model_.volumetric()) add_elastic_forces(model_, x, v, forces_);
}

bool NativeSimulator::integrate(double h, std::int64_t step_number) {
  switch (settings_.integrator) {
    case Integrator::kSemiImplicitEuler:
      integrate_semi_implicit(h);
      return true;
    case Integrator::kRk4:
      integrate_rk4(h);
      return true;
    case Integrator::kImplicitEuler:
      return integrate_implicit(h, step_number);
  }
  return true;
}

bool NativeSimulator::advance(double h, std::int64_t step_number) {
  StageMarks marks;
  const Driven driven_at_start = driven_;
  if (driven_.node >= 0) {
    // The kinematic node starts the step where its trajectory says.
    state_.positions[driven_.node] = driven_.position;
    state_.velocities[driven_.node] = driven_.velocity;
    volume_valid_ = false;
  }
  const ContactCounts repulsion = add_step_forces(marks);

  marks[kIntegrate] = Clock::now();
  if (!integrate(h, step_number)) {
    driven_ = driven_at_start;
    volume_valid_ = false;
    return false;
  }
  if (!model_.pinned.empty()) hold_pinned();
  if (driven_.node >= 0) driven_.position = next_positions_[driven_.node];
  // next_* now hold the integrated state; make it current and keep the start of the step.
  std::swap(state_.positions, next_positions_);
  std::swap(state_.velocities, next_velocities_);

  marks[kContacts] = Clock::now();
  ContactCounts counts = repulsion;
  if (settings_.contact_mode == ContactMode::kContact) {
    counts = contacts_.resolve(next_positions_, state_.positions, state_.velocities, driven_.node,
                               substep_time_, substep_time_ + h, pool_.get());
  }
  stats_.contact_count = counts.vertex_contacts;
  stats_.edge_contact_count = counts.edge_contacts;
  stats_.max_penetration = counts.max_penetration;

  marks[kGuard] = Clock::now();
  const bool healthy = guard(step_number);
  marks[kStageCount] = Clock::now();
  for (int s = 0; s < kStageCount; ++s) {
    stats_.stages[s].seconds += seconds_between(marks[s], marks[s + 1]);
  }
  if (!healthy) {
    // Roll back to the start of the step: the state stays finite and restorable.
    std::swap(state_.positions, next_positions_);
    std::swap(state_.velocities, next_velocities_);
    driven_ = driven_at_start;
    volume_valid_ = false;
    solver_failed_ = false;
    return false;
  }
  return true;
}

void NativeSimulator::integrate_semi_implicit(double dt) {
  // v' = v + dt·F/m, x' = x + dt·v' (symplectic: conserves angular momentum exactly for central
  // forces, and its free fall is y0 − g·dt²·n(n+1)/2).
  const std::size_t n = forces_.size();
  const Vec3* x = state_.positions.data();
  const Vec3* v = state_.velocities.data();
  const Vec3* f = forces_.data();
  const double* inv_m = model_.inverse_masses.data();
  Vec3* x1 = next_positions_.data();
  Vec3* v1 = next_velocities_.data();
  // The pointers by value: stores through x1 and v1 cannot then alias them (a tighter loop).
  parallel_blocks(pool_.get(), n, kForceBlock, [=](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3 vi = v[i] + f[i] * (dt * inv_m[i]);
      v1[i] = vi;
      x1[i] = x[i] + vi * dt;
    }
  });
  if (driven_.node >= 0) {
    v1[driven_.node] = driven_.velocity;
    x1[driven_.node] = x[driven_.node] + driven_.velocity * dt;
  }
}

void NativeSimulator::integrate_rk4(double dt) {
  // Classic RK4 on (x, v): k = (v, F(x, v)/m). next_* accumulate k1 + 2k2 + 2k3 + k4.
  const std::size_t n = forces_.size();
  const std::span<const Vec3> x0 = state_.positions;
  const std::span<const Vec3> v0 = state_.velocities;
  const std::int32_t d = driven_.node;
  const double* inv_m = model_.inverse_masses.data();
  const auto acceleration = [&](std::span<const Vec3> f, std::size_t i) {
    return static_cast<std::int32_t>(i) == d ? Vec3{} : f[i] * inv_m[i];
  };
  // Stage 1 from the stage forces already accumulated in forces_.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = acceleration(forces_, i);
    next_positions_[i] = v0[i];
    next_velocities_[i] = a;
    stage_positions_[i] = x0[i] + v0[i] * (0.5 * dt);
    stage_velocities_[i] = v0[i] + a * (0.5 * dt);
  }
  constexpr std::array<double, 3> kWeights{2.0, 2.0, 1.0};
  constexpr std::array<double, 3> kNextFraction{0.5, 1.0, 0.0};
  for (int stage = 0; stage < 3; ++stage) {
    evaluate_forces(stage_positions_, stage_velocities_, stage_forces_);
    const double w = kWeights[stage];
    const double h = kNextFraction[stage] * dt;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 kx = stage_velocities_[i];
      const Vec3 kv = acceleration(stage_forces_, i);
      next_positions_[i] += kx * w;
      next_velocities_[i] += kv * w;
      if (stage < 2) {
        stage_positions_[i] = x0[i] + kx * h;
        stage_velocities_[i] = v0[i] + kv * h;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    next_positions_[i] = x0[i] + next_positions_[i] * (dt / 6.0);
    next_velocities_[i] = v0[i] + next_velocities_[i] * (dt / 6.0);
  }
}

bool NativeSimulator::integrate_implicit(double dt, std::int64_t step_number) {
  const ImplicitSettings implicit_settings{settings_.gravity,           settings_.drag,
                                           settings_.newton_iterations, settings_.newton_tolerance,
                                           settings_.cg_iterations,     settings_.cg_tolerance};
  const std::span<const Vec3> external =
      external_pending_ ? std::span<const Vec3>(external_) : std::span<const Vec3>();
  ContactResolver* repulsion =
      settings_.contact_mode == ContactMode::kRepulsion && contacts_.has_obstacles() ? &contacts_
                                                                                     : nullptr;
  if (!implicit_) {
    // Built at the first step: the automatic choice depends on dt.
    implicit_ = std::make_unique<ImplicitEulerSolver>(
        model_, preconditioner_for(settings_.linear_solver, model_, dt), pool_.get());
  }
  if (settings_.contact_mode == ContactMode::kContact) {
    contacts_.contact_planes(state_.positions, state_.velocities, dt, settings_.gravity,
                             driven_.node, contact_planes_);
  }
  const ImplicitStepStats result = implicit_->step(
      model_, implicit_settings, dt, state_.positions, state_.velocities, external, repulsion,
      contact_planes_, driven_.node, driven_.velocity, next_positions_, next_velocities_);
  stats_.solver_iterations += result.linear_iterations;
  stats_.newton_iterations += result.newton_iterations;
  stats_.solver_residual = std::max(stats_.solver_residual, result.residual);
  stats_.linear_residual = std::max(stats_.linear_residual, result.linear_residual);
  if (result.converged) return true;
  solver_failed_ = true;
  mark_unstable(step_number, -1, "solver", result.residual,
                "the implicit solve did not converge: velocity residual " +
                    format_number(result.residual) + " m/s after " +
                    std::to_string(result.newton_iterations) +
                    " Newton iterations (simulation.newton_tolerance " +
                    format_number(settings_.newton_tolerance) + " m/s; worst linear residual " +
                    format_number(result.linear_residual) + ")");
  return false;
}

// long: one block pass with its reduction in block order, then each check with its own message.
bool NativeSimulator::guard(std::int64_t step_number) {
  const std::size_t n = state_.positions.size();
  const Vec3* x = state_.positions.data();
  const Vec3* v = state_.velocities.data();
  // Per block: Σ|v|² and Σ coordinates (finite exactly when every value is, short of overflow)
  // and the block's fastest node (its first, as the scalar scan found it); combined in block order.
  guard_partials_.resize(block_count(n, kForceBlock));
  parallel_blocks(pool_.get(), n, kForceBlock, [&](std::size_t begin, std::size_t end) {
    GuardPartial p;
    for (std::size_t i = begin; i < end; ++i) {
      const double speed_sq = dot(v[i], v[i]);
      p.speed_sum += speed_sq;
      p.position_sum += (x[i].x + x[i].y) + x[i].z;
      if (!(speed_sq <= p.max_speed_sq)) {  // also catches NaN
        p.max_speed_sq = speed_sq;
        p.fastest = static_cast<std::int32_t>(i);
      }
    }
    guard_partials_[begin / kForceBlock] = p;
  });
  double speed_check = 0.0;
  double position_check = 0.0;
  double max_speed_sq = 0.0;
  std::int32_t fastest = -1;
  for (const GuardPartial& p : guard_partials_) {
    speed_check += p.speed_sum;
    position_check += p.position_sum;
    if (!(p.max_speed_sq <= max_speed_sq)) {
      max_speed_sq = p.max_speed_sq;
      fastest = p.fastest;
    }
  }
  // Non-finite values are rare: look for the culprit only when a sum says there is one.
  if (!std::isfinite(speed_check) || !std::isfinite(max_speed_sq)) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_finite(v[i])) {
        mark_unstable(step_number, static_cast<std::int32_t>(i), "velocity", norm(v[i]),
                      "non-finite velocity");
        return false;
      }
    }
  }
  const double limit = settings_.max_speed;
  if (max_speed_sq > limit * limit) {
    const double speed = std::sqrt(max_speed_sq);
    mark_unstable(step_number, fastest, "speed", speed,
                  "node speed " + format_number(speed) + " m/s exceeds simulation.max_speed " +
                      format_number(limit) + " m/s");
    return false;
  }
  if (!std::isfinite(position_check)) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_finite(x[i])) {
        mark_unstable(step_number, static_cast<std::int32_t>(i), "position", norm(x[i]),
                      "non-finite position");
        return false;
      }
    }
  }
  // The cached volume must equal what the pressure stage would compute: the same kernel.
  const double volume = pressure_.volume(model_, state_.positions, pool_.get());
  const double ratio = model_.rest_volume != 0.0 ? volume / model_.rest_volume : 0.0;
  // A pressurised body turned inside out (V ≤ 0) would be sucked flat by negative pressure.
  const bool inverted = model_.gas_amount != 0.0 && !(ratio > 0.0);
  if (inverted || !(ratio <= settings_.max_volume_ratio)) {
    mark_unstable(step_number, -1, "volume_ratio", ratio,
                  "volume ratio V/V0 = " + format_number(ratio) + " is outside (0, " +
                      format_number(settings_.max_volume_ratio) + "]");
    return false;
  }
  if (model_.volumetric() && !elements_healthy(step_number)) return false;
  cached_volume_ = volume;
  volume_valid_ = true;
  stats_.volume = volume;
  stats_.volume_ratio = ratio;
  stats_.pressure = volume != 0.0 ? model_.gas_amount / volume : 0.0;
  // The max strain and the kinetic energy cost a pass each; they are computed when last_stats() is
  // read, so callers that judge strain with the material monitor do not pay for it twice.
  strain_pending_ = true;
  kinetic_pending_ = true;
  return true;
}

bool NativeSimulator::elements_healthy(std::int64_t step_number) {
  // An inverted (or flat) element: the corotated force would push it back through, the
  // Neo-Hookean one stays finite, but either way the mesh no longer describes a body.
  const ElasticPass pass = smallest_volume_ratio(model_, state_.positions);
  if (pass.min_volume_ratio > kMinElementVolumeRatio) return true;
  const std::int32_t node = pass.smallest_element >= 0
                                ? model_.tets[static_cast<std::size_t>(pass.smallest_element)][0]
                                : -1;
  mark_unstable(step_number, node, "element_volume_ratio", pass.min_volume_ratio,
                "element " + std::to_string(pass.smallest_element) +
                    " is inverted or flat: det F = " + format_number(pass.min_volume_ratio) +
                    " (V/V0 of the element)");
  return false;
}

void NativeSimulator::hold_pinned() {
  for (std::size_t i = 0; i < model_.pinned.size(); ++i) {
    if (model_.pinned[i] == 0) continue;
    next_positions_[i] = state_.positions[i];
    next_velocities_[i] = Vec3{};
  }
}

void NativeSimulator::coupled_changed() {
  const double volume = model_volume(model_, state_.positions);
  cached_volume_ = volume;
  volume_valid_ = true;
  stats_.volume = volume;
  stats_.volume_ratio = model_.rest_volume != 0.0 ? volume / model_.rest_volume : 0.0;
  stats_.pressure = volume != 0.0 ? model_.gas_amount / volume : 0.0;
  stats_.kinetic_energy = 0.5 * twice_kinetic(model_.masses, state_.velocities);
  kinetic_pending_ = false;
  strain_pending_ = true;
}

void NativeSimulator::refresh_stats() {
  const std::span<const Vec3> x = state_.positions;
  const double volume = model_volume(model_, x);
  stats_.volume = volume;
  stats_.volume_ratio = model_.rest_volume != 0.0 ? volume / model_.rest_volume : 0.0;
  stats_.pressure = volume != 0.0 ? model_.gas_amount / volume : 0.0;
  stats_.kinetic_energy = 0.5 * twice_kinetic(model_.masses, state_.velocities);
  kinetic_pending_ = false;
  stats_.max_spring_strain = max_spring_strain(springs_.arrays(), x);
  strain_pending_ = false;
  stats_.contact_count = 0;
  stats_.edge_contact_count = 0;
  stats_.max_penetration = 0.0;
  stats_.solver_iterations = 0;
  stats_.newton_iterations = 0;
  stats_.solver_residual = 0.0;
  stats_.linear_residual = 0.0;
  stats_.substeps = 1;
  stats_.retries = 0;
  for (StageTime& stage : stats_.stages) stage.seconds = 0.0;
}

void NativeSimulator::mark_unstable(std::int64_t step_number, std::int32_t node,
                                    std::string quantity, double value,
                                    const std::string& message) {
  status_ = unstable_status(step_number, node, std::move(quantity), value, message);
}

}  // namespace native

}  // namespace softplan
