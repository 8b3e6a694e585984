// The deformable-PRM loop (run.hpp): plan, follow segment by segment; a segment that breaks a
// material constraint or stalls the follower is a failed edge: count it against the edge and
// the place, remove the edge (and, after repeated failures there, seal the place), go back,
// replan. docs/planning.md ("What a failed segment proves") gives the reasoning.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "follow/follower.hpp"
#include "follow/soft_world_watch.hpp"
#include "plan/roadmap.hpp"
#include "plan/roadmap_cache.hpp"
#include "run/start_result.hpp"
#include "run/step_recorder.hpp"
#include "run/step_watch.hpp"
#include "scene/moving_obstacles.hpp"
#include "scene/scene_enums.hpp"
#include "sim/body_forces.hpp"
#include "sim/measured_step.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::run {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Clock::time_point after_seconds(Clock::time_point t0, double seconds) {
  if (!(seconds > 0.0) || seconds > 1e9) return Clock::time_point::max();
  return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

BrokenConstraint failure_name(SegmentOutcome outcome, MaterialViolation v) {
  if (outcome == SegmentOutcome::kStalled) return BrokenConstraint::kStall;
  switch (v) {
    case MaterialViolation::kSpringStrain:
      return BrokenConstraint::kMaxSpringStrain;
    case MaterialViolation::kTunnelled:
      return BrokenConstraint::kTunnelled;
    case MaterialViolation::kSoftObstacleStrain:
      return BrokenConstraint::kSoftObstacleStrain;
    case MaterialViolation::kSoftObstacleVolume:
      return BrokenConstraint::kSoftObstacleVolume;
    case MaterialViolation::kPrincipalStrain:
      return BrokenConstraint::kMaxPrincipalStrain;
    case MaterialViolation::kElementVolume:
      return BrokenConstraint::kMinElementVolumeRatio;
    case MaterialViolation::kVolumeLoss:
    case MaterialViolation::kNone:
      break;
  }
  return BrokenConstraint::kMinVolumeRatio;
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

std::uint64_t edge_key(MilestoneId a, MilestoneId b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32U) |
         static_cast<std::uint32_t>(b);
}

// An ending of the loop: the outcome and its sentence.
struct Ending {
  RunOutcome outcome;
  std::string message;
  BudgetSetting budget;  // the setting that ran out, if any
};

// Moving obstacles (docs/planning.md, "Moving obstacles"): a segment is blocked when a moving
// obstacle comes within the body's radius plus the planner's clearance of any point of it while
// the follower would be on it (its length at follower.speed, plus kWaitSlack), sampled every
// kWaitTimeStep; a waiting body is re-checked every kHoldSeconds.
constexpr double kWaitSlack = 1.0;      // s
constexpr double kWaitTimeStep = 0.05;  // s
constexpr double kHoldSeconds = 0.1;    // s

// An edge out of the roadmap until a time on the simulator's clock (a moving obstacle's block).
struct TemporaryBlock {
  MilestoneId a = -1;
  MilestoneId b = -1;
  double until = 0.0;  // s
};

// A place where segments failed: the body's centroid at the first failure there.
struct FailurePlace {
  Vec3 center;
  int failures = 0;
  bool sealed = false;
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
        roadmap_(make_scene_roadmap(scene_, context.obstacles(), context.planners())),
        follower_(make_follower(scene_.follower)),
        goal_(goal_spec(task_)) {
    report_.planner = scene_.planner.kind;
    report_.follower = scene_.follower.kind;
    report_.return_mode = options.return_mode;
    report_.task = task_;
    report_.limits = scene_.constraints;
    report_.trace.sampler = scene_.planner.sampler;
    if (!context.moving_obstacles().empty())
      report_.moving = MovingObstacleTrace{scene_.planner.moving_obstacles};
    limits_.material = material_limits(scene_.constraints);
    limits_.stall_time = scene_.follower.stall_time;
    limits_.assist_force = scene_.follower.force;
    limits_.stall_distance = scene_.follower.stall_distance;
    const StepWatch watch = step_watch(context);
    limits_.obstacles = watch.obstacles;
    limits_.moving = watch.moving;
    limits_.penetration_margin = watch.margin;
    limits_.soft_obstacles = scene_.soft_obstacles;
    limits_.stop = [this] { return stop_.due() != StopReason::kNone; };
    dt_ = scene_.simulation.dt;
  }

