#pragma once
// RunResult: everything a run produced, in memory. report.json is a serialisation of it
// (report_json.hpp); `compare`, `bench` and embedding programs read it directly. SI units.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "softplan/base/exit_codes.hpp"
#include "softplan/plan/roadmap.hpp"
#include "softplan/scene/enum_table.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/step_stats.hpp"

namespace softplan::run {

enum class RunOutcome {
  kCompleted,       // a free run reached simulation.max_time
  kSuccess,         // a planning run reached its goal
  kNoSafePath,      // no route left in the roadmap within the milestone budget
  kReplanBudget,    // planner.max_replans segments broke a material constraint
  kUnstable,        // the simulator reported numerical trouble
  kGoalNotReached,  // the follower stalled or simulated time ran out short of the goal
  kBadInput,        // the task's start or goal is not clear of the obstacles
};

inline constexpr EnumName<RunOutcome> kRunOutcomeNames[] = {
    {"completed", RunOutcome::kCompleted},
    {"success", RunOutcome::kSuccess},
    {"no_safe_path", RunOutcome::kNoSafePath},
    {"replan_budget_exhausted", RunOutcome::kReplanBudget},
    {"unstable", RunOutcome::kUnstable},
    {"goal_not_reached", RunOutcome::kGoalNotReached},
    {"bad_input", RunOutcome::kBadInput}};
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
  double max_penetration = 0.0;  // m (material_monitor's measure)
  double final_volume_ratio = 1.0;
  double final_kinetic_energy = 0.0;  // J
  Vec3 final_centroid;                // m
};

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
  double sim_time = 0.0;      // s, run clock at the violation
  double block_radius = 0.0;  // m, ball blocked around `where`
  int edges_blocked = 0;      // edges removed with it (the failing one included)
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
  double distance_to_goal = 0.0;  // m, final centroid to the goal
  std::size_t milestones = 0;
  std::size_t roadmap_edges = 0;
  double plan_seconds = 0.0;  // wall time in roadmap growth and queries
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
  std::size_t nodes = 0;
  unsigned seed = 1;  // planner.seed (= simulation.seed)
  RunStats stats;
  std::optional<SimStatus> instability;    // when kUnstable: step, node, quantity
  std::optional<PlanningReport> planning;  // scenes with a task

  [[nodiscard]] bool success() const {
    return outcome == RunOutcome::kSuccess || outcome == RunOutcome::kCompleted;
  }
};

}  // namespace softplan::run
