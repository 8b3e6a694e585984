#pragma once
/// @file
/// RunResult: everything a run produced, in memory. report.json is a serialisation of it
/// (report_json.hpp); `compare`, `bench` and embedding programs read it directly. SI units.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "softplan/base/exit_codes.hpp"
#include "softplan/plan/plan_records.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/goal_reading.hpp"
#include "softplan/sim/step_stats.hpp"

namespace softplan::run {

/// How a run ended: success, or the failure taxonomy of docs/planning.md ("Why a run failed"),
/// each with its own exit code (exit_code()).
enum class RunOutcome {
  kCompleted,      ///< a free run reached simulation.max_time
  kSuccess,        ///< a planning run reached its goal (or started within its tolerance)
  kNoSafePath,     ///< routes existed; every one broke a material limit or stalled the body
  kRoadmapBudget,  ///< start and goal never connected within planner.max_milestones/max_seconds
  kReplanBudget,   ///< planner.max_replans failed segments
  kUnstable,       ///< the simulator reported numerical trouble
  kTimeBudget,     ///< simulation.max_time or simulation.max_wall_seconds ran out
  kInterrupted,    ///< SIGINT/SIGTERM (RunContext::set_interrupt)
  kBadInput,       ///< the task's start or goal is not clear of the obstacles
  kTunnelled,      ///< a free run reached simulation.max_time, but body nodes passed through an
                   ///< obstacle on the way (RunStats::tunnelled_nodes)
};

/// The process exit code of an outcome: kCompleted and kSuccess 0, each failure its own
/// (ExitCode; kInterrupted 130 — RunResult::exit_status names the signal).
[[nodiscard]] ExitCode exit_code(RunOutcome outcome);
/// The report's name of `outcome` (report.json: outcome), e.g. "success", "no_safe_path".
[[nodiscard]] std::string_view outcome_name(RunOutcome outcome);

/// How the body gets back to the last valid milestone after a broken segment.
enum class ReturnMode {
  kDrive,    ///< the follower drives it back (material checks off); a stalled return falls back
             ///< to restoring the milestone's snapshot
  kRestore,  ///< restore the simulator snapshot taken when the body arrived at the milestone
};

/// One soft obstacle's extremes over every recorded state (report.json: soft_obstacles[]).
struct SoftObstacleStats {
  std::string name;                ///< the obstacle's `name`
  double max_spring_strain = 0.0;  ///< the largest (L − L0)/L0 of any of its springs
  double min_volume_ratio = 1.0;   ///< the smallest V / V0 (1 for a sheet: it encloses nothing)
  double max_displacement = 0.0;   ///< m, the farthest any node got from its rest position
  /// J, the largest rise of its elastic energy above the lowest it had held before: the energy
  /// E = Σ ½ k (L − L0)² over its springs (bending included) plus its gas's isothermal work
  /// nRT ln(V0 / V) (docs/outputs.md).
  double energy_absorbed = 0.0;
};

/// Extremes and final values over every recorded state (the initial one and each step).
struct RunStats {
  std::int64_t steps = 0;     ///< simulator steps taken in the run (RunClock::steps)
  double sim_seconds = 0.0;   ///< the run clock: cumulative, a snapshot restore does not rewind it
                              ///< (s, RunClock::time at the end)
  double wall_seconds = 0.0;  ///< s, wall time of the whole run, planning included
  double min_volume_ratio = 1.0;      ///< the smallest V / V0 of any recorded state
  double max_spring_strain = 0.0;     ///< the largest (L − L0)/L0 of any spring in any state
  double max_penetration = 0.0;       ///< m (material_monitor's measure_penetration, every step)
  std::int32_t tunnelled_nodes = 0;   ///< distinct nodes that tunnelled at least once in the run
  double first_tunnel_time = -1.0;    ///< s, run clock of the first step with one; -1: none
  std::int64_t substepped_steps = 0;  ///< steps the backend split into sub-steps
  std::int32_t max_substeps = 1;      ///< the most sub-steps of one step
  std::int64_t retried_steps = 0;     ///< steps retried in more sub-steps (StepStats::retries)
  std::int32_t recoveries = 0;        ///< guard trips recovered (simulation.recovery_halvings)
  double final_dt = 0.0;              ///< s, dt at the end (halved once per recovery)
  /// @name Implicit solver
  /// The implicit integrator's solver, over all steps (zero for the explicit ones).
  /// @{
  std::int32_t max_newton_iterations = 0;  ///< the most Newton iterations of one step
  std::int64_t newton_iterations = 0;      ///< summed
                                           ///< (Newton iterations over all steps)
  std::int64_t linear_iterations = 0;      ///< summed
                                           ///< (conjugate-gradient iterations over all steps)
  std::int32_t max_linear_iterations = 0;  ///< the most CG iterations of one step
  double max_solver_residual = 0.0;        ///< m/s, the largest final velocity residual of a step
  /// @}
  double final_volume_ratio = 1.0;    ///< V / V0 of the last recorded state
  double final_kinetic_energy = 0.0;  ///< J, of the last recorded state
  Vec3 final_centroid;                ///< m, mass-weighted centroid of the last recorded state
  /// Each soft obstacle over the run (report.json: soft_obstacles), in scene order; empty in a
  /// world without soft obstacles.
  std::vector<SoftObstacleStats> soft_obstacles;
  /// A volumetric body's worst element over the run (report.json: body).
  struct ElementExtreme {
    double value = 0.0;         ///< the extreme (|σ − 1|, or V/V0)
    std::int32_t element = -1;  ///< index into the body's tets; -1: none (a pressure body)
    Vec3 where;                 ///< m, the element's centroid then
    double time = 0.0;          ///< s, the run clock then
  };
  ElementExtreme max_principal_strain;  ///< the largest |σ − 1|, any element and state
  ElementExtreme min_element_volume_ratio{1.0, -1, {}, 0.0};  ///< the smallest element det F
};

/// What broke a segment (report.json: removed_edges[].constraint).
enum class BrokenConstraint {
  kMaxSpringStrain,     ///< constraints.max_spring_strain
  kMinVolumeRatio,      ///< constraints.min_volume_ratio
  kStall,               ///< the follower stalled (follower.stall_time, stall_distance)
  kTunnelled,           ///< body nodes passed through an obstacle in one step
  kSoftObstacleStrain,  ///< a soft obstacle's limits.max_spring_strain (RemovedEdge::soft_obstacle)
  kSoftObstacleVolume,  ///< a soft obstacle's limits.min_volume_ratio (RemovedEdge::soft_obstacle)
  kMaxPrincipalStrain,  ///< constraints.max_principal_strain (a volumetric body's elements)
  kMinElementVolumeRatio,  ///< constraints.min_element_volume_ratio (an element's det F)
};

/// One failed segment of a planning run (report.json: planning.removed_edges): the constraint it
/// broke, where, and what was taken out of the roadmap.
struct RemovedEdge {
  MilestoneId a = -1;            ///< the segment's start milestone
  MilestoneId b = -1;            ///< the segment's end milestone
  MilestoneId returned_to = -1;  ///< where the body went back to: a, or an earlier milestone on
                                 ///< its way when `a` lies within one body radius of `where`
  Vec3 from;                     ///< m, milestone a's position
  Vec3 to;                       ///< m, milestone b's position
  BrokenConstraint constraint = BrokenConstraint::kMaxSpringStrain;  ///< the limit broken
  double value = 0.0;  ///< the reading that broke it (strain, V/V0, for a stall the distance (m)
                       ///< still to go, for tunnelling the nodes that tunnelled in the step)
  double limit = 0.0;  ///< the limit (for a stall: follower.stall_distance; tunnelling: 0)
  bool edge_removed = false;  ///< false while the edge has planner.edge_attempts left
  int failures_here = 0;      ///< failures so far at this place (counting this one)
  Vec3 where;                 ///< m, centroid at the violating step
  double sim_time = 0.0;      ///< s, run clock at the violation
  double block_radius = 0.0;  ///< m, ball blocked around `where` (0: the place is not sealed yet)
  int edges_blocked = 0;      ///< edges removed with it (the failing one included)
  std::string soft_obstacle;  ///< the soft obstacle that broke its limits ("" for the body's own)
};

/// What became of planner.initial_milestones and the roadmap cache (planner_trace.cache).
enum class RoadmapCacheState {
  kOff,       ///< no cache used (no --roadmap-cache, or rrt_connect)
  kHit,       ///< the initial roadmap came from the cache
  kMiss,      ///< no entry: grown (and stored when complete)
  kStale,     ///< an entry whose key no longer matches: grown again
  kUnusable,  ///< an entry that could not be read: grown again
};

/// What the point-robot planner tried (report.json: planner_trace).
struct PlannerTrace {
  SamplerKind sampler = SamplerKind::kUniform;  ///< planner.sampler used
  RoadmapCounters counters;        ///< sampler calls, milestones grown, edge checks, RRT queries
  int rounds = 0;                  ///< growth rounds while start and goal were unconnected
  int searches = 0;                ///< shortest-path searches
  int routes_found = 0;            ///< paths planned (the first and every replan's)
  bool direct_connection = false;  ///< the straight start–goal segment was valid for the point
  RoadmapCacheState cache = RoadmapCacheState::kOff;  ///< what the roadmap cache did
  std::string cache_note;  ///< why a cache entry was not used or not written
};

/// The setting whose budget ran out (report.json: failure.budget, named by its scene key).
enum class BudgetSetting {
  kNone,              ///< no budget ran out (the failure had another cause)
  kMaxMilestones,     ///< planner.max_milestones
  kMaxSeconds,        ///< planner.max_seconds
  kRrtMaxIterations,  ///< planner.rrt_max_iterations
  kMaxReplans,        ///< planner.max_replans
  kMaxPropagations,   ///< planner.kinodynamic.max_propagations
  kMaxTime,           ///< simulation.max_time
  kMaxWallSeconds,    ///< simulation.max_wall_seconds
};

/// Why a run that did not succeed ended, with the counts behind the verdict. The outcome, the
/// replans, the routes found and the roadmap's size are the RunResult's and PlanningReport's.
struct FailureReport {
  BudgetSetting budget = BudgetSetting::kNone;  ///< the setting that ran out, if one did
  std::string hint;                             ///< what the user might change
  int max_replans = 0;                          ///< planner.max_replans
  /// Failed segments for max_spring_strain; like the three below, it counts every failed-segment
  /// record of that constraint (RemovedEdge), also those that left the edge in place.
  int removed_strain = 0;
  int removed_volume = 0;     ///< ... for min_volume_ratio
  int removed_stall = 0;      ///< ... for a stalled follower
  int removed_tunnelled = 0;  ///< ... for a step in which a node tunnelled
  int regions_blocked = 0;    ///< failures that sealed a place (RemovedEdge::block_radius > 0)
  int max_milestones = 0;     ///< planner.max_milestones
  int removed_soft_obstacle_strain = 0;  ///< ... for a soft obstacle's max_spring_strain
  int removed_soft_obstacle_volume = 0;  ///< ... for a soft obstacle's min_volume_ratio
  int removed_principal_strain = 0;      ///< ... for max_principal_strain (volumetric bodies)
  int removed_element_volume = 0;        ///< ... for min_element_volume_ratio (volumetric bodies)
  /// The soft obstacles a failed segment damaged (broke their limits), in order of first damage.
  std::vector<std::string> damaged_soft_obstacles;

