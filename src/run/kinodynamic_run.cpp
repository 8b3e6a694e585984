// The kinodynamic run (run.hpp): plan a control sequence with the simulator in the loop
// (plan_kinodynamic), restore the start, replay the sequence on the same simulator with every
// step recorded, and report. Replaying is exact (snapshots restore bit for bit, the controls are
// functions of the state), so the replayed run is the planned one; replay_matched says so.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "follow/soft_world_watch.hpp"
#include "plan/kinodynamic.hpp"
#include "run/report_names.hpp"
#include "run/start_result.hpp"
#include "run/step_recorder.hpp"
#include "run/step_watch.hpp"
#include "sim/body_goal.hpp"
#include "sim/measured_step.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::run {
namespace {

using Clock = std::chrono::steady_clock;

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

KinodynamicProblem make_problem(const RunContext& context) {
  const Scene& scene = context.scene();
  KinodynamicProblem p;
  p.kind = scene.planner.kind;
  p.settings = scene.planner.kinodynamic;
  if (!(p.settings.max_force > 0.0)) p.settings.max_force = scene.follower.force;
  const StepWatch watch = step_watch(context);
  p.obstacles = watch.obstacles;
  p.moving = watch.moving;
  p.goal = goal_spec(*scene.task);
  p.limits = material_limits(scene.constraints);
  p.penetration_margin = watch.margin;
  p.bounds = scene.world.bounds;
  p.dt = scene.simulation.dt;
  p.max_time = context.simulator().time() + scene.simulation.max_time;
  p.seed = scene.planner.seed;
  return p;
}

// The run's stop with planner.max_seconds as an earlier deadline.
PlanningStop planner_stop(const RunContext& context, Clock::time_point t0) {
  PlanningStop stop;
  stop.deadline = context.wall_deadline(t0);
  stop.interrupt = context.interrupt();
  const double budget = context.scene().planner.max_seconds;
  if (budget > 0.0 && budget < 1e9)
    stop.deadline = std::min(stop.deadline, t0 + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(budget)));
  return stop;
}

class KinodynamicRun {
 public:
  KinodynamicRun(RunContext& context, Observers observers)
      : context_(context),
        scene_(context.scene()),
        sim_(context.simulator()),
        result_(start_result(context)),
        report_(result_.planning.emplace()),
        recorder_(context, observers, result_.stats),
        goal_(goal_spec(*scene_.task)) {
    report_.planner = scene_.planner.kind;
    report_.follower = scene_.follower.kind;
    report_.task = *scene_.task;
    report_.limits = scene_.constraints;
    report_.trace.sampler = scene_.planner.sampler;
  }

  RunResult run() {
    t0_ = Clock::now();
    recorder_.record();
    const SimSnapshot start = sim_.snapshot();
    if (goal_reached(goal_, sim_.model(), sim_.positions(), centroid()))
      return finish(RunOutcome::kSuccess, "the body starts at the goal", BudgetSetting::kNone);
    const KinodynamicProblem problem = make_problem(context_);
    const KinodynamicPlan plan = plan_kinodynamic(problem, sim_, planner_stop(context_, t0_));
    report_.plan_seconds = plan.seconds;
    KinodynamicTrace& trace = report_.kinodynamic.emplace(trace_of(plan, problem));
    if (!sim_.restore(start).ok())
      return finish(RunOutcome::kUnstable, "internal: the start snapshot did not restore",
                    BudgetSetting::kNone);
    if (plan.end == KinodynamicEnd::kInterrupted)
      return finish(RunOutcome::kInterrupted, "interrupted", BudgetSetting::kNone);
    const Replay replay = replay_plan(trace);
    trace.replay_matched = replay.matched == plan.solved() && !replay.failed;
    if (replay.stopped) return stopped();
    if (replay.failed) {
      result_.instability = sim_.status().ok() ? std::nullopt : std::optional(sim_.status());
      return finish(RunOutcome::kUnstable,
                    "internal: the replay broke a limit the plan kept (" + replay.why + ")",
                    BudgetSetting::kNone);
    }
    if (replay.matched)
      return finish(RunOutcome::kSuccess, "the goal test passed", BudgetSetting::kNone);
    if (plan.end == KinodynamicEnd::kDeadline && context_.wall_deadline(t0_) <= Clock::now())
      return finish(RunOutcome::kTimeBudget,
                    "the wall-clock budget ran out while planning (simulation.max_wall_seconds = " +
                        number_text(scene_.simulation.max_wall_seconds) + " s)",
                    BudgetSetting::kMaxWallSeconds);
    const bool deadline = plan.end == KinodynamicEnd::kDeadline;
    const BudgetSetting budget =
        deadline ? BudgetSetting::kMaxSeconds : BudgetSetting::kMaxPropagations;
    return finish(RunOutcome::kRoadmapBudget,
                  "no control sequence reached the goal within " +
                      std::string(kBudgetSettings.name(budget)) + " (" +
                      std::to_string(plan.propagations) +
                      " propagations); the body was driven to the closest state found, " +
                      number_text(plan.goal_distance) + " m from the goal",
                  budget);
  }

 private:
  struct Replay {
    bool matched = false;  // the goal test passed
    bool failed = false;   // a limit broke, or the simulator went unstable
    bool stopped = false;  // interrupt or wall-clock budget during the replay
    std::string why;
  };

