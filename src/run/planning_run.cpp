// The deformable-PRM loop (run.hpp): plan, follow segment by segment, on a broken material
// constraint remove the edge and block the place, go back, replan.

#include <algorithm>
#include <chrono>
#include <map>

#include "run/start_result.hpp"
#include "run/step_recorder.hpp"
#include "softplan/follow/follower.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene_enums.hpp"

namespace softplan::run {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const char* violation_name(MaterialViolation v) {
  return v == MaterialViolation::kSpringStrain ? "max_spring_strain" : "min_volume_ratio";
}

// An ending of the loop: the outcome and its sentence.
struct Ending {
  RunOutcome outcome;
  std::string message;
};

class PlanningLoop {
 public:
  PlanningLoop(RunContext& context, const PlanningOptions& options, Observers observers)
      : context_(context),
        scene_(context.scene()),
        task_(*context.scene().task),
        options_(options),
        sim_(context.simulator()),
        result_(start_result(context)),
        report_(result_.planning.emplace()),
        recorder_(context, observers, result_.stats),
        roadmap_(make_scene_roadmap(scene_, context.obstacles())),
        follower_(make_follower(scene_.follower)),
        goal_{task_.goal, task_.goal_tolerance, task_.goal_test} {
    report_.planner = scene_.planner.kind;
    report_.follower = scene_.follower.kind;
    report_.return_mode = options.return_mode;
    report_.task = task_;
    report_.limits = scene_.constraints;
    limits_.material = {scene_.constraints.max_spring_strain, scene_.constraints.min_volume_ratio};
    limits_.stall_time = scene_.follower.stall_time;
    limits_.stall_distance = scene_.follower.stall_distance;
  }

  RunResult run() {
    t0_ = Clock::now();
    recorder_.record();  // the body before planning
    std::optional<Ending> ending = start();
    while (!ending) ending = follow_path();
    return finish(*ending);
  }

 private:
  // Grows the first roadmap and attaches start and goal.
  std::optional<Ending> start() {
    const Clock::time_point tp = Clock::now();
    roadmap_.grow(scene_.planner.initial_milestones);
    const Result<MilestoneId> start = roadmap_.attach(task_.start);
    const Result<MilestoneId> goal = roadmap_.attach(task_.goal);
    report_.plan_seconds += seconds_since(tp);
    if (!start.ok())
      return Ending{RunOutcome::kBadInput, "task.start: " + start.diagnostics()[0].message};
    if (!goal.ok())
      return Ending{RunOutcome::kBadInput, "task.goal: " + goal.diagnostics()[0].message};
    goal_id_ = goal.value();
    current_ = start.value();
    snapshots_.emplace(current_, sim_.snapshot());
    report_.visited.push_back(current_);
    chain_ = {current_};
    return std::nullopt;
  }

