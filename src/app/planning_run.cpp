// The deformable-PRM loop (planning_run.hpp).

#include "app/planning_run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "app/cli_support.hpp"
#include "app/run_report.hpp"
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

  PlanningStep step_info;
  const StepObserver step_observer = [&](const Simulator& s, const MaterialReading& reading) {
    elapsed += dt;
    ++result.steps;
    result.max_strain = std::max(result.max_strain, reading.max_spring_strain);
    result.min_volume_ratio = std::min(result.min_volume_ratio, reading.volume_ratio);
    if (observer) {
      step_info.sim_seconds = elapsed;
      step_info.sim = &s;
      step_info.reading = &reading;
      step_info.replans = result.replans;
      step_info.roadmap = &roadmap;
      step_info.path = &result.path;
      step_info.removed_edges = &result.removed_edges;
      observer(step_info);
    }
  };
  // Simulated time left, expressed on the simulator's clock.
  auto set_time_limit = [&] {
    limits.max_time = sim.time() + std::max(0.0, scene.simulation.max_time - elapsed);
  };

  std::map<MilestoneId, SimSnapshot> snapshots;
  MilestoneId current = start.value();
  snapshots.emplace(current, sim.snapshot());
  result.visited.push_back(current);
  std::vector<MilestoneId> chain{current};  // milestones from the start to the body's one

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
      step_info = {0.0, nullptr, nullptr, a, b, false, result.replans};
      const SegmentResult r =
          follow_segment(sim, *follower, segment, goal, limits, dt, step_observer);
      switch (r.outcome) {
        case SegmentOutcome::kArrived:
          current = b;
          snapshots.insert_or_assign(current, sim.snapshot());
          result.visited.push_back(current);
          chain.push_back(current);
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
          // The body goes back to the latest milestone on its chain that the failing place does
          // not touch: a milestone within one body radius of where the segment broke is itself
          // part of the squeeze (the body arrived there still compressed), so step back past it.
          const double body_radius = sim.model().bounding_radius;
          std::size_t back_to = chain.size() - 1;
          while (back_to > 0 && norm(r.centroid - roadmap.milestone(chain[back_to])) < body_radius)
            --back_to;
          const MilestoneId target = chain[back_to];
          removed.returned_to = target;
          // The ball never reaches the milestone the body goes back to, nor the goal.
          double radius = options.block_radius < 0.0 ? body_radius : options.block_radius;
          radius = std::min({radius, 0.9 * norm(r.centroid - roadmap.milestone(target)),
                             0.9 * norm(r.centroid - task.goal)});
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
          // Back along the chain, milestone by milestone, material checks off.
          bool restored = options.return_mode == ReturnMode::kRestore;
          Vec3 from = r.centroid;
          for (std::size_t k = chain.size(); !restored && k-- > back_to;) {
            set_time_limit();
            limits.check_material = false;
            limits.arrive_tolerance = scene.follower.activation_radius;
            const Vec3 to = roadmap.milestone(chain[k]);
            // from = -1 on the first leg: it starts where the segment broke.
            step_info = {0.0,      nullptr, nullptr,       k + 1 < chain.size() ? chain[k + 1] : -1,
                         chain[k], true,    result.replans};
            const SegmentResult back =
                follow_segment(sim, *follower, {from, to, false}, goal, limits, dt, step_observer);
            from = to;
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
          if (restored) sim.restore(snapshots.at(target));
          chain.resize(back_to + 1);
          current = target;
          replan = true;
          break;
        }
      }
    }
    if (!replan)  // the last segment ends with the goal test or a failure, never kArrived
      return finish(PlanningOutcome::kGoalNotReached, "the path ended short of the goal");
  }
}

PlanningResult run_planning(const Scene& scene, Simulator& sim, const PlanningOptions& options,
                            const PlanningReadingObserver& observer) {
  return run_planning(scene, sim, options, [&observer](const PlanningStep& step) {
    if (observer) observer(step.sim_seconds, *step.sim, *step.reading);
  });
}

namespace {

nlohmann::json removed_edge_json(const RemovedEdge& e) {
  return {{"from_milestone", e.a},
          {"to_milestone", e.b},
          {"from", vec3_json(e.from)},
          {"to", vec3_json(e.to)},
          {"constraint", e.constraint},
          {"value", finite_or_null(e.value)},
          {"limit", finite_or_null(e.limit)},
          {"where", vec3_json(e.where)},
          {"sim_time", finite_or_null(e.sim_time)},
          {"returned_to_milestone", e.returned_to},
          {"block_radius", finite_or_null(e.block_radius)},
          {"edges_removed", e.edges_blocked}};
}

// "\r"-refreshed status line, at most every 0.25 s of wall time.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  void update(const PlanningStep& step, const Vec3& goal) {
    if (!enabled_) return;
    const Clock::time_point now = Clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(250)) return;
    shown_ = true;
    last_ = now;
    const Vec3 c = mass_centroid(step.sim->model(), step.sim->positions());
    std::fprintf(
        stderr, "\r  t %7.2f s  %s %d -> %d  replans %d  strain %.3f  V/V0 %.3f  to goal %.3f m ",
        step.sim_seconds, step.returning ? "back" : "seg ", step.from, step.to, step.replans,
        step.reading->max_spring_strain, step.reading->volume_ratio, norm(c - goal));
  }
  void finish() {
    if (enabled_ && shown_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  bool shown_ = false;
  Clock::time_point last_;
};

}  // namespace

