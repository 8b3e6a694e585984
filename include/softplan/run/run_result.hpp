#pragma once
// RunResult: everything a run produced, in memory. report.json is a serialisation of it
// (report_json.hpp); `compare`, `bench` and embedding programs read it directly. SI units.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "softplan/base/exit_codes.hpp"
#include "softplan/plan/kinodynamic.hpp"
#include "softplan/plan/roadmap.hpp"
#include "softplan/scene/enum_table.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/step_stats.hpp"

namespace softplan::run {

// How a run ended: success, or the failure taxonomy of docs/planning.md ("Why a run failed"),
// each with its own exit code (exit_code()).
enum class RunOutcome {
  kCompleted,      // a free run reached simulation.max_time
  kSuccess,        // a planning run reached its goal (or started within its tolerance)
  kNoSafePath,     // routes existed; every one broke a material limit or stalled the body
  kRoadmapBudget,  // start and goal never connected within planner.max_milestones/max_seconds
  kReplanBudget,   // planner.max_replans failed segments
  kUnstable,       // the simulator reported numerical trouble
  kTimeBudget,     // simulation.max_time or simulation.max_wall_seconds ran out
  kInterrupted,    // SIGINT/SIGTERM (RunContext::set_interrupt)
  kBadInput,       // the task's start or goal is not clear of the obstacles
  kTunnelled,      // a free run reached simulation.max_time, but body nodes passed through an
                   // obstacle on the way (RunStats::tunnelled_nodes)
};

inline constexpr EnumName<RunOutcome> kRunOutcomeNames[] = {
    {"completed", RunOutcome::kCompleted},        {"success", RunOutcome::kSuccess},
    {"no_safe_path", RunOutcome::kNoSafePath},    {"roadmap_budget", RunOutcome::kRoadmapBudget},
    {"replan_budget", RunOutcome::kReplanBudget}, {"unstable", RunOutcome::kUnstable},
    {"time_budget", RunOutcome::kTimeBudget},     {"interrupted", RunOutcome::kInterrupted},
    {"bad_input", RunOutcome::kBadInput},         {"tunnelled", RunOutcome::kTunnelled}};
inline constexpr EnumTable<RunOutcome> kRunOutcomes{kRunOutcomeNames};

[[nodiscard]] ExitCode exit_code(RunOutcome outcome);

// How the body gets back to the last valid milestone after a broken segment.
enum class ReturnMode {
  kDrive,    // the follower drives it back (material checks off); a stalled return falls back
             // to restoring the milestone's snapshot
  kRestore,  // restore the simulator snapshot taken when the body arrived at the milestone
};
inline constexpr EnumName<ReturnMode> kReturnModeNames[] = {{"drive", ReturnMode::kDrive},
                                                            {"restore", ReturnMode::kRestore}};
inline constexpr EnumTable<ReturnMode> kReturnModes{kReturnModeNames};

// Extremes and final values over every recorded state (the initial one and each step).
struct RunStats {
  std::int64_t steps = 0;
  double sim_seconds = 0.0;   // the run clock: cumulative, a snapshot restore does not rewind it
  double wall_seconds = 0.0;  // s
  double min_volume_ratio = 1.0;
  double max_spring_strain = 0.0;
  double max_penetration = 0.0;       // m (material_monitor's measure_penetration, every step)
  std::int32_t tunnelled_nodes = 0;   // distinct nodes that tunnelled at least once in the run
  double first_tunnel_time = -1.0;    // s, run clock of the first step with one; -1: none
  std::int64_t substepped_steps = 0;  // steps the backend split into sub-steps
  std::int32_t max_substeps = 1;      // the most sub-steps of one step
  std::int64_t retried_steps = 0;     // steps retried in more sub-steps (StepStats::retries)
  std::int32_t recoveries = 0;        // guard trips recovered (simulation.recovery_halvings)
  double final_dt = 0.0;              // s, dt at the end (halved once per recovery)
  // The implicit integrator's solver, over all steps (zero for the explicit ones).
  std::int32_t max_newton_iterations = 0;
  std::int64_t newton_iterations = 0;  // summed
  std::int64_t linear_iterations = 0;  // summed
  std::int32_t max_linear_iterations = 0;
  double max_solver_residual = 0.0;  // m/s, the largest final velocity residual of a step
  double final_volume_ratio = 1.0;
  double final_kinetic_energy = 0.0;  // J
  Vec3 final_centroid;                // m
};

// What broke a segment (report.json: removed_edges[].constraint).
enum class BrokenConstraint {
  kMaxSpringStrain,  // constraints.max_spring_strain
  kMinVolumeRatio,   // constraints.min_volume_ratio
  kStall,            // the follower stalled (follower.stall_time, stall_distance)
  kTunnelled,        // body nodes passed through an obstacle in one step
};
inline constexpr EnumName<BrokenConstraint> kBrokenConstraintNames[] = {
    {"max_spring_strain", BrokenConstraint::kMaxSpringStrain},
    {"min_volume_ratio", BrokenConstraint::kMinVolumeRatio},
    {"stall", BrokenConstraint::kStall},
    {"tunnelled", BrokenConstraint::kTunnelled}};
inline constexpr EnumTable<BrokenConstraint> kBrokenConstraints{kBrokenConstraintNames};

struct RemovedEdge {
  MilestoneId a = -1;  // the segment's start milestone
  MilestoneId b = -1;
  MilestoneId returned_to = -1;  // where the body went back to: a, or an earlier milestone on
                                 // its way when `a` lies within one body radius of `where`
  Vec3 from;                     // m
  Vec3 to;                       // m
  BrokenConstraint constraint = BrokenConstraint::kMaxSpringStrain;
  double value = 0.0;  // the reading that broke it (strain, V/V0, for a stall the distance (m)
                       // still to go, for tunnelling the nodes that tunnelled in the step)
  double limit = 0.0;  // the limit (for a stall: follower.stall_distance; tunnelling: 0)
  bool edge_removed = false;  // false while the edge has planner.edge_attempts left
  int failures_here = 0;      // failures so far at this place (counting this one)
  Vec3 where;                 // m, centroid at the violating step
  double sim_time = 0.0;      // s, run clock at the violation
  double block_radius = 0.0;  // m, ball blocked around `where` (0: the place is not sealed yet)
  int edges_blocked = 0;      // edges removed with it (the failing one included)
};

// What became of planner.initial_milestones and the roadmap cache (report.json:
// planner_trace.cache).
enum class RoadmapCacheState {
  kOff,       // no cache used (no --roadmap-cache, or rrt_connect)
  kHit,       // the initial roadmap came from the cache
  kMiss,      // no entry: grown (and stored when complete)
  kStale,     // an entry whose key no longer matches: grown again
  kUnusable,  // an entry that could not be read: grown again
};
inline constexpr EnumName<RoadmapCacheState> kRoadmapCacheStateNames[] = {
    {"off", RoadmapCacheState::kOff},
    {"hit", RoadmapCacheState::kHit},
    {"miss", RoadmapCacheState::kMiss},
    {"stale", RoadmapCacheState::kStale},
    {"unusable", RoadmapCacheState::kUnusable}};
inline constexpr EnumTable<RoadmapCacheState> kRoadmapCacheStates{kRoadmapCacheStateNames};

// What the point-robot planner tried (report.json: planner_trace).
struct PlannerTrace {
  SamplerKind sampler = SamplerKind::kUniform;
  RoadmapCounters counters;
  int rounds = 0;                  // growth rounds while start and goal were unconnected
  int searches = 0;                // shortest-path searches
  int routes_found = 0;            // paths planned (the first and every replan's)
  bool direct_connection = false;  // the straight start–goal segment was valid for the point
  RoadmapCacheState cache = RoadmapCacheState::kOff;
  std::string cache_note;  // why a cache entry was not used or not written
};

// The setting whose budget ran out (report.json: failure.budget, named by its scene key).
enum class BudgetSetting {
  kNone,  // no budget ran out (the failure had another cause)
  kMaxMilestones,
  kMaxSeconds,
  kRrtMaxIterations,
  kMaxReplans,
  kMaxPropagations,
  kMaxTime,
  kMaxWallSeconds,
};
inline constexpr EnumName<BudgetSetting> kBudgetSettingNames[] = {
    {"", BudgetSetting::kNone},
    {"planner.max_milestones", BudgetSetting::kMaxMilestones},
    {"planner.max_seconds", BudgetSetting::kMaxSeconds},
    {"planner.rrt_max_iterations", BudgetSetting::kRrtMaxIterations},
    {"planner.max_replans", BudgetSetting::kMaxReplans},
    {"planner.kinodynamic.max_propagations", BudgetSetting::kMaxPropagations},
    {"simulation.max_time", BudgetSetting::kMaxTime},
    {"simulation.max_wall_seconds", BudgetSetting::kMaxWallSeconds}};
inline constexpr EnumTable<BudgetSetting> kBudgetSettings{kBudgetSettingNames};

// Why a run that did not succeed ended, with the counts behind the verdict. The outcome, the
// replans, the routes found and the roadmap's size are the RunResult's and PlanningReport's.
struct FailureReport {
  BudgetSetting budget = BudgetSetting::kNone;
  std::string hint;  // what the user might change
  int max_replans = 0;
  int removed_strain = 0;     // failed segments for max_spring_strain
  int removed_volume = 0;     // ... for min_volume_ratio
  int removed_stall = 0;      // ... for a stalled follower
  int removed_tunnelled = 0;  // ... for a step in which a node tunnelled
  int regions_blocked = 0;
  int max_milestones = 0;