  // Plans from the current milestone and follows the path until it ends the run or a segment
  // breaks (then nullopt: replan).
  std::optional<Ending> follow_path() {
    const Clock::time_point tp = Clock::now();
    const PathQuery query = find_path(roadmap_, current_, goal_id_, scene_.planner.max_milestones,
                                      options_.growth_step);
    report_.plan_seconds += seconds_since(tp);
    if (query.path.empty())
      return Ending{RunOutcome::kNoSafePath, "no route from milestone " + std::to_string(current_) +
                                                 " to the goal in a roadmap of " +
                                                 std::to_string(roadmap_.milestone_count()) +
                                                 " milestones"};
    report_.path = query.path;
    report_.path_positions.clear();
    for (MilestoneId id : query.path) report_.path_positions.push_back(roadmap_.milestone(id));

    for (std::size_t i = 0; i + 1 < query.path.size(); ++i) {
      const MilestoneId a = query.path[i];
      const MilestoneId b = query.path[i + 1];
      const PathSegment segment{roadmap_.milestone(a), roadmap_.milestone(b),
                                i + 2 == query.path.size()};
      limits_.check_material = true;
      limits_.arrive_tolerance = 0.0;
      const SegmentResult r = follow({a, b, false, report_.replans}, segment);
      switch (r.outcome) {
        case SegmentOutcome::kArrived:
          current_ = b;
          snapshots_.insert_or_assign(current_, sim_.snapshot());
          report_.visited.push_back(current_);
          chain_.push_back(current_);
          break;
        case SegmentOutcome::kGoalReached:
          return Ending{RunOutcome::kSuccess, "the goal test passed"};
        case SegmentOutcome::kUnstable:
          return unstable("simulation unstable: ");
        case SegmentOutcome::kStalled:
          return Ending{RunOutcome::kGoalNotReached,
                        "the " + std::string(kFollowerKinds.name(scene_.follower.kind)) +
                            " follower stalled on the segment from milestone " + std::to_string(a) +
                            " to " + std::to_string(b)};
        case SegmentOutcome::kTimeUp:
          return Ending{RunOutcome::kGoalNotReached,
                        "simulated time ran out (simulation.max_time)"};
        case SegmentOutcome::kViolated:
          return handle_violation(a, b, segment, r);
      }
    }
    // The last segment ends with the goal test or a failure, never kArrived.
    return Ending{RunOutcome::kGoalNotReached, "the path ended short of the goal"};
  }

  // Removes the broken edge, blocks the place, goes back. nullopt: replan from current_.
  std::optional<Ending> handle_violation(MilestoneId a, MilestoneId b, const PathSegment& segment,
                                         const SegmentResult& r) {
    RemovedEdge removed;
    removed.a = a;
    removed.b = b;
    removed.from = segment.from;
    removed.to = segment.to;
    removed.constraint = violation_name(r.violation);
    const bool strain = r.violation == MaterialViolation::kSpringStrain;
    removed.value = strain ? r.reading.max_spring_strain : r.reading.volume_ratio;
    removed.limit = strain ? limits_.material.max_spring_strain : limits_.material.min_volume_ratio;
    removed.where = r.centroid;
    removed.sim_time = context_.clock().time;
    removed.edges_blocked = roadmap_.remove_edge(a, b) ? 1 : 0;
    // The body goes back to the latest milestone on its chain that the failing place does not
    // touch: a milestone within one body radius of where the segment broke is itself part of the
    // squeeze (the body arrived there still compressed), so step back past it.
    const double body_radius = context_.model().bounding_radius;
    std::size_t back_to = chain_.size() - 1;
    while (back_to > 0 && norm(r.centroid - roadmap_.milestone(chain_[back_to])) < body_radius)
      --back_to;
    const MilestoneId target = chain_[back_to];
    removed.returned_to = target;
    // The ball never reaches the milestone the body goes back to, nor the goal.
    double radius = options_.block_radius < 0.0 ? body_radius : options_.block_radius;
    radius = std::min({radius, 0.9 * norm(r.centroid - roadmap_.milestone(target)),
                       0.9 * norm(r.centroid - task_.goal)});
    if (radius > 0.0) {
      removed.block_radius = radius;
      removed.edges_blocked += roadmap_.block_region(r.centroid, radius);
    }
    report_.removed_edges.push_back(removed);
    ++report_.replans;
    if (report_.replans > scene_.planner.max_replans)
      return Ending{RunOutcome::kReplanBudget, "planner.max_replans (" +
                                                   std::to_string(scene_.planner.max_replans) +
                                                   ") segments broke a material constraint"};
    return go_back(back_to, r.centroid);
  }