  /// The failed segments that broke `c` (one of the counts above).
  [[nodiscard]] int failures_for(BrokenConstraint c) const;
};

/// What a kinodynamic planner did (report.json: planning.kinodynamic), and the control sequence
/// the run replayed.
struct KinodynamicTrace {
  std::vector<ControlStep> controls;  ///< as replayed, from the start
  int sim_steps_per_step = 1;         ///< simulator steps in one propagation step (≥ 1)
  double step_duration = 0.0;         ///< s, one propagation step (sim_steps_per_step · dt)
  KinodynamicEnd end = KinodynamicEnd::kBudget;  ///< why planning stopped (solved, budget, ...)
  double plan_goal_distance = 0.0;               ///< m, the planner's goal cost at the plan's end
  std::int64_t propagations = 0;          ///< propagation steps run (each restores or continues)
  std::int64_t invalid_propagations = 0;  ///< ... that ended at a broken limit
  std::int64_t restores = 0;              ///< snapshot restores (a continued chain needs none)
  std::int64_t planning_sim_steps = 0;    ///< simulator steps taken while planning
  std::size_t tree_states = 0;            ///< states the planner kept
  std::size_t peak_snapshots = 0;         ///< snapshots alive at once, at most
  std::size_t snapshot_bytes = 0;         ///< bytes of one snapshot's state arrays (positions +
                                          ///< velocities)
  /// The replay ended where the plan did: the same goal verdict, no limit broken on the way.
  bool replay_matched = true;
};

/// What the point-robot loop did about moving obstacles (report.json: planning "moving_obstacles").
struct MovingObstacleTrace {
  MovingObstaclePolicy policy = MovingObstaclePolicy::kWait;  ///< planner.moving_obstacles
  int waits = 0;              ///< times the body was held at a milestone for a moving obstacle
  double wait_seconds = 0.0;  ///< s of simulated time spent holding
  int temporary_blocks = 0;   ///< edges taken out for planner.wait_time
  int edges_restored = 0;     ///< ... and put back once that time had passed
};

/// What a planning run adds.
struct PlanningReport {
  PlannerKind planner = PlannerKind::kPrm;        ///< planner.type used (after overrides)
  FollowerKind follower = FollowerKind::kHybrid;  ///< follower.type used (after overrides)
  ReturnMode return_mode = ReturnMode::kDrive;    ///< PlanningOptions::return_mode used
  TaskSettings task;                              ///< the scene's task: start, goal and test
  ConstraintSettings limits;                      ///< the material limits segments were held to
  std::vector<MilestoneId> path;                  ///< the last planned path (milestone ids)
  std::vector<Vec3> path_positions;        ///< m, the positions of `path`'s milestones, in order
  std::vector<MilestoneId> visited;        ///< milestones the body arrived at, in order
  std::vector<RemovedEdge> removed_edges;  ///< every failed segment, in order
  int replans = 0;           ///< failed segments that led to a replan (at most planner.max_replans)
  int returns_restored = 0;  ///< drive-back returns that fell back to a snapshot
  /// m, final centroid to the goal (goal region: farthest node out)
  double distance_to_goal = 0.0;
  /// The final body against the whole goal test (measure_goal): with a goal region, how far the
  /// farthest node is outside it; with a goal orientation, the angle (degrees) off the direction.
  GoalReading final_goal;
  std::optional<KinodynamicTrace> kinodynamic;  ///< kinodynamic planners only
  std::optional<MovingObstacleTrace> moving;    ///< scenes with moving obstacles (point robot)
  std::size_t milestones = 0;                   ///< milestones in the roadmap at the end
  std::size_t roadmap_edges = 0;                ///< edges in the roadmap at the end
  double plan_seconds = 0.0;                    ///< wall time in roadmap growth and queries, s
  PlannerTrace trace;                           ///< what the point-robot planner tried
  /// @name Final roadmap
  /// The roadmap as the run left it (for plots and the Python API; not in report.json).
  /// @{
  std::vector<Vec3> final_milestones;    ///< #milestones, indexed by MilestoneId, m
  std::vector<RoadmapEdge> final_edges;  ///< sorted by (a, b); removed edges are gone
  /// @}
  /// J, the deformation-cost estimate summed over the last planned path (docs/planning.md,
  /// "Deformation cost"); only in scenes with soft obstacles.
  std::optional<double> planned_deformation_energy;

