#pragma once
// The two drivers of a run. Each steps the context's simulator, measures every state once into a
// StepRecord handed to the observers, and returns the result in memory; nothing is written to
// disk here (the CLI serialises the result: report_json.hpp).
//
//   run_free      a scene without a task (the drop scenes): simulation.max_time of free motion.
//   run_planning  the deformable-PRM loop (the original report, "PRM for Deformables"): plan a
//                 point-robot path, follow it segment by segment while the material monitor
//                 watches every step; when a segment breaks a constraint, remove that roadmap
//                 edge (and block the region where it broke), bring the body back to an earlier
//                 milestone, replan from there and go on.

#include "softplan/run/run_context.hpp"
#include "softplan/run/run_observer.hpp"
#include "softplan/run/run_result.hpp"

namespace softplan::run {

struct PlanningOptions {
  ReturnMode return_mode = ReturnMode::kDrive;
  // Radius (m) of the ball blocked around the centroid where a segment broke, so that every
  // edge through the failing place goes at once (one replan per edge otherwise: docs/planning.md).
  // < 0: the body's rest bounding radius; 0: remove only the failing edge. Always capped below
  // the distance to the milestone the body returns to and to the goal.
  double block_radius = -1.0;
  int growth_step = 250;  // milestones added per round while start and goal are unconnected
};

RunResult run_free(RunContext& context, Observers observers = {});

// context.scene().task must be set.
RunResult run_planning(RunContext& context, const PlanningOptions& options = {},
                       Observers observers = {});

// run_planning for a scene with a task, run_free otherwise.
RunResult run_scene(RunContext& context, const PlanningOptions& options = {},
                    Observers observers = {});

}  // namespace softplan::run