  RunResult run() {
    t0_ = Clock::now();
    stop_.deadline = context_.wall_deadline(t0_);
    stop_.interrupt = context_.interrupt();
    stop_.heartbeat = [this](std::size_t milestones) { recorder_.planning(milestones); };
    recorder_.record();  // the body before planning
    std::optional<Ending> ending = start();
    while (!ending) ending = follow_path();
    return finish(*ending);
  }

 private:
  // The initial roadmap (grown, or loaded from the cache), start and goal attached, the direct
  // start–goal segment tried. A body that starts within the goal tolerance has arrived.
  std::optional<Ending> start() {
    const Simulator& sim = sim_;
    if (goal_reached(goal_, sim.model(), sim.positions(),
                     mass_centroid(sim.model(), sim.positions())))
      return Ending{RunOutcome::kSuccess, "the body starts within the goal tolerance",
                    BudgetSetting::kNone};
    const Clock::time_point tp = Clock::now();
    initial_roadmap();
    const Result<MilestoneId> start = roadmap_.attach(task_.start);
    const Result<MilestoneId> goal = roadmap_.attach(task_.goal);
    if (start.ok() && goal.ok())
      report_.trace.direct_connection = roadmap_.connect(start.value(), goal.value());
    report_.plan_seconds += seconds_since(tp);
    if (!start.ok())
      return Ending{RunOutcome::kBadInput, "task.start: " + start.diagnostics()[0].message,
                    BudgetSetting::kNone};
    if (!goal.ok())
      return Ending{RunOutcome::kBadInput, "task.goal: " + goal.diagnostics()[0].message,
                    BudgetSetting::kNone};
    if (std::optional<Ending> stopped = stop_ending()) return stopped;
    goal_id_ = goal.value();
    current_ = start.value();
    snapshots_.emplace(current_, sim_.snapshot());
    report_.visited.push_back(current_);
    chain_ = {current_};
    return std::nullopt;
  }

  // planner.initial_milestones, from the cache when it holds them; then the sampler is reseeded
  // so that later growth is the same either way.
  void initial_roadmap() {
    const bool cacheable =
        !options_.roadmap_cache_dir.empty() && roadmap_.planner().traits.multi_query;
    std::optional<RoadmapCacheEntry> entry;
    if (cacheable) {
      entry = roadmap_cache_entry(options_.roadmap_cache_dir, scene_, context_.obstacles());
      // Checked against this scene: a key can be copied from any other (roadmap_cache.hpp).
      CachedRoadmap cached = load_cached_roadmap(*entry, roadmap_);
      report_.trace.cache_note = cached.note;
      if (cached.status == CacheLookup::kHit && roadmap_.import_graph(cached.graph).ok()) {
        report_.trace.cache = RoadmapCacheState::kHit;
        roadmap_.reseed(scene_.planner.seed);
        return;
      }
      report_.trace.cache = cached.status == CacheLookup::kStale      ? RoadmapCacheState::kStale
                            : cached.status == CacheLookup::kUnusable ? RoadmapCacheState::kUnusable
                                                                      : RoadmapCacheState::kMiss;
    }
    const int wanted = scene_.planner.initial_milestones;
    const bool complete = roadmap_.grow(wanted, planner_stop()) == wanted;
    // A roadmap cut short by a deadline or an interrupt is not the one the key describes.
    if (entry && complete) {
      Result<bool> stored = store_cached_roadmap(*entry, roadmap_.graph(), scene_.world.bounds);
      if (!stored.ok()) report_.trace.cache_note = stored.diagnostics()[0].to_string();
    }
    roadmap_.reseed(scene_.planner.seed);
  }

  // The run's stop, with the planner's own time budget as an earlier deadline.
  [[nodiscard]] PlanningStop planner_stop() const {
    PlanningStop stop = stop_;
    const double left = scene_.planner.max_seconds - report_.plan_seconds;
    if (scene_.planner.max_seconds > 0.0) {
      // A budget already spent is due now (after_seconds reads 0 as "no limit").
      const Clock::time_point now = Clock::now();
      stop.deadline = std::min(stop.deadline, left > 0.0 ? after_seconds(now, left) : now);
    }
    return stop;
  }