int planning_run(const Scene& input_scene, const PlanningRunArgs& args) {
  Scene scene = input_scene;
  if (args.planner) scene.planner.kind = *args.planner;
  if (args.follower) scene.follower.kind = *args.follower;
  if (args.seed) {
    scene.planner.seed = *args.seed;
    scene.simulation.seed = *args.seed;
  }
  const std::string backend = args.backend.empty() ? scene.simulation.backend : args.backend;
  Result<std::unique_ptr<Simulator>> made = make_scene_simulator(backend, scene);
  print_diagnostics(made.diagnostics());
  if (!made.ok()) return to_int(ExitCode::kBadInput);
  Simulator& sim = *made.value();

  std::string error;
  TrajectoryWriter trajectory;
  if (!trajectory.open(args.out_dir, {"segment_from", "segment_to", "returning"}, error)) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  const ObstacleField field(scene.obstacles);
  RunSummary summary = start_summary(scene, sim);
  {
    MaterialReading reading;
    const TrajectorySample sample = sample_simulator(sim, 0.0, &reading);
    const double extra[3] = {-1.0, -1.0, 0.0};
    trajectory.write(sample, extra);
    summary.min_volume_ratio = reading.volume_ratio;
    summary.max_spring_strain = reading.max_spring_strain;
    summary.max_penetration = max_penetration(field, sim.positions());
    if (args.on_step) args.on_step(sim);
  }
  ProgressLine progress(args.progress);
  const PlanningObserver observer = [&](const PlanningStep& step) {
    const TrajectorySample sample = sample_simulator(*step.sim, step.sim_seconds);
    const double extra[3] = {static_cast<double>(step.from), static_cast<double>(step.to),
                             step.returning ? 1.0 : 0.0};
    trajectory.write(sample, extra);
    summary.max_penetration =
        std::max(summary.max_penetration, max_penetration(field, step.sim->positions()));
    summary.final_kinetic_energy = sample.kinetic_energy;
    progress.update(step, scene.task->goal);
    if (args.on_step) args.on_step(*step.sim);
    if (args.on_planning_step) args.on_planning_step(step);
  };
  const PlanningResult result = run_planning(scene, sim, args.options, observer);
  progress.finish();

  summary.status = result.outcome == PlanningOutcome::kUnstable ? "unstable" : "ok";
  summary.instability = result.unstable;
  summary.steps = result.steps;
  summary.sim_seconds = result.sim_seconds;
  summary.wall_seconds = result.wall_seconds;
  summary.min_volume_ratio = std::min(summary.min_volume_ratio, result.min_volume_ratio);
  summary.max_spring_strain = std::max(summary.max_spring_strain, result.max_strain);
  summary.final_volume_ratio = measure_material(sim.model(), sim.positions()).volume_ratio;
  summary.final_centroid = result.final_centroid;

  nlohmann::json report = report_json(summary);
  report["outcome"] = planning_outcome_name(result.outcome);
  report["success"] = result.outcome == PlanningOutcome::kSuccess;
  report["exit_code"] = to_int(planning_exit_code(result.outcome));
  report["message"] = result.message;
  report["planner"] = std::string(planner_kind_name(scene.planner.kind));
  report["follower"] = std::string(follower_kind_name(scene.follower.kind));
  report["seed"] = scene.planner.seed;
  report["return_mode"] = args.options.return_mode == ReturnMode::kDrive ? "drive" : "restore";
  report["start"] = vec3_json(scene.task->start);
  report["goal"] = vec3_json(scene.task->goal);
  report["goal_tolerance"] = scene.task->goal_tolerance;
  report["goal_test"] = scene.task->goal_test == GoalTest::kCentroid ? "centroid" : "any_node";
  report["distance_to_goal"] = finite_or_null(result.distance_to_goal);
  report["max_strain"] = finite_or_null(result.max_strain);
  report["min_volume_ratio_observed"] = finite_or_null(result.min_volume_ratio);
  report["limits"] = {{"max_spring_strain", scene.constraints.max_spring_strain},
                      {"min_volume_ratio", scene.constraints.min_volume_ratio}};
  nlohmann::json path = nlohmann::json::array();
  for (std::size_t i = 0; i < result.path.size(); ++i)
    path.push_back(
        {{"milestone", result.path[i]}, {"position", vec3_json(result.path_positions[i])}});
  report["path"] = path;
  report["visited_milestones"] = result.visited;
  nlohmann::json removed = nlohmann::json::array();
  for (const RemovedEdge& e : result.removed_edges) removed.push_back(removed_edge_json(e));
  report["removed_edges"] = removed;
  report["replans"] = result.replans;
  report["returns_restored"] = result.returns_restored;
  report["roadmap"] = {{"milestones", result.milestones},
                       {"edges", result.roadmap_edges},
                       {"plan_seconds", finite_or_null(result.plan_seconds)}};

  const bool trajectory_ok = trajectory.close(error);
  if (!trajectory_ok || !write_report(args.out_dir, report, error)) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  if (!args.quiet) {
    std::printf(
        "%s: %s (%s) — %s/%s/%s seed %u, %d replans, %lld steps, %.3g s simulated in %.3g s; "
        "max strain %.4f, min V/V0 %.4f; %.3f m from the goal; report in %s\n",
        scene.source_path.c_str(), planning_outcome_name(result.outcome), result.message.c_str(),
        summary.backend.c_str(), planner_kind_name(scene.planner.kind).data(),
        follower_kind_name(scene.follower.kind).data(), scene.planner.seed, result.replans,
        static_cast<long long>(result.steps), result.sim_seconds, result.wall_seconds,
        result.max_strain, result.min_volume_ratio, result.distance_to_goal, args.out_dir.c_str());
  }
  if (result.outcome != PlanningOutcome::kSuccess)
    std::fprintf(stderr, "softplan: %s: %s\n", planning_outcome_name(result.outcome),
                 result.message.c_str());
  return to_int(planning_exit_code(result.outcome));
}

}  // namespace softplan::app