  // The failed segments that broke `c` (one of the counts above).
  [[nodiscard]] int failures_for(BrokenConstraint c) const;
};

// What a kinodynamic planner did (report.json: planning.kinodynamic), and the control sequence
// the run replayed.
struct KinodynamicTrace {
  std::vector<ControlStep> controls;  // as replayed, from the start
  int sim_steps_per_step = 1;
  double step_duration = 0.0;  // s, one propagation step (sim_steps_per_step · dt)
  KinodynamicEnd end = KinodynamicEnd::kBudget;
  double plan_goal_distance = 0.0;  // m, the planner's goal cost at the plan's end
  std::int64_t propagations = 0;
  std::int64_t invalid_propagations = 0;
  std::int64_t restores = 0;
  std::int64_t planning_sim_steps = 0;
  std::size_t tree_states = 0;
  std::size_t peak_snapshots = 0;
  std::size_t snapshot_bytes = 0;  // of one snapshot's state arrays (positions + velocities)
  // The replay ended where the plan did: the same goal verdict, no limit broken on the way.
  bool replay_matched = true;
};

inline constexpr EnumName<KinodynamicEnd> kKinodynamicEndNames[] = {
    {"solved", KinodynamicEnd::kSolved},
    {"max_propagations", KinodynamicEnd::kBudget},
    {"deadline", KinodynamicEnd::kDeadline},
    {"interrupted", KinodynamicEnd::kInterrupted}};
inline constexpr EnumTable<KinodynamicEnd> kKinodynamicEnds{kKinodynamicEndNames};

// What the point-robot loop did about moving obstacles (report.json: planning "moving_obstacles").
struct MovingObstacleTrace {
  MovingObstaclePolicy policy = MovingObstaclePolicy::kWait;
  int waits = 0;              // times the body was held at a milestone for a moving obstacle
  double wait_seconds = 0.0;  // s of simulated time spent holding
  int temporary_blocks = 0;   // edges taken out for planner.wait_time
  int edges_restored = 0;     // ... and put back once that time had passed
};

// What a planning run adds.
struct PlanningReport {
  PlannerKind planner = PlannerKind::kPrm;
  FollowerKind follower = FollowerKind::kHybrid;
  ReturnMode return_mode = ReturnMode::kDrive;
  TaskSettings task;
  ConstraintSettings limits;
  std::vector<MilestoneId> path;  // the last planned path (milestone ids)
  std::vector<Vec3> path_positions;
  std::vector<MilestoneId> visited;  // milestones the body arrived at, in order
  std::vector<RemovedEdge> removed_edges;
  int replans = 0;
  int returns_restored = 0;       // drive-back returns that fell back to a snapshot
  double distance_to_goal = 0.0;  // m, final centroid to the goal (goal region: farthest node out)
  // The final body against the whole goal test (measure_goal): with a goal region, how far the
  // farthest node is outside it; with a goal orientation, the angle (degrees) off the direction.
  GoalReading final_goal;
  std::optional<KinodynamicTrace> kinodynamic;  // kinodynamic planners only
  std::optional<MovingObstacleTrace> moving;    // scenes with moving obstacles (point robot)
  std::size_t milestones = 0;
  std::size_t roadmap_edges = 0;
  double plan_seconds = 0.0;  // wall time in roadmap growth and queries
  PlannerTrace trace;
  // The roadmap as the run left it (for plots and the Python API; not in report.json).
  std::vector<Vec3> final_milestones;    // #milestones, indexed by MilestoneId, m
  std::vector<RoadmapEdge> final_edges;  // sorted by (a, b); removed edges are gone