  // When the run's stop is due: interrupted, or the wall-clock budget.
  [[nodiscard]] std::optional<Ending> stop_ending() const {
    switch (stop_.due()) {
      case StopReason::kInterrupted:
        return Ending{RunOutcome::kInterrupted, "interrupted", BudgetSetting::kNone};
      case StopReason::kDeadline:
        return Ending{RunOutcome::kTimeBudget,
                      "the wall-clock budget ran out (simulation.max_wall_seconds = " +
                          seconds_text(scene_.simulation.max_wall_seconds) + ")",
                      BudgetSetting::kMaxWallSeconds};
      case StopReason::kNone:
        break;
    }
    return std::nullopt;
  }

  // Plans from the current milestone and follows the path until it ends the run or a segment
  // fails (then nullopt: replan).
  std::optional<Ending> follow_path() {
    restore_expired_blocks();
    const Clock::time_point tp = Clock::now();
    const PathQuery query = find_path(roadmap_, current_, goal_id_, scene_.planner.max_milestones,
                                      scene_.planner.growth_step, planner_stop());
    report_.plan_seconds += seconds_since(tp);
    report_.trace.rounds += query.rounds;
    report_.trace.searches += query.searches;
    if (query.path.empty() && !temporary_.empty()) return wait_for_a_block();
    if (query.path.empty()) return no_path(query);
    ++report_.trace.routes_found;
    report_.path = query.path;
    report_.path_positions.clear();
    for (MilestoneId id : query.path) report_.path_positions.push_back(roadmap_.milestone(id));
    if (!scene_.soft_obstacles.empty())
      report_.planned_deformation_energy = roadmap_.path_energy(query.path);

    for (std::size_t i = 0; i + 1 < query.path.size(); ++i) {
      const MilestoneId a = query.path[i];
      const MilestoneId b = query.path[i + 1];
      const PathSegment segment{roadmap_.milestone(a), roadmap_.milestone(b),
                                i + 2 == query.path.size()};
      if (report_.moving) {
        bool replan = false;
        if (std::optional<Ending> ended = clear_the_way(a, b, segment, replan)) return ended;
        if (replan) return std::nullopt;
      }
      limits_.check_material = true;
      limits_.arrive_tolerance = 0.0;
      SegmentResult r = follow({a, b, false, report_.replans}, segment);
      // A recovered instability: the same segment again from its start milestone, at half the step.
      while (r.outcome == SegmentOutcome::kUnstable && recover(a))
        r = follow({a, b, false, report_.replans}, segment);
      switch (r.outcome) {
        case SegmentOutcome::kArrived:
          current_ = b;
          snapshots_.insert_or_assign(current_, sim_.snapshot());
          report_.visited.push_back(current_);
          chain_.push_back(current_);
          break;
        case SegmentOutcome::kGoalReached:
          return Ending{RunOutcome::kSuccess, "the goal test passed", BudgetSetting::kNone};
        case SegmentOutcome::kUnstable:
          return unstable("simulation unstable: ");
        case SegmentOutcome::kTimeUp:
          return sim_time_up("");
        case SegmentOutcome::kStopped:
          return stop_ending();
        case SegmentOutcome::kStalled:
        case SegmentOutcome::kViolated:
          return handle_failure(a, b, segment, r);
      }
    }
    // The last segment ends with the goal test or a failure, never kArrived.
    return Ending{RunOutcome::kUnstable, "internal: the path ended short of the goal",
                  BudgetSetting::kNone};
  }

