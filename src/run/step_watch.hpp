#pragma once
// What every stepping loop of a run measures a step against (measured_step): the run's
// obstacles, the moving ones and simulation.contact_margin.

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/measured_step.hpp"
#include "softplan/run/run_context.hpp"

namespace softplan::run {

[[nodiscard]] inline StepWatch step_watch(const RunContext& context) {
  return {&context.obstacles(), &context.moving_obstacles(),
          context.scene().simulation.contact_margin};
}

}  // namespace softplan::run
