// The deformable-PRM loop (planning_run.hpp).

#include "app/planning_run.hpp"

#include <algorithm>
#include <chrono>
#include <map>

#include "softplan/scene/obstacle_field.hpp"

namespace softplan::app {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const char* violation_name(MaterialViolation v) {
  return v == MaterialViolation::kSpringStrain ? "max_spring_strain" : "min_volume_ratio";
}

}  // namespace

const char* planning_outcome_name(PlanningOutcome outcome) {
  switch (outcome) {
    case PlanningOutcome::kSuccess:
      return "success";
    case PlanningOutcome::kNoSafePath:
      return "no_safe_path";
    case PlanningOutcome::kReplanBudget:
      return "replan_budget_exhausted";
    case PlanningOutcome::kUnstable:
      return "unstable";
    case PlanningOutcome::kGoalNotReached:
      return "goal_not_reached";
    case PlanningOutcome::kBadInput:
      return "bad_input";
  }
  return "unknown";
}

ExitCode planning_exit_code(PlanningOutcome outcome) {
  switch (outcome) {
    case PlanningOutcome::kSuccess:
      return ExitCode::kSuccess;
    case PlanningOutcome::kNoSafePath:
      return ExitCode::kNoSafePath;
    case PlanningOutcome::kReplanBudget:
      return ExitCode::kReplanBudget;
    case PlanningOutcome::kUnstable:
      return ExitCode::kUnstable;
    case PlanningOutcome::kGoalNotReached:
      return ExitCode::kGoalNotReached;
    case PlanningOutcome::kBadInput:
      return ExitCode::kBadInput;
  }
  return ExitCode::kInternalError;
}