  // Whether a moving obstacle comes in the way of `segment` from time t on: at each time τ of the
  // traversal (sampled every kWaitTimeStep) the body is expected at follower.speed · (τ − t)
  // along the segment, give or take kWaitSlack seconds of that speed (a body that starts from rest
  // lags behind); every point of that stretch must be clear of the moving obstacles at τ by the
  // body's radius plus the planner's clearance.
  [[nodiscard]] bool segment_blocked(const PathSegment& segment, double t) const {
    const MovingObstacles& moving = context_.moving_obstacles();
    const double length = norm(segment.to - segment.from);
    const Vec3 dir = length > 0.0 ? (segment.to - segment.from) / length : Vec3{};
    const double speed = scene_.follower.speed;
    // No longer than the run's simulated time left (a crawling follower would ask for years).
    const double duration =
        std::min(length / speed + kWaitSlack,
                 std::max(0.0, scene_.simulation.max_time - context_.clock().time) + kWaitSlack);
    const double reach = context_.model().bounding_radius + scene_.planner.clearance;
    const double spacing = std::max(0.5 * reach, 1e-3);
    const auto times = static_cast<int>(std::ceil(duration / kWaitTimeStep));
    for (int i = 0; i <= times; ++i) {
      const double tau = t + i * kWaitTimeStep;
      const double expected = speed * (tau - t);
      const double lo = std::clamp(expected - speed * kWaitSlack, 0.0, length);
      const double hi = std::clamp(expected + spacing, 0.0, length);
      const auto points = static_cast<int>(std::ceil((hi - lo) / spacing));
      for (int k = 0; k <= points; ++k) {
        const double along = std::min(lo + k * spacing, hi);
        if (!moving.is_clear(segment.from + dir * along, reach, tau)) return true;
      }
    }
    return false;
  }

  // Before a segment: nothing in the way, or wait (planner.moving_obstacles: wait, at most
  // planner.wait_time), or take the edge out for planner.wait_time and set `replan`.
  std::optional<Ending> clear_the_way(MilestoneId a, MilestoneId b, const PathSegment& segment,
                                      bool& replan) {
    if (!segment_blocked(segment, sim_.time())) return std::nullopt;
    MovingObstacleTrace& trace = *report_.moving;
    // Past planner.max_replans temporary blocks the loop only waits: each block may regrow the
    // roadmap, and a block costs no simulated time to bound it.
    const bool may_block = trace.temporary_blocks < scene_.planner.max_replans;
    if (scene_.planner.moving_obstacles == MovingObstaclePolicy::kWait || !may_block) {
      ++trace.waits;
      const double give_up = sim_.time() + scene_.planner.wait_time;
      while (segment_blocked(segment, sim_.time())) {
        if (may_block && sim_.time() >= give_up) break;
        if (std::optional<Ending> ended = hold(segment.from, kHoldSeconds)) return ended;
      }
      if (!segment_blocked(segment, sim_.time())) return std::nullopt;
    }
    roadmap_.remove_edge(a, b);
    temporary_.push_back({a, b, sim_.time() + scene_.planner.wait_time});
    ++trace.temporary_blocks;
    replan = true;
    return std::nullopt;
  }

  // Edges whose block has expired go back into the roadmap.
  void restore_expired_blocks() {
    const double now = sim_.time();
    for (auto it = temporary_.begin(); it != temporary_.end();) {
      if (it->until > now) {
        ++it;
        continue;
      }
      if (roadmap_.restore_edge(it->a, it->b)) ++report_.moving->edges_restored;
      it = temporary_.erase(it);
    }
  }

  // No route while edges are out for moving obstacles: hold until the first comes back.
  std::optional<Ending> wait_for_a_block() {
    double first = temporary_.front().until;
    for (const TemporaryBlock& b : temporary_) first = std::min(first, b.until);
    ++report_.moving->waits;
    const Vec3 anchor = roadmap_.milestone(current_);
    while (sim_.time() < first - 0.5 * dt_)
      if (std::optional<Ending> ended = hold(anchor, first - sim_.time())) return ended;
    return std::nullopt;
  }

