#pragma once
// What every stepping loop of a run measures a step against (measured_step): the run's
// obstacles, the moving ones and simulation.contact_margin.

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/material_monitor.hpp"
#include "sim/measured_step.hpp"
#include "softplan/run/run_context.hpp"

namespace softplan::run {

[[nodiscard]] inline StepWatch step_watch(const RunContext& context) {
  return {&context.obstacles(), &context.moving_obstacles(),
          context.scene().simulation.contact_margin};
}

// The scene's `constraints` as the material monitor judges them: the same four limits for every
// loop that checks a step (the follower's, the kinodynamic planner's and its replay).
[[nodiscard]] inline MaterialLimits material_limits(const ConstraintSettings& c) {
  return {c.max_spring_strain, c.min_volume_ratio, c.max_principal_strain,
          c.min_element_volume_ratio};
}

}  // namespace softplan::run
