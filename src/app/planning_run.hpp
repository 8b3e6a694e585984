#pragma once
// The deformable-PRM loop of the seed ("PRM for Deformables") for scenes with a task: plan a
// point-robot path, follow it segment by segment on the simulator while the material monitor
// watches every step; when a segment breaks a constraint, remove that roadmap edge (and block
// the region where it broke), bring the body back to the segment's start milestone, replan from
// there and go on. Used by `softplan run` (command_run.cpp).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "softplan/base/exit_codes.hpp"
#include "softplan/follow/follower.hpp"
#include "softplan/plan/roadmap.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::app {

// How the body gets back to the last valid milestone after a broken segment.
enum class ReturnMode {
  kDrive,    // the follower drives it back (material checks off); a stalled return falls back
             // to restoring the milestone's snapshot
  kRestore,  // restore the simulator snapshot taken when the body arrived at the milestone
};

struct PlanningOptions {
  ReturnMode return_mode = ReturnMode::kDrive;
  // Radius (m) of the ball blocked around the centroid where a segment broke, so that every
  // edge through the failing place goes at once (ompl.md: one replan per edge otherwise).
  // < 0: the body's rest bounding radius; 0: remove only the failing edge. Always capped below
  // the distance to the milestone the body returns to and to the goal.
  double block_radius = -1.0;
  int growth_step = 250;  // milestones added per round while start and goal are unconnected
};

enum class PlanningOutcome {
  kSuccess,
  kNoSafePath,      // no route left in the roadmap within the milestone budget
  kReplanBudget,    // planner.max_replans broken segments
  kUnstable,        // the simulator reported numerical trouble
  kGoalNotReached,  // the follower stalled or simulated time ran out
  kBadInput,        // start or goal not clear of the obstacles by planner.clearance
};

[[nodiscard]] const char* planning_outcome_name(PlanningOutcome outcome);
[[nodiscard]] ExitCode planning_exit_code(PlanningOutcome outcome);

struct RemovedEdge {
  MilestoneId a = -1;  // the segment's start milestone
  MilestoneId b = -1;
  MilestoneId returned_to = -1;  // where the body went back to: a, or an earlier milestone on
                                 // its way when `a` lies within one body radius of `where`
  Vec3 from;                     // m
  Vec3 to;                       // m
  std::string constraint;        // "max_spring_strain" | "min_volume_ratio"
  double value = 0.0;            // the reading that broke it (strain, or V/V0)
  double limit = 0.0;
  Vec3 where;                 // m, centroid at the violating step
  double sim_time = 0.0;      // s, cumulative simulated time at the violation
  double block_radius = 0.0;  // m, ball blocked around `where`
  int edges_blocked = 0;      // edges removed with it (the failing one included)
};

struct PlanningResult {
  PlanningOutcome outcome = PlanningOutcome::kGoalNotReached;
  std::string message;            // one sentence: why it ended
  std::vector<MilestoneId> path;  // the last planned path (milestone ids)
  std::vector<Vec3> path_positions;
  std::vector<MilestoneId> visited;  // milestones the body arrived at, in order
  std::vector<RemovedEdge> removed_edges;
  int replans = 0;
  int returns_restored = 0;  // drive-back returns that fell back to a snapshot
  double sim_seconds = 0.0;  // cumulative (a snapshot restore does not rewind it)
  double wall_seconds = 0.0;
  std::int64_t steps = 0;
  double max_strain = 0.0;        // over every step
  double min_volume_ratio = 1.0;  // over every step
  Vec3 final_centroid;
  double distance_to_goal = 0.0;  // m, centroid to the goal
  std::size_t milestones = 0;
  std::size_t roadmap_edges = 0;
  double plan_seconds = 0.0;          // wall time in roadmap growth and queries
  std::optional<SimStatus> unstable;  // when kUnstable
};

// What the loop is doing at one step (trajectory rows, the progress line, frame recording).
struct PlanningStep {
  double sim_seconds = 0.0;  // cumulative simulated time, s
  const Simulator* sim = nullptr;
  const MaterialReading* reading = nullptr;
  MilestoneId from = -1;  // the segment being followed (or driven back along)
  MilestoneId to = -1;
  bool returning = false;  // driving back to a milestone after a broken segment
  int replans = 0;
  // The planner's state at this step, for drawing the roadmap overlay.
  const Roadmap* roadmap = nullptr;
  const std::vector<MilestoneId>* path = nullptr;           // the current planned path
  const std::vector<RemovedEdge>* removed_edges = nullptr;  // so far
};
using PlanningObserver = std::function<void(const PlanningStep& step)>;

// Runs the loop on `sim` (made for `scene`, body at task.start). scene.task must be set.
PlanningResult run_planning(const Scene& scene, Simulator& sim, const PlanningOptions& options,
                            const PlanningObserver& observer = {});

// The same with a plain per-step observer: (cumulative simulated seconds, simulator, reading).
using PlanningReadingObserver =
    std::function<void(double sim_seconds, const Simulator& sim, const MaterialReading& reading)>;
PlanningResult run_planning(const Scene& scene, Simulator& sim, const PlanningOptions& options,
                            const PlanningReadingObserver& observer);

// `softplan run` for a scene with a task.
struct PlanningRunArgs {
  std::string backend;                   // "" = scene.simulation.backend
  std::string out_dir;                   // report.json and trajectory.csv go here (created)
  std::optional<PlannerKind> planner;    // overrides planner.type
  std::optional<FollowerKind> follower;  // overrides follower.type
  std::optional<unsigned> seed;          // overrides planner.seed (and simulation.seed)
  PlanningOptions options;
  bool quiet = false;     // no summary line on stdout
  bool progress = false;  // a progress line on stderr (the CLI sets it when stderr is a TTY)
  std::function<void(const Simulator&)> on_step;  // after the initial state and every step
  // After every step with the planner's state (the roadmap overlay of `--frames`).
  std::function<void(const PlanningStep&)> on_planning_step;
};

// Runs the loop and writes DIR/report.json (report_json's fields plus: outcome, success,
// message, planner, follower, seed, path, removed_edges, replans, distance_to_goal, ...) and
// DIR/trajectory.csv (every step; extra columns segment_from, segment_to, returning). Returns the
// exit code of planning_exit_code(outcome), 2 for a scene the backend cannot take, 1 when the
// output cannot be written.
int planning_run(const Scene& scene, const PlanningRunArgs& args);

}  // namespace softplan::app