  // Holds the body at `anchor` for `seconds` of simulated time: a critically damped pull of the
  // centroid (follower.constraint_stiffness per kg, damping 2√k), every step recorded. Ends the
  // run on the usual stops, an unstable step, or a material limit broken while waiting (a moving
  // obstacle pressing the body).
  std::optional<Ending> hold(const Vec3& anchor, double seconds) {
    const SoftBodyModel& model = sim_.model();
    const double k = scene_.follower.constraint_stiffness;
    const double until = sim_.time() + seconds;
    std::vector<Vec3> forces(model.node_count());
    const StepWatch watch = step_watch(context_);
    StepScratch scratch;
    SoftWorldWatch world(scene_.soft_obstacles, watch.margin);
    const PlanView plan{&roadmap_, &report_.path, &report_.removed_edges};
    // At least one step, whatever `seconds` is: every caller loops until the clock has moved.
    do {
      if (std::optional<Ending> stopped = stop_ending()) return stopped;
      if (context_.clock().time >= scene_.simulation.max_time) return sim_time_up(" while waiting");
      const Vec3 c = mass_centroid(model, sim_.positions());
      const Vec3 v = mean_velocity(model, sim_.velocities());
      std::fill(forces.begin(), forces.end(), Vec3{});
      add_uniform_force(model, -model.total_mass * (k * (c - anchor) + 2.0 * std::sqrt(k) * v),
                        forces);
      sim_.set_external_forces(forces);
      MaterialReading reading;
      MaterialViolation world_violation = MaterialViolation::kNone;
      if (!watched_step(sim_, dt_, watch, &world, reading, scratch, world_violation))
        return unstable("simulation unstable while waiting: ");
      context_.clock().advance(dt_);
      report_.moving->wait_seconds += dt_;
      recorder_.record(reading, {current_, current_, false, report_.replans}, plan);
      if (check_material(reading, limits_.material) != MaterialViolation::kNone ||
          world_violation != MaterialViolation::kNone)
        return Ending{RunOutcome::kNoSafePath,
                      "a moving obstacle broke a material limit while the body waited at "
                      "milestone " +
                          std::to_string(current_),
                      BudgetSetting::kNone};
    } while (sim_.time() < until - 0.5 * dt_);
    return std::nullopt;
  }

  // No path from the current milestone: why, in the taxonomy's words.
  std::optional<Ending> no_path(const PathQuery& query) {
    if (query.end == QueryEnd::kInterrupted || (query.end == QueryEnd::kDeadline && stop_ending()))
      return stop_ending();
    const std::string size = std::to_string(roadmap_.milestone_count()) + " milestones";
    BudgetSetting budget = BudgetSetting::kMaxMilestones;
    std::string why = "within planner.max_milestones (" + size + ")";
    if (query.end == QueryEnd::kDeadline) {
      budget = BudgetSetting::kMaxSeconds;
      why = "within planner.max_seconds (" + size + ")";
    } else if (query.end == QueryEnd::kPlannerGaveUp) {
      budget = BudgetSetting::kRrtMaxIterations;
      why = "within planner.rrt_max_iterations of RRTConnect";
    } else if (query.end == QueryEnd::kNoFreeSpace) {
      budget = BudgetSetting::kMaxMilestones;
      why = "before the sampler stopped finding free space (" + size + ")";
    }
    if (report_.trace.routes_found == 0)
      return Ending{RunOutcome::kRoadmapBudget,
                    "start and goal were never connected " + why +
                        ": add milestones or change planner.sampler",
                    budget};
    return Ending{RunOutcome::kNoSafePath,
                  "every route found (" + std::to_string(report_.trace.routes_found) +
                      ") failed, and none is left from milestone " + std::to_string(current_) +
                      " " + why,
                  budget};
  }

  // A failed segment: counts against its edge and its place, removes the edge when it has no
  // attempts left and seals the place when that has none; goes back. nullopt: replan.
  std::optional<Ending> handle_failure(MilestoneId a, MilestoneId b, const PathSegment& segment,
                                       const SegmentResult& r) {
    RemovedEdge failed = describe_failure(a, b, segment, r);
    if (++edge_failures_[edge_key(a, b)] >= scene_.planner.edge_attempts) {
      failed.edge_removed = roadmap_.remove_edge(a, b);
      failed.edges_blocked = failed.edge_removed ? 1 : 0;
    }
    // The body goes back to the latest milestone on its chain that the failing place does not
    // touch: a milestone within one body radius of where the segment failed is itself part of
    // the squeeze (the body arrived there still compressed), so step back past it.
    const double body_radius = context_.model().bounding_radius;
    std::size_t back_to = chain_.size() - 1;
    while (back_to > 0 && norm(r.centroid - roadmap_.milestone(chain_[back_to])) < body_radius)
      --back_to;
    failed.returned_to = chain_[back_to];
    FailurePlace& place = place_of(r.centroid, body_radius);
    failed.failures_here = ++place.failures;
    if (!place.sealed && place.failures >= scene_.planner.passage_attempts) {
      seal(place, failed, body_radius);
      place.sealed = failed.block_radius > 0.0;
    }
    report_.removed_edges.push_back(failed);
    ++report_.replans;
    if (report_.replans > scene_.planner.max_replans)
      return Ending{RunOutcome::kReplanBudget,
                    "planner.max_replans (" + std::to_string(scene_.planner.max_replans) +
                        ") segments failed",
                    BudgetSetting::kMaxReplans};
    return go_back(back_to, r.centroid, damaged_world(r));
  }

