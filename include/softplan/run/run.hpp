#pragma once
/// @file
/// The three drivers of a run. Each steps the context's simulator, measures every state once into
/// a StepRecord handed to the observers, and returns the result in memory; nothing is written to
/// disk here (the CLI serialises the result: report_json.hpp).
///
///   run_free      a scene without a task (the drop scenes): simulation.max_time of free motion.
///   run_kinodynamic  plans with the simulator itself (OMPL's control planners) and replays the
///                 control sequence it found.
///   run_planning  the deformable-PRM loop (the original report, "PRM for Deformables"): plan a
///                 point-robot path, follow it segment by segment while the material monitor
///                 watches every step; when a segment breaks a constraint, remove that roadmap
///                 edge (and block the region where it broke), bring the body back to an earlier
///                 milestone, replan from there and go on.
///
/// All three end early, with a complete result, when simulation.max_wall_seconds has passed
/// (kTimeBudget) or the context's interrupt flag is set (kInterrupted).

#include "softplan/run/run_context.hpp"
#include "softplan/run/run_observer.hpp"
#include "softplan/run/run_result.hpp"

/// Running a scene: the drivers (run_free, run_planning, run_kinodynamic), their context,
/// observers and in-memory result, and its serialisation as report.json.
namespace softplan::run {

/// simulation.recovery_halvings in a free run: the checkpoint a guard trip restores is at most
/// this many steps old.
inline constexpr std::int64_t kRecoveryCheckpointSteps = 100;

/// How run_planning handles a broken segment, and its roadmap cache (the CLI's options; not
/// scene keys).
struct PlanningOptions {
  ReturnMode return_mode = ReturnMode::kDrive;  ///< how the body gets back to a milestone
  /// Radius (m) of the ball blocked around a place where planner.passage_attempts segments
  /// failed, so that every edge through it goes at once (docs/planning.md). < 0: the body's rest
  /// bounding radius plus planner.clearance; 0: never seal a place, remove only failing edges.
  /// Always capped below the distance to the milestone the body returns to and to the goal.
  double block_radius = -1.0;
  /// A folder for the roadmap cache (roadmap_cache.hpp); empty: no cache.
  std::string roadmap_cache_dir;
};

/// Simulates a scene without a task for simulation.max_time of free motion, recording every
/// step. Outcome kCompleted, or kTunnelled (a node passed through an obstacle), kUnstable,
/// kTimeBudget or kInterrupted.
RunResult run_free(RunContext& context, Observers observers = {});

/// The deformable-PRM loop (see the file comment).
/// context.scene().task must be set. A kinodynamic planner.type (its registry entry's traits)
/// runs run_kinodynamic instead. Outcome kSuccess or a failure of the taxonomy (RunOutcome).
RunResult run_planning(RunContext& context, const PlanningOptions& options = {},
                       Observers observers = {});

/// The kinodynamic run: a control sequence planned with the simulator in the loop
/// (plan_kinodynamic), then replayed from the start with every step recorded. Needs a task.
RunResult run_kinodynamic(RunContext& context, Observers observers = {});

/// run_planning for a scene with a task, run_free otherwise.
RunResult run_scene(RunContext& context, const PlanningOptions& options = {},
                    Observers observers = {});

}  // namespace softplan::run
