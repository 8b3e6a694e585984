#include "run/step_recorder.hpp"

#include <algorithm>
#include <cstdio>
#include <span>

#include "sim/backend_parts.hpp"

namespace softplan::run {

void StepRecorder::record(const MaterialReading& reading, const SegmentInfo& segment,
                          const PlanView& plan) {
  const Simulator& sim = context_.simulator();
  const StepStats& last = sim.last_stats();
  StepRecord r;
  r.index = context_.clock().steps;
  r.time = context_.clock().time;
  r.centroid = mass_centroid(sim.model(), sim.positions());
  r.volume_ratio = reading.volume_ratio;
  r.max_spring_strain = reading.max_spring_strain;
  r.contacts = last.contact_count + last.edge_contact_count;
  r.kinetic_energy = last.kinetic_energy;
  r.max_penetration = reading.penetration.max_penetration;
  r.tunnelled_nodes = static_cast<std::int32_t>(reading.penetration.tunnelled.size());
  r.segment_from = segment.from;
  r.segment_to = segment.to;
  r.returning = segment.returning;
  r.replans = segment.replans;
  r.sim = &sim;
  r.plan = plan;

  if (r.index == 0) {
    stats_.min_volume_ratio = r.volume_ratio;
    stats_.max_spring_strain = r.max_spring_strain;
    stats_.max_penetration = r.max_penetration;
  } else {
    stats_.min_volume_ratio = std::min(stats_.min_volume_ratio, r.volume_ratio);
    stats_.max_spring_strain = std::max(stats_.max_spring_strain, r.max_spring_strain);
    stats_.max_penetration = std::max(stats_.max_penetration, r.max_penetration);
  }
  if (!reading.penetration.tunnelled.empty()) {
    if (stats_.first_tunnel_time < 0.0) stats_.first_tunnel_time = r.time;
    tunnelled_.resize(sim.model().node_count(), 0);
    for (const std::int32_t node : reading.penetration.tunnelled) {
      std::uint8_t& flag = tunnelled_[static_cast<std::size_t>(node)];
      stats_.tunnelled_nodes += flag == 0 ? 1 : 0;
      flag = 1;
    }
  }
  world_extremes(reading);
  if (sim.model().volumetric()) element_extremes(reading);
  r.soft_obstacles = world_states_;
  stats_.steps = r.index;
  if (last.substeps > 1) {
    ++stats_.substepped_steps;
    stats_.max_substeps = std::max(stats_.max_substeps, last.substeps);
  }
  if (r.index > 0) {
    stats_.retried_steps += last.retries > 0 ? 1 : 0;
    stats_.max_newton_iterations = std::max(stats_.max_newton_iterations, last.newton_iterations);
    stats_.newton_iterations += last.newton_iterations;
    stats_.linear_iterations += last.solver_iterations;
    stats_.max_linear_iterations = std::max(stats_.max_linear_iterations, last.solver_iterations);
    stats_.max_solver_residual = std::max(stats_.max_solver_residual, last.solver_residual);
  }
  stats_.sim_seconds = r.time;
  stats_.final_volume_ratio = r.volume_ratio;
  stats_.final_kinetic_energy = r.kinetic_energy;
  stats_.final_centroid = r.centroid;
  for (RunObserver* observer : observers_) observer->on_step(r);
}

void StepRecorder::record(const SegmentInfo& segment, const PlanView& plan) {
  const Simulator& sim = context_.simulator();
  const std::span<const Vec3> now = sim.positions();
  MaterialReading reading = measure_material(sim.model(), now);
  const bool one_step = previous_step_ >= 0 && sim.step_count() == previous_step_ + 1 &&
                        previous_.size() == now.size();
  const MovingStep moving{&context_.moving_obstacles(), one_step ? previous_time_ : sim.time(),
                          sim.time()};
  measure_penetration(context_.obstacles(), one_step ? std::span<const Vec3>(previous_) : now, now,
                      context_.scene().simulation.contact_margin, reading.penetration, scratch_,
                      moving);
  if (SoftWorldWatch::applies(sim)) world_.measure(sim, reading, one_step);
  previous_.assign(now.begin(), now.end());
  previous_step_ = sim.step_count();
  previous_time_ = sim.time();
  record(reading, segment, plan);
}

namespace {

// The centroid of `element`'s four corners now (m).
Vec3 element_centroid(const Simulator& sim, std::int32_t element) {
  const std::span<const Vec3> x = sim.positions();
  Vec3 sum;
  for (const std::int32_t v : sim.model().tets[static_cast<std::size_t>(element)])
    sum = sum + x[static_cast<std::size_t>(v)];
  return sum * 0.25;
}

}  // namespace

void StepRecorder::element_extremes(const MaterialReading& reading) {
  const Simulator& sim = context_.simulator();
  const double t = context_.clock().time;
  RunStats::ElementExtreme& strain = stats_.max_principal_strain;
  // `!(a <= b)` so that a NaN reading is kept rather than hidden.
  if (reading.worst_element >= 0 &&
      (strain.element < 0 || !(reading.max_principal_strain <= strain.value))) {
    strain = {reading.max_principal_strain, reading.worst_element,
              element_centroid(sim, reading.worst_element), t};
  }
  RunStats::ElementExtreme& volume = stats_.min_element_volume_ratio;
  if (reading.smallest_element >= 0 &&
      (volume.element < 0 || !(reading.min_element_volume_ratio >= volume.value))) {
    volume = {reading.min_element_volume_ratio, reading.smallest_element,
              element_centroid(sim, reading.smallest_element), t};
  }
}

void StepRecorder::world_extremes(const MaterialReading& reading) {
  const Simulator& sim = context_.simulator();
  const std::size_t count = sim.soft_obstacle_count();
  if (count == 0) return;
  std::span<const SoftObstacleReading> readings = reading.soft_obstacles;
  if (readings.size() != count) {  // a reading of the body alone: the world measured here
    world_readings_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const SoftBodyModel* model = sim.soft_obstacle_model(i);
      world_readings_[i] = model != nullptr
                               ? measure_soft_obstacle(*model, sim.soft_obstacle_positions(i))
                               : SoftObstacleReading{};
    }
    readings = world_readings_;
  }
  std::vector<SoftObstacleStats>& stats = stats_.soft_obstacles;
  if (stats.size() != count) {
    const std::vector<SoftObstacle>& scene = context_.scene().soft_obstacles;
    stats.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      stats[i].name = i < scene.size() ? scene[i].name : "soft_obstacle_" + std::to_string(i);
      stats[i].max_spring_strain = readings[i].max_spring_strain;
      stats[i].min_volume_ratio = readings[i].volume_ratio;
    }
    energy_floor_.assign(count, 0.0);
  }
  world_states_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    SoftObstacleStats& s = stats[i];
    const SoftObstacleReading& now = readings[i];
    const SoftBodyModel* model = sim.soft_obstacle_model(i);
    world_states_[i] = {
        model != nullptr ? mass_centroid(*model, sim.soft_obstacle_positions(i)) : Vec3{},
        now.volume_ratio, now.max_spring_strain, now.max_displacement, now.elastic_energy};
    s.max_spring_strain = std::max(s.max_spring_strain, now.max_spring_strain);
    s.min_volume_ratio = std::min(s.min_volume_ratio, now.volume_ratio);
    s.max_displacement = std::max(s.max_displacement, now.max_displacement);
    // A pressurised obstacle placed at its rest shape swells to its equilibrium first, which
    // lowers its energy below the rest shape's 0: what a contact puts in is the rise above the
    // lowest energy held before it.
    energy_floor_[i] = std::min(energy_floor_[i], now.elastic_energy);
    s.energy_absorbed = std::max(s.energy_absorbed, now.elastic_energy - energy_floor_[i]);
  }
}