  RemovedEdge describe_failure(MilestoneId a, MilestoneId b, const PathSegment& segment,
                               const SegmentResult& r) const {
    RemovedEdge failed;
    failed.a = a;
    failed.b = b;
    failed.from = segment.from;
    failed.to = segment.to;
    failed.constraint = failure_name(r.outcome, r.violation);
    if (r.outcome == SegmentOutcome::kStalled) {
      failed.value = norm(r.centroid - (segment.is_last ? task_.goal : segment.to));
      failed.limit = limits_.stall_distance;
    } else if (r.violation == MaterialViolation::kTunnelled) {
      failed.value = static_cast<double>(r.reading.penetration.tunnelled.size());
      failed.limit = 0.0;
    } else if (r.violation == MaterialViolation::kSoftObstacleStrain ||
               r.violation == MaterialViolation::kSoftObstacleVolume) {
      describe_world_damage(r, failed);
    } else if (r.violation == MaterialViolation::kPrincipalStrain) {
      failed.value = r.reading.max_principal_strain;
      failed.limit = limits_.material.max_principal_strain;
    } else if (r.violation == MaterialViolation::kElementVolume) {
      failed.value = r.reading.min_element_volume_ratio;
      failed.limit = limits_.material.min_element_volume_ratio;
    } else {
      const bool strain = r.violation == MaterialViolation::kSpringStrain;
      failed.value = strain ? r.reading.max_spring_strain : r.reading.volume_ratio;
      failed.limit =
          strain ? limits_.material.max_spring_strain : limits_.material.min_volume_ratio;
    }
    failed.where = r.centroid;
    failed.sim_time = context_.clock().time;
    return failed;
  }

  // A soft obstacle that broke its limits: which, its reading and its limit.
  void describe_world_damage(const SegmentResult& r, RemovedEdge& failed) const {
    const auto i = static_cast<std::size_t>(r.reading.broken_obstacle);
    if (r.reading.broken_obstacle < 0 || i >= r.reading.soft_obstacles.size()) return;
    const SoftObstacleReading& reading = r.reading.soft_obstacles[i];
    const bool strain = r.violation == MaterialViolation::kSoftObstacleStrain;
    failed.value = strain ? reading.max_spring_strain : reading.volume_ratio;
    if (i >= scene_.soft_obstacles.size()) return;
    const SoftObstacle& obstacle = scene_.soft_obstacles[i];
    failed.soft_obstacle = obstacle.name;
    failed.limit = (strain ? obstacle.limits.max_spring_strain : obstacle.limits.min_volume_ratio)
                       .value_or(0.0);
  }

  FailurePlace& place_of(const Vec3& where, double body_radius) {
    for (FailurePlace& p : places_)
      if (norm(p.center - where) < body_radius) return p;
    places_.push_back({where, 0, false});
    return places_.back();
  }

  // Blocks a ball around the place: every edge through it goes, no milestone is sampled in it.
  // Default radius: the body's radius plus the planner clearance, since the body touched what
  // stopped it within its radius and the point robot keeps the clearance from that; capped
  // below the distance to the milestone the body returns to and to the goal.
  void seal(const FailurePlace& place, RemovedEdge& failed, double body_radius) {
    double radius = options_.block_radius < 0.0 ? body_radius + scene_.planner.clearance
                                                : options_.block_radius;
    radius = std::min({radius, 0.9 * norm(place.center - roadmap_.milestone(failed.returned_to)),
                       0.9 * norm(place.center - task_.goal)});
    if (!(radius > 0.0)) return;
    failed.block_radius = radius;
    failed.edges_blocked += roadmap_.block_region(place.center, radius);
  }