  [[nodiscard]] double path_length() const;  ///< m, the last path's polyline
};

/// Everything one run produced, in memory (see the file comment); report_json() writes it out.
struct RunResult {
  RunOutcome outcome = RunOutcome::kCompleted;  ///< how the run ended (exit code: exit_status())
  std::string message;                          ///< one sentence: why it ended
  std::string scene_path;                       ///< the scene file (Scene::source_path)
  std::string scene_name;                       ///< the scene's name (Scene::name)
  std::string backend;  ///< the simulator backend that ran ("native", "bullet")
  Integrator integrator = Integrator::kSemiImplicitEuler;  ///< simulation.integrator used
  double dt = 0.0;                                         ///< s
                    ///< (the time step used at the start: simulation.dt, or dt: auto's value)
  /// @name dt: auto
  /// `dt: auto`: the estimate dt came from (stable_dt: the integrator's limit, infinity for
  /// backward Euler; omega_max: the fastest mode, rad/s).
  /// @{
  bool dt_auto = false;    ///< whether the scene asked for `dt: auto`
  double stable_dt = 0.0;  ///< s, the integrator's estimated stability limit (infinity: none)
  double omega_max = 0.0;  ///< rad/s, the body's fastest mode
  /// @}
  std::size_t nodes = 0;                   ///< the body's node count #V
  std::size_t elements = 0;                ///< a volumetric body's tets (0: a pressure body)
  unsigned seed = 1;                       ///< planner.seed (= simulation.seed)
  int threads = 1;                         ///< the threads one step used (Simulator::threads)
  RunStats stats;                          ///< extremes and final values over every recorded state
  std::optional<SimStatus> instability;    ///< when kUnstable: step, node, quantity
  std::optional<PlanningReport> planning;  ///< scenes with a task
  std::optional<FailureReport> failure;    ///< planning runs that did not succeed
  int interrupt_signal = 0;                ///< kInterrupted: the flag's value (the signal's number)
  /// What this run did only approximately ("key: message"): the backend's warnings at setup
  /// (Bullet's capped stiffness, inflation beyond its calibrated range, …) and sub-stepping.
  /// `--strict` exits 2 when there are any.
  std::vector<std::string> warnings;

  /// The process exit status for this result: exit_code(outcome), except that an interrupted
  /// run exits 128 + the signal's number (130 SIGINT, 143 SIGTERM; 130 when no signal is named).
  [[nodiscard]] int exit_status() const;

  /// Whether the run did what was asked: a planning run reached its goal (kSuccess) or a free
  /// run completed (kCompleted).
  [[nodiscard]] bool success() const {
    return outcome == RunOutcome::kSuccess || outcome == RunOutcome::kCompleted;
  }
};

}  // namespace softplan::run
