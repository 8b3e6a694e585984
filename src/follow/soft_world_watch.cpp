#include "follow/soft_world_watch.hpp"

#include <algorithm>

namespace softplan {

void SoftWorldWatch::remember(const Simulator& sim) {
  const std::size_t count = sim.soft_obstacle_count();
  if (closed_.size() != count) {
    closed_.assign(count, 0);
    for (std::size_t i = 0; i < count; ++i) {
      const SoftBodyModel* model = sim.soft_obstacle_model(i);
      closed_[i] = model != nullptr && is_closed_surface(model->faces) ? 1 : 0;
    }
  }
  const std::span<const Vec3> robot = sim.positions();
  continues_ = remembered_ && std::equal(robot.begin(), robot.end(), robot_.begin(), robot_.end());
  robot_.assign(robot.begin(), robot.end());
  bodies_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::span<const Vec3> x = sim.soft_obstacle_positions(i);
    continues_ = continues_ && std::equal(x.begin(), x.end(), bodies_[i].begin(), bodies_[i].end());
    bodies_[i].assign(x.begin(), x.end());
  }
  remembered_ = true;
}

MaterialViolation SoftWorldWatch::measure(const Simulator& sim, MaterialReading& reading,
                                          bool stepped) {
  const std::size_t count = sim.soft_obstacle_count();
  reading.soft_obstacles.resize(count);
  reading.broken_obstacle = -1;
  MaterialViolation violation = MaterialViolation::kNone;
  const bool crossings = stepped && remembered_ && bodies_.size() == count;
  scratch_.resize(count);
  if (!stepped)  // a state without its step: who was inside what is not known from here
    for (SoftPenetrationScratch& s : scratch_) s.entries.clear();
  for (std::size_t i = 0; i < count; ++i) {
    const SoftBodyModel* model = sim.soft_obstacle_model(i);
    const std::span<const Vec3> x = sim.soft_obstacle_positions(i);
    if (model == nullptr) {
      reading.soft_obstacles[i] = {};
      continue;
    }
    reading.soft_obstacles[i] = measure_soft_obstacle(*model, x);
    if (i < obstacles_.size() && violation == MaterialViolation::kNone) {
      const SoftObstacleLimits& limits = i < held_.size() ? held_[i] : obstacles_[i].limits;
      violation = check_soft_obstacle(reading.soft_obstacles[i], limits);
      if (violation != MaterialViolation::kNone)
        reading.broken_obstacle = static_cast<std::int32_t>(i);
    }
    if (crossings && bodies_[i].size() == x.size()) {
      const SoftSurfaceStep surface{model->faces, bodies_[i], x, closed_[i] != 0};
      measure_soft_penetration(surface, robot_, sim.positions(), slack_, reading.penetration,
                               scratch_[i], continues_);
    }
  }
  remember(sim);
  continues_ = true;  // what the next step starts from is what was just measured
  return violation;
}

void SoftWorldWatch::hold_from(std::span<const SoftObstacleReading> start) {
  held_.clear();
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    SoftObstacleLimits limits = obstacles_[i].limits;
    if (i < start.size() && limits.max_spring_strain)
      limits.max_spring_strain = std::max(*limits.max_spring_strain, start[i].max_spring_strain);
    if (i < start.size() && limits.min_volume_ratio)
      limits.min_volume_ratio = std::min(*limits.min_volume_ratio, start[i].volume_ratio);
    held_.push_back(limits);
  }
}

bool watched_step(Simulator& sim, double dt, const StepWatch& watch, SoftWorldWatch* world,
                  MaterialReading& reading, StepScratch& scratch, MaterialViolation& violation) {
  violation = MaterialViolation::kNone;
  const bool soft = world != nullptr && SoftWorldWatch::applies(sim);
  if (soft) world->remember(sim);
  if (!measured_step(sim, dt, watch, reading, scratch)) return false;
  if (soft) violation = world->measure(sim, reading, true);
  return true;
}

}  // namespace softplan