  // A segment that broke a soft obstacle's limits: the world, not only the body, is rewound.
  [[nodiscard]] static bool damaged_world(const SegmentResult& r) {
    return r.violation == MaterialViolation::kSoftObstacleStrain ||
           r.violation == MaterialViolation::kSoftObstacleVolume;
  }

  // Back along the chain to chain_[back_to], milestone by milestone, material checks off; or
  // the snapshot taken there (restore mode, a stalled drive, or `rewind`: a failure that damaged
  // a soft obstacle, whose damage driving back would leave in the world for the next segment
  // to be blamed for).
  std::optional<Ending> go_back(std::size_t back_to, const Vec3& failed_at, bool rewind) {
    const MilestoneId target = chain_[back_to];
    bool restore = options_.return_mode == ReturnMode::kRestore || rewind;
    Vec3 from = failed_at;
    for (std::size_t k = chain_.size(); !restore && k-- > back_to;) {
      limits_.check_material = false;
      limits_.arrive_tolerance = scene_.follower.activation_radius;
      const Vec3 to = roadmap_.milestone(chain_[k]);
      // from = -1 on the first leg: it starts where the segment failed.
      const SegmentInfo leg{k + 1 < chain_.size() ? chain_[k + 1] : -1, chain_[k], true,
                            report_.replans};
      const SegmentResult back = follow(leg, {from, to, false});
      from = to;
      switch (back.outcome) {
        case SegmentOutcome::kUnstable:
          return unstable("simulation unstable while returning: ");
        case SegmentOutcome::kTimeUp:
          return sim_time_up(" while returning");
        case SegmentOutcome::kStopped:
          return stop_ending();
        case SegmentOutcome::kGoalReached:
          return Ending{RunOutcome::kSuccess, "the goal test passed", BudgetSetting::kNone};
        case SegmentOutcome::kStalled:
        case SegmentOutcome::kViolated:  // checks are off: a node tunnelled on the way back
          restore = true;
          ++report_.returns_restored;
          break;
        case SegmentOutcome::kArrived:
          break;
      }
    }
    if (restore) {
      const SnapshotCheck restored = sim_.restore(snapshots_.at(target));
      if (!restored.ok())  // a snapshot this loop took of this simulator: a bug if it happens
        return Ending{
            RunOutcome::kUnstable,
            "restoring milestone " + std::to_string(target) + " failed: " + restored.message,
            BudgetSetting::kNone};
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
    const double dt = dt_;
    const PlanView plan{&roadmap_, &report_.path, &report_.removed_edges};
    return follow_segment(sim_, *follower_, segment, goal_, limits_, dt,
                          [&](const Simulator&, const MaterialReading& reading) {
                            context_.clock().advance(dt);
                            recorder_.record(reading, info, plan);
                          });
  }

  // simulation.recovery_halvings: back to the segment's start milestone (its snapshot), half the
  // step from now on. False when the recoveries are used up (or none are allowed).
  bool recover(MilestoneId start) {
    if (result_.stats.recoveries >= scene_.simulation.recovery_halvings) return false;
    const auto found = snapshots_.find(start);
    if (found == snapshots_.end() || !sim_.restore(found->second).ok()) return false;
    dt_ *= 0.5;
    ++result_.stats.recoveries;
    result_.stats.final_dt = dt_;
    return true;
  }

  Ending unstable(const std::string& prefix) {
    result_.instability = sim_.status();
    return Ending{RunOutcome::kUnstable, prefix + sim_.status().message, BudgetSetting::kNone};
  }

  [[nodiscard]] Ending sim_time_up(const std::string& where) const {
    return Ending{RunOutcome::kTimeBudget,
                  "simulated time ran out" + where +
                      " (simulation.max_time = " + seconds_text(scene_.simulation.max_time) + ")",
                  BudgetSetting::kMaxTime};
  }

  [[nodiscard]] FailureReport failure_report(const Ending& ending) const {
    FailureReport f;
    f.budget = ending.budget;
    f.max_replans = scene_.planner.max_replans;
    for (const RemovedEdge& e : report_.removed_edges) {
      if (e.constraint == BrokenConstraint::kStall) ++f.removed_stall;
      if (e.constraint == BrokenConstraint::kMaxSpringStrain) ++f.removed_strain;
      if (e.constraint == BrokenConstraint::kMinVolumeRatio) ++f.removed_volume;
      if (e.constraint == BrokenConstraint::kTunnelled) ++f.removed_tunnelled;
      if (e.constraint == BrokenConstraint::kSoftObstacleStrain) ++f.removed_soft_obstacle_strain;
      if (e.constraint == BrokenConstraint::kSoftObstacleVolume) ++f.removed_soft_obstacle_volume;
      if (e.constraint == BrokenConstraint::kMaxPrincipalStrain) ++f.removed_principal_strain;
      if (e.constraint == BrokenConstraint::kMinElementVolumeRatio) ++f.removed_element_volume;
      if (!e.soft_obstacle.empty() &&
          std::find(f.damaged_soft_obstacles.begin(), f.damaged_soft_obstacles.end(),
                    e.soft_obstacle) == f.damaged_soft_obstacles.end())
        f.damaged_soft_obstacles.push_back(e.soft_obstacle);
      if (e.block_radius > 0.0) ++f.regions_blocked;
    }
    f.max_milestones = scene_.planner.max_milestones;
    f.hint = failure_hint(ending.outcome);
    return f;
  }

  [[nodiscard]] static std::string failure_hint(RunOutcome outcome) {
    switch (outcome) {
      case RunOutcome::kRoadmapBudget:
        return "add milestones (planner.max_milestones, planner.max_seconds) or change "
               "planner.sampler";
      case RunOutcome::kNoSafePath:
        return "this body cannot take any route the roadmap holds: a smaller or softer body, "
               "looser constraints, or more planner.passage_attempts";
      case RunOutcome::kReplanBudget:
        return "raise planner.max_replans";
      case RunOutcome::kTimeBudget:
        return "raise the budget named above";
      case RunOutcome::kUnstable:
        return "a smaller simulation.dt, or the implicit integrator";
      default:
        return "";
    }
  }

  RunResult finish(const Ending& ending) {
    result_.outcome = ending.outcome;
    result_.message = ending.message;
    if (ending.outcome == RunOutcome::kInterrupted)
      result_.interrupt_signal = context_.interrupt_signal();
    if (!result_.success() && ending.outcome != RunOutcome::kBadInput)
      result_.failure = failure_report(ending);
    // The body as it ends, which a last snapshot restore may have moved since the last record.
    result_.stats.final_centroid = mass_centroid(sim_.model(), sim_.positions());
    result_.stats.final_volume_ratio =
        measure_material(sim_.model(), sim_.positions()).volume_ratio;
    report_.final_goal =
        measure_goal(goal_, sim_.model(), sim_.positions(), result_.stats.final_centroid);
    // With a goal region the body's own distance to it (its farthest node), not the centroid's
    // to the region's centre, which may be 0 while the body sticks out.
    report_.distance_to_goal = goal_.region.kind != GoalRegionKind::kNone
                                   ? report_.final_goal.distance
                                   : norm(result_.stats.final_centroid - task_.goal);
    report_.milestones = roadmap_.milestone_count();
    report_.roadmap_edges = roadmap_.edge_count();
    report_.final_milestones = roadmap_.milestones();
    report_.final_edges = roadmap_.edges();
    report_.trace.counters = roadmap_.counters();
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
  PlanningStop stop_;  // the run's: wall-clock budget and interrupt
  Clock::time_point t0_;
  MilestoneId goal_id_ = -1;
  MilestoneId current_ = -1;
  double dt_ = 0.0;                               // s: simulation.dt, halved by each recovery
  std::map<MilestoneId, SimSnapshot> snapshots_;  // taken when the body arrived at each
  std::vector<MilestoneId> chain_;                // milestones from the start to the body's one
  std::map<std::uint64_t, int> edge_failures_;
  std::vector<FailurePlace> places_;
  std::vector<TemporaryBlock> temporary_;  // edges out for moving obstacles
};

}  // namespace

RunResult run_planning(RunContext& context, const PlanningOptions& options, Observers observers) {
  if (context.planners().at(context.scene().planner.kind).traits.kinodynamic)
    return run_kinodynamic(context, observers);
  return PlanningLoop(context, options, observers).run();
}

}  // namespace softplan::run