  // Back along the chain to chain_[back_to], milestone by milestone, material checks off; or
  // the snapshot taken there (restore mode, or a stalled drive).
  std::optional<Ending> go_back(std::size_t back_to, const Vec3& broke_at) {
    const MilestoneId target = chain_[back_to];
    bool restore = options_.return_mode == ReturnMode::kRestore;
    Vec3 from = broke_at;
    for (std::size_t k = chain_.size(); !restore && k-- > back_to;) {
      limits_.check_material = false;
      limits_.arrive_tolerance = scene_.follower.activation_radius;
      const Vec3 to = roadmap_.milestone(chain_[k]);
      // from = -1 on the first leg: it starts where the segment broke.
      const SegmentInfo leg{k + 1 < chain_.size() ? chain_[k + 1] : -1, chain_[k], true,
                            report_.replans};
      const SegmentResult back = follow(leg, {from, to, false});
      from = to;
      if (back.outcome == SegmentOutcome::kUnstable)
        return unstable("simulation unstable while returning: ");
      if (back.outcome == SegmentOutcome::kTimeUp)
        return Ending{RunOutcome::kGoalNotReached,
                      "simulated time ran out (simulation.max_time) while returning"};
      if (back.outcome == SegmentOutcome::kGoalReached)
        return Ending{RunOutcome::kSuccess, "the goal test passed"};
      if (back.outcome == SegmentOutcome::kStalled) {
        restore = true;
        ++report_.returns_restored;
      }
    }
    if (restore) {
      const SnapshotCheck restored = sim_.restore(snapshots_.at(target));
      if (!restored.ok())  // a snapshot this loop took of this simulator: a bug if it happens
        return Ending{RunOutcome::kUnstable, "restoring milestone " + std::to_string(target) +
                                                 " failed: " + restored.message};
    }
    chain_.resize(back_to + 1);
    current_ = target;
    return std::nullopt;
  }

  // One segment on the simulator, every step recorded at the run clock.
  SegmentResult follow(const SegmentInfo& info, const PathSegment& segment) {
    // Simulated time left, expressed on the simulator's clock.
    limits_.max_time =
        sim_.time() + std::max(0.0, scene_.simulation.max_time - context_.clock().time);
    const double dt = scene_.simulation.dt;
    const PlanView plan{&roadmap_, &report_.path, &report_.removed_edges};
    return follow_segment(sim_, *follower_, segment, goal_, limits_, dt,
                          [&](const Simulator&, const MaterialReading& reading) {
                            context_.clock().advance(dt);
                            recorder_.record(reading, info, plan);
                          });
  }

  Ending unstable(const std::string& prefix) {
    result_.instability = sim_.status();
    return Ending{RunOutcome::kUnstable, prefix + sim_.status().message};
  }

  RunResult finish(Ending ending) {
    result_.outcome = ending.outcome;
    result_.message = std::move(ending.message);
    // The body as it ends, which a last snapshot restore may have moved since the last record.
    result_.stats.final_centroid = mass_centroid(sim_.model(), sim_.positions());
    result_.stats.final_volume_ratio =
        measure_material(sim_.model(), sim_.positions()).volume_ratio;
    report_.distance_to_goal = norm(result_.stats.final_centroid - task_.goal);
    report_.milestones = roadmap_.milestone_count();
    report_.roadmap_edges = roadmap_.edge_count();
    report_.final_milestones = roadmap_.milestones();
    report_.final_edges = roadmap_.edges();
    result_.stats.wall_seconds = seconds_since(t0_);
    recorder_.finish(result_);
    return std::move(result_);
  }

  RunContext& context_;
  const Scene& scene_;
  const TaskSettings& task_;
  PlanningOptions options_;
  Simulator& sim_;
  RunResult result_;
  PlanningReport& report_;  // result_.planning
  StepRecorder recorder_;
  Roadmap roadmap_;
  std::unique_ptr<Follower> follower_;
  GoalSpec goal_;
  FollowLimits limits_;
  Clock::time_point t0_;
  MilestoneId goal_id_ = -1;
  MilestoneId current_ = -1;
  std::map<MilestoneId, SimSnapshot> snapshots_;  // taken when the body arrived at each
  std::vector<MilestoneId> chain_;                // milestones from the start to the body's one
};

}  // namespace

RunResult run_planning(RunContext& context, const PlanningOptions& options, Observers observers) {
  return PlanningLoop(context, options, observers).run();
}

}  // namespace softplan::run