  [[nodiscard]] Vec3 centroid() const { return mass_centroid(sim_.model(), sim_.positions()); }

  KinodynamicTrace trace_of(const KinodynamicPlan& plan, const KinodynamicProblem& problem) const {
    KinodynamicTrace t;
    t.controls = plan.controls;
    t.sim_steps_per_step = plan.sim_steps_per_step;
    t.step_duration = plan.sim_steps_per_step * problem.dt;
    t.end = plan.end;
    t.plan_goal_distance = plan.goal_distance;
    t.propagations = plan.propagations;
    t.invalid_propagations = plan.invalid_propagations;
    t.restores = plan.restores;
    t.planning_sim_steps = plan.sim_steps;
    t.tree_states = plan.tree_states;
    t.peak_snapshots = plan.peak_snapshots;
    t.snapshot_bytes = sim_.model().node_count() * 2 * sizeof(Vec3);
    return t;
  }

  // The controls from the start, every step recorded and judged as the planner judged it.
  Replay replay_plan(const KinodynamicTrace& trace) {
    Replay replay;
    const SoftBodyModel& model = sim_.model();
    const double dt = scene_.simulation.dt;
    const MaterialLimits limits = material_limits(scene_.constraints);
    const auto deadline = context_.wall_deadline(t0_);
    std::vector<Vec3> forces(model.node_count());
    const StepWatch watch = step_watch(context_);
    StepScratch scratch;
    SoftWorldWatch world(scene_.soft_obstacles, watch.margin);
    report_.path_positions = {centroid()};
    for (const ControlStep& control : trace.controls) {
      const std::int64_t steps =
          static_cast<std::int64_t>(control.steps) * trace.sim_steps_per_step;
      for (std::int64_t k = 0; k < steps; ++k) {
        if (context_.interrupted() || Clock::now() >= deadline) {
          replay.stopped = true;
          return replay;
        }
        std::fill(forces.begin(), forces.end(), Vec3{});
        add_control_forces(model, sim_.positions(), control.control, forces);
        sim_.set_external_forces(forces);
        MaterialReading reading;
        MaterialViolation world_violation = MaterialViolation::kNone;
        if (!watched_step(sim_, dt, watch, &world, reading, scratch, world_violation)) {
          replay.failed = true;
          replay.why = sim_.status().message;
          return replay;
        }
        context_.clock().advance(dt);
        recorder_.record(reading);
        if (check_material(reading, limits) != MaterialViolation::kNone ||
            world_violation != MaterialViolation::kNone) {
          replay.failed = true;
          replay.why = "material limit at step " + std::to_string(sim_.step_count());
          return replay;
        }
        // The planner judges the goal at the ends of propagation steps; so does the replay.
        if ((k + 1) % trace.sim_steps_per_step == 0 &&
            goal_reached(goal_, model, sim_.positions(), centroid())) {
          report_.path_positions.push_back(centroid());
          replay.matched = true;
          return replay;
        }
      }
      report_.path_positions.push_back(centroid());
    }
    return replay;
  }

  RunResult stopped() {
    if (context_.interrupted())
      return finish(RunOutcome::kInterrupted, "interrupted", BudgetSetting::kNone);
    return finish(RunOutcome::kTimeBudget,
                  "the wall-clock budget ran out (simulation.max_wall_seconds = " +
                      number_text(scene_.simulation.max_wall_seconds) + " s)",
                  BudgetSetting::kMaxWallSeconds);
  }

  RunResult finish(RunOutcome outcome, std::string message, BudgetSetting budget) {
    result_.outcome = outcome;
    result_.message = std::move(message);
    if (outcome == RunOutcome::kInterrupted) result_.interrupt_signal = context_.interrupt_signal();
    const Vec3 c = centroid();
    result_.stats.final_centroid = c;
    result_.stats.final_volume_ratio =
        measure_material(sim_.model(), sim_.positions()).volume_ratio;
    report_.final_goal = measure_goal(goal_, sim_.model(), sim_.positions(), c);
    // With a goal region the body's own distance to it (its farthest node), not the centroid's
    // to the region's centre, which may be 0 while the body sticks out.
    report_.distance_to_goal = goal_.region.kind != GoalRegionKind::kNone
                                   ? report_.final_goal.distance
                                   : norm(c - scene_.task->goal);
    if (!result_.success() && outcome != RunOutcome::kBadInput) {
      FailureReport f;
      f.budget = budget;
      f.hint = outcome == RunOutcome::kRoadmapBudget
                   ? "raise planner.kinodynamic.max_propagations or planner.max_force, or try "
                     "another planner.type"
                   : "";
      result_.failure = f;
    }
    result_.stats.wall_seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    recorder_.finish(result_);
    return std::move(result_);
  }

  RunContext& context_;
  const Scene& scene_;
  Simulator& sim_;
  RunResult result_;
  PlanningReport& report_;  // result_.planning
  StepRecorder recorder_;
  GoalSpec goal_;
  Clock::time_point t0_;
};

}  // namespace

RunResult run_kinodynamic(RunContext& context, Observers observers) {
  return KinodynamicRun(context, observers).run();
}

}  // namespace softplan::run
