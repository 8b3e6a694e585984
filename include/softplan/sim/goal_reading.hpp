#pragma once
/// @file
/// The body against the whole goal test of a task: position (a point or a region) and, when the
/// task has one, orientation.

namespace softplan {

/// How far the body is from satisfying the goal test.
struct GoalReading {
  /// m. Point goal: the centroid's distance to the goal point (any_node: the nearest node's).
  /// Region goal: how far the farthest node is outside the region (0 when all are inside).
  double distance = 0.0;
  bool position_reached = false;       ///< within task.goal_tolerance (or inside the region)
  double orientation_error_deg = 0.0;  ///< degrees off the goal direction; 0 without one
  bool orientation_reached = true;     ///< within the orientation tolerance (true without one)
  /// Whether the whole goal test passes: position and orientation.
  [[nodiscard]] bool reached() const { return position_reached && orientation_reached; }
};

}  // namespace softplan
