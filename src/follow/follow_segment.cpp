// The stepping loop shared by every follower: forces, step, material check, goal, stall.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "follow/follower.hpp"
#include "follow/soft_world_watch.hpp"
#include "sim/body_forces.hpp"
#include "sim/measured_step.hpp"

namespace softplan {
namespace {

Vec3 mass_mean(std::span<const Vec3> values, std::span<const double> masses, double total) {
  Vec3 sum;
  for (std::size_t i = 0; i < values.size(); ++i) sum += values[i] * masses[i];
  return total > 0.0 ? sum / total : Vec3{};
}

BodyView view(const Simulator& sim) {
  const SoftBodyModel& model = sim.model();
  BodyView body;
  body.positions = sim.positions();
  body.velocities = sim.velocities();
  body.masses = model.masses;
  body.total_mass = model.total_mass;
  body.centroid = mass_mean(body.positions, body.masses, body.total_mass);
  body.centroid_velocity = mass_mean(body.velocities, body.masses, body.total_mass);
  return body;
}

}  // namespace

bool StallDetector::update(double now, double remaining) {
  if (!started_ || remaining < ref_remaining_ - distance_) {
    started_ = true;
    ref_time_ = now;
    ref_remaining_ = remaining;
    return false;
  }
  return now - ref_time_ > time_;
}

Vec3 orientation_torque(const GoalOrientation& orientation, const SoftBodyModel& model,
                        std::span<const Vec3> positions, std::span<const Vec3> velocities,
                        const Vec3& centroid, double force) {
  const Vec3 axis = current_body_axis(orientation, model, positions);
  Vec3 target = orientation.direction;
  if (orientation.symmetric && dot(axis, target) < 0.0) target = -target;
  const double stiffness = force * model.bounding_radius;
  const double inertia = isotropic_inertia(model, positions, centroid);
  const double damping = 2.0 * std::sqrt(stiffness * inertia);
  Vec3 turn = cross(axis, target);
  if (norm(turn) < 1e-6 && dot(axis, target) < 0.0) {
    // Exactly reversed (only possible without symmetry): any perpendicular turns it, at full
    // strength (sin 90°).
    turn = cross(axis, std::abs(axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0});
    turn = normalized(turn);
  }
  return stiffness * turn - damping * angular_velocity(model, positions, velocities, centroid);
}

SegmentResult follow_segment(Simulator& sim, Follower& follower, const PathSegment& segment,
                             const GoalSpec& goal, const FollowLimits& limits, double dt,
                             const StepObserver& observer) {
  SegmentResult result;
  follower.begin_segment(sim, segment);
  StallDetector stall(limits.stall_time, limits.stall_distance);
  std::vector<Vec3> forces(sim.model().node_count());
  const StepWatch watch{limits.obstacles, limits.moving, limits.penetration_margin};
  StepScratch scratch;
  result.reading = measure_material(sim.model(), sim.positions());
  SoftWorldWatch world(limits.soft_obstacles, limits.penetration_margin);
  SoftWorldWatch* const soft = SoftWorldWatch::applies(sim) ? &world : nullptr;
  if (soft != nullptr) {
    world.measure(sim, result.reading, false);
    world.hold_from(result.reading.soft_obstacles);
  }
  MaterialViolation world_violation = MaterialViolation::kNone;
  for (;;) {
    const BodyView body = view(sim);
    if (goal_reached(goal, sim.model(), body.positions, body.centroid)) {
      result.outcome = SegmentOutcome::kGoalReached;
      break;
    }
    if (!segment.is_last && (follower.segment_done(body) ||
                             (limits.arrive_tolerance > 0.0 &&
                              norm(body.centroid - segment.to) <= limits.arrive_tolerance))) {
      result.outcome = SegmentOutcome::kArrived;
      break;
    }
    if (sim.time() >= limits.max_time) {
      result.outcome = SegmentOutcome::kTimeUp;
      break;
    }
    if (limits.stop && limits.stop()) {
      result.outcome = SegmentOutcome::kStopped;
      break;
    }
    const double remaining =
        segment.is_last ? norm(body.centroid - goal.goal) : norm(body.centroid - segment.to);
    if (stall.update(sim.time(), remaining)) {
      result.outcome = SegmentOutcome::kStalled;
      break;
    }
    std::fill(forces.begin(), forces.end(), Vec3{});
    follower.compute(sim, body, dt, forces);
    if (goal.orientation.enabled && segment.is_last && limits.assist_force > 0.0 &&
        norm(body.centroid - goal.goal) <= kOrientationAssistRadii * sim.model().bounding_radius)
      add_torque(sim.model(), body.positions, body.centroid,
                 orientation_torque(goal.orientation, sim.model(), body.positions, body.velocities,
                                    body.centroid, limits.assist_force),
                 forces);
    sim.set_external_forces(forces);
    const bool stepped =
        watched_step(sim, dt, watch, soft, result.reading, scratch, world_violation);
    ++result.steps;
    if (!stepped) {
      result.outcome = SegmentOutcome::kUnstable;
      break;
    }
    if (observer) observer(sim, result.reading);
    if (limits.check_material) {
      result.violation = check_material(result.reading, limits.material);
      if (result.violation == MaterialViolation::kNone) result.violation = world_violation;
    } else if (!result.reading.penetration.tunnelled.empty()) {
      result.violation = MaterialViolation::kTunnelled;
    }
    if (result.violation != MaterialViolation::kNone) {
      result.outcome = SegmentOutcome::kViolated;
      break;
    }
  }
  follower.end_segment(sim);
  result.centroid = view(sim).centroid;
  return result;
}

}  // namespace softplan