PlanningResult run_planning(const Scene& scene, Simulator& sim, const PlanningOptions& options,
                            const PlanningObserver& observer) {
  const Clock::time_point t0 = Clock::now();
  PlanningResult result;
  const TaskSettings& task = *scene.task;
  const double dt = scene.simulation.dt;
  const GoalSpec goal{task.goal, task.goal_tolerance, task.goal_test};

  const ObstacleField field(scene.obstacles);
  Roadmap roadmap = make_scene_roadmap(scene, field);
  Clock::time_point tp = Clock::now();
  roadmap.grow(scene.planner.initial_milestones);
  const Result<MilestoneId> start = roadmap.attach(task.start);
  const Result<MilestoneId> goal_id = roadmap.attach(task.goal);
  result.plan_seconds += seconds_since(tp);

  // Cumulative clock: a snapshot restore rewinds the simulator's own time, not this one.
  double elapsed = 0.0;
  auto finish = [&](PlanningOutcome outcome, std::string message) {
    result.outcome = outcome;
    result.message = std::move(message);
    const SoftBodyModel& model = sim.model();
    result.final_centroid = mass_centroid(model, sim.positions());
    result.distance_to_goal = norm(result.final_centroid - task.goal);
    result.milestones = roadmap.milestone_count();
    result.roadmap_edges = roadmap.edge_count();
    result.sim_seconds = elapsed;
    result.wall_seconds = seconds_since(t0);
    return result;
  };
  if (!start.ok())
    return finish(PlanningOutcome::kBadInput, "task.start: " + start.diagnostics()[0].message);
  if (!goal_id.ok())
    return finish(PlanningOutcome::kBadInput, "task.goal: " + goal_id.diagnostics()[0].message);

  std::unique_ptr<Follower> follower = make_follower(scene.follower);
  FollowLimits limits;
  limits.material = {scene.constraints.max_spring_strain, scene.constraints.min_volume_ratio};
  limits.stall_time = scene.follower.stall_time;
  limits.stall_distance = scene.follower.stall_distance;

  const StepObserver step_observer = [&](const Simulator& s, const MaterialReading& reading) {
    elapsed += dt;
    ++result.steps;
    result.max_strain = std::max(result.max_strain, reading.max_spring_strain);
    result.min_volume_ratio = std::min(result.min_volume_ratio, reading.volume_ratio);
    if (observer) observer(elapsed, s, reading);
  };
  // Simulated time left, expressed on the simulator's clock.
  auto set_time_limit = [&] {
    limits.max_time = sim.time() + std::max(0.0, scene.simulation.max_time - elapsed);
  };

  std::map<MilestoneId, SimSnapshot> snapshots;
  MilestoneId current = start.value();
  snapshots.emplace(current, sim.snapshot());
  result.visited.push_back(current);

  for (;;) {
    tp = Clock::now();
    const PathQuery query = find_path(roadmap, current, goal_id.value(),
                                      scene.planner.max_milestones, options.growth_step);
    result.plan_seconds += seconds_since(tp);
    if (query.path.empty())
      return finish(PlanningOutcome::kNoSafePath,
                    "no route from milestone " + std::to_string(current) +
                        " to the goal in a roadmap of " +
                        std::to_string(roadmap.milestone_count()) + " milestones");
    result.path = query.path;
    result.path_positions.clear();
    for (MilestoneId id : query.path) result.path_positions.push_back(roadmap.milestone(id));

    bool replan = false;
    for (std::size_t i = 0; i + 1 < query.path.size() && !replan; ++i) {
      const MilestoneId a = query.path[i];
      const MilestoneId b = query.path[i + 1];
      const PathSegment segment{roadmap.milestone(a), roadmap.milestone(b),
                                i + 2 == query.path.size()};
      set_time_limit();
      limits.check_material = true;
      limits.arrive_tolerance = 0.0;
      const SegmentResult r =
          follow_segment(sim, *follower, segment, goal, limits, dt, step_observer);
      switch (r.outcome) {
        case SegmentOutcome::kArrived:
          current = b;
          snapshots.insert_or_assign(current, sim.snapshot());
          result.visited.push_back(current);
          break;
        case SegmentOutcome::kGoalReached:
          return finish(PlanningOutcome::kSuccess, "the goal test passed");
        case SegmentOutcome::kUnstable:
          result.unstable = sim.status();
          return finish(PlanningOutcome::kUnstable, "simulation unstable: " + sim.status().message);
        case SegmentOutcome::kStalled:
          return finish(PlanningOutcome::kGoalNotReached,
                        "the " + std::string(follower_kind_name(scene.follower.kind)) +
                            " follower stalled on the segment from milestone " + std::to_string(a) +
                            " to " + std::to_string(b));
        case SegmentOutcome::kTimeUp:
          return finish(PlanningOutcome::kGoalNotReached,
                        "simulated time ran out (simulation.max_time)");
        case SegmentOutcome::kViolated: {
          RemovedEdge removed;
          removed.a = a;
          removed.b = b;
          removed.from = segment.from;
          removed.to = segment.to;
          removed.constraint = violation_name(r.violation);
          removed.value = r.violation == MaterialViolation::kSpringStrain
                              ? r.reading.max_spring_strain
                              : r.reading.volume_ratio;
          removed.limit = r.violation == MaterialViolation::kSpringStrain
                              ? limits.material.max_spring_strain
                              : limits.material.min_volume_ratio;
          removed.where = r.centroid;
          removed.sim_time = elapsed;
          removed.edges_blocked = roadmap.remove_edge(a, b) ? 1 : 0;
          // The ball never reaches the milestone the body goes back to, nor the goal.
          double radius =
              options.block_radius < 0.0 ? sim.model().bounding_radius : options.block_radius;
          radius = std::min(
              {radius, 0.9 * norm(r.centroid - segment.from), 0.9 * norm(r.centroid - task.goal)});
          if (radius > 0.0) {
            removed.block_radius = radius;
            removed.edges_blocked += roadmap.block_region(r.centroid, radius);
          }
          result.removed_edges.push_back(removed);
          ++result.replans;
          if (result.replans > scene.planner.max_replans)
            return finish(PlanningOutcome::kReplanBudget,
                          "planner.max_replans (" + std::to_string(scene.planner.max_replans) +
                              ") segments broke a material constraint");
          // Back to the last valid milestone.
          bool restored = options.return_mode == ReturnMode::kRestore;
          if (!restored) {
            set_time_limit();
            limits.check_material = false;
            limits.arrive_tolerance = scene.follower.activation_radius;
            const SegmentResult back = follow_segment(
                sim, *follower, {r.centroid, segment.from, false}, goal, limits, dt, step_observer);
            if (back.outcome == SegmentOutcome::kUnstable) {
              result.unstable = sim.status();
              return finish(PlanningOutcome::kUnstable,
                            "simulation unstable while returning: " + sim.status().message);
            }
            if (back.outcome == SegmentOutcome::kTimeUp)
              return finish(PlanningOutcome::kGoalNotReached,
                            "simulated time ran out (simulation.max_time) while returning");
            if (back.outcome == SegmentOutcome::kGoalReached)
              return finish(PlanningOutcome::kSuccess, "the goal test passed");
            if (back.outcome == SegmentOutcome::kStalled) {
              restored = true;
              ++result.returns_restored;
            }
          }
          if (restored) sim.restore(snapshots.at(a));
          current = a;
          replan = true;
          break;
        }
      }
    }
    if (!replan)  // the last segment ends with the goal test or a failure, never kArrived
      return finish(PlanningOutcome::kGoalNotReached, "the path ended short of the goal");
  }
}

}  // namespace softplan::app
