#include "sim/body_goal.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/body_rotation.hpp"

namespace softplan {

GoalSpec goal_spec(const TaskSettings& task) {
  return {task.goal, task.goal_tolerance, task.goal_test, task.goal_region, task.goal_orientation};
}

Vec3 current_body_axis(const GoalOrientation& orientation, const SoftBodyModel& model,
                       std::span<const Vec3> positions) {
  return best_fit_rotation(model.rest_positions, positions, model.masses) * orientation.body_axis;
}

GoalReading measure_goal(const GoalSpec& goal, const SoftBodyModel& model,
                         std::span<const Vec3> positions, const Vec3& centroid) {
  GoalReading r;
  if (goal.region.kind != GoalRegionKind::kNone) {
    for (const Vec3& p : positions)
      r.distance = std::max(r.distance, distance_outside(goal.region, p));
    r.position_reached = r.distance <= 0.0 && !positions.empty();
  } else if (goal.test == GoalTest::kCentroid) {
    r.distance = norm(centroid - goal.goal);
    r.position_reached = r.distance <= goal.tolerance;
  } else {
    r.distance = positions.empty() ? norm(centroid - goal.goal) : 1e300;
    for (const Vec3& p : positions) r.distance = std::min(r.distance, norm(p - goal.goal));
    r.position_reached = r.distance <= goal.tolerance;
  }
  if (goal.orientation.enabled) {
    r.orientation_error_deg =
        axis_angle_deg(current_body_axis(goal.orientation, model, positions),
                       goal.orientation.direction, goal.orientation.symmetric);
    r.orientation_reached = r.orientation_error_deg <= goal.orientation.tolerance_deg;
  }
  return r;
}

}  // namespace softplan
