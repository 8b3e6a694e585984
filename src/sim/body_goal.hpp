#pragma once
// The goal test of a task, judged from the body's nodes (the same for every backend, every
// follower and the kinodynamic planners): a point with a tolerance (the centroid, or any node),
// or a region the whole body must be inside; optionally a body axis to align (docs/planning.md,
// "Goal regions and orientation").

#include <span>

#include "scene/goal_region.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/goal_reading.hpp"

namespace softplan {

struct GoalSpec {
  Vec3 goal;               // m
  double tolerance = 0.1;  // m
  GoalTest test = GoalTest::kCentroid;
  GoalRegion region;  // kind kNone: the point test above
  GoalOrientation orientation;
};

[[nodiscard]] GoalSpec goal_spec(const TaskSettings& task);

// `positions` #V (m), `centroid` their mass-weighted mean. The orientation is the best-fit
// rotation of the nodes onto model.rest_positions (best_fit_rotation).
[[nodiscard]] GoalReading measure_goal(const GoalSpec& goal, const SoftBodyModel& model,
                                       std::span<const Vec3> positions, const Vec3& centroid);

[[nodiscard]] inline bool goal_reached(const GoalSpec& goal, const SoftBodyModel& model,
                                       std::span<const Vec3> positions, const Vec3& centroid) {
  return measure_goal(goal, model, positions, centroid).reached();
}

// The body axis of goal.orientation as it points now (unit, world): R · body_axis.
[[nodiscard]] Vec3 current_body_axis(const GoalOrientation& orientation, const SoftBodyModel& model,
                                     std::span<const Vec3> positions);

}  // namespace softplan