void StepRecorder::planning(std::size_t milestones) {
  for (RunObserver* observer : observers_) observer->on_planning(milestones);
}

void StepRecorder::finish(RunResult& result) {
  if (result.stats.recoveries > 0) {
    char dt[32];
    std::snprintf(dt, sizeof dt, "%g s", result.stats.final_dt);
    result.warnings.push_back("simulation.recovery_halvings: the simulation went unstable " +
                              std::to_string(result.stats.recoveries) +
                              " time(s) and went on from the last snapshot at half the step "
                              "(dt at the end " +
                              dt + "); the trajectory repeats from there");
  }
  if (stats_.retried_steps > 0) {
    result.warnings.push_back(
        "simulation: " + std::to_string(stats_.retried_steps) + " of " +
        std::to_string(stats_.steps) +
        " steps did not converge at first (the implicit solve) and were retried from their "
        "start in smaller sub-steps");
  }
  if (stats_.substepped_steps > 0 && backend_traits(result.backend).substeps_thin_obstacles) {
    result.warnings.push_back(
        "simulation.dt: " + std::to_string(stats_.substepped_steps) + " of " +
        std::to_string(stats_.steps) + " steps were split into sub-steps (up to " +
        std::to_string(stats_.max_substeps) +
        ") to keep nodes from passing through thin obstacles; a smaller dt does the same "
        "everywhere");
  }
  for (RunObserver* observer : observers_) observer->on_finish(result);
}

}  // namespace softplan::run