  [[nodiscard]] double path_length() const;  // m, the last path's polyline
};

struct RunResult {
  RunOutcome outcome = RunOutcome::kCompleted;
  std::string message;  // one sentence: why it ended
  std::string scene_path;
  std::string scene_name;
  std::string backend;
  Integrator integrator = Integrator::kSemiImplicitEuler;
  double dt = 0.0;  // s
  // `dt: auto`: the estimate dt came from (stable_dt: the integrator's limit, infinity for
  // backward Euler; omega_max: the fastest mode, rad/s).
  bool dt_auto = false;
  double stable_dt = 0.0;
  double omega_max = 0.0;
  std::size_t nodes = 0;
  unsigned seed = 1;  // planner.seed (= simulation.seed)
  RunStats stats;
  std::optional<SimStatus> instability;    // when kUnstable: step, node, quantity
  std::optional<PlanningReport> planning;  // scenes with a task
  std::optional<FailureReport> failure;    // planning runs that did not succeed
  int interrupt_signal = 0;                // kInterrupted: the flag's value (the signal's number)
  // What this run did only approximately ("key: message"): the backend's warnings at setup
  // (Bullet's capped stiffness, inflation beyond its calibrated range, …) and sub-stepping.
  // `--strict` exits 2 when there are any.
  std::vector<std::string> warnings;

  // The process exit status for this result: exit_code(outcome), except that an interrupted
  // run exits 128 + the signal's number (130 SIGINT, 143 SIGTERM; 130 when no signal is named).
  [[nodiscard]] int exit_status() const;

  [[nodiscard]] bool success() const {
    return outcome == RunOutcome::kSuccess || outcome == RunOutcome::kCompleted;
  }
};

}  // namespace softplan::run
