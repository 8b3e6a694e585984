// OMPL's control planners over the simulator (kinodynamic.hpp). The state space is R^6 (centroid,
// mean velocity) whose states also carry a shared handle to the simulator snapshot they stand
// for; OMPL allocates, copies and frees states through the space, so a snapshot lives exactly as
// long as some state (a tree node, a planner's scratch state) refers to it.

#include "plan/kinodynamic.hpp"

#include <ompl/base/Goal.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/PlannerData.h>
#include <ompl/control/SimpleDirectedControlSampler.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <unordered_set>

#include "plan/ompl_log.hpp"
#include "plan/ompl_rng.hpp"
#include "sim/body_forces.hpp"
#include "sim/measured_step.hpp"

namespace softplan {
namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;

// Live snapshot count (peak_snapshots) shared by every stored snapshot of one plan.
struct SnapshotTally {
  std::size_t live = 0;
  std::size_t peak = 0;
  std::uint64_t next_id = 1;
};

// A snapshot in the store: its id tells the propagator whether the simulator is already there.
struct StoredSnapshot {
  StoredSnapshot(SimSnapshot s, SnapshotTally& t)
      : snapshot(std::move(s)), id(t.next_id++), tally(t) {
    tally.peak = std::max(tally.peak, ++tally.live);
  }
  ~StoredSnapshot() { --tally.live; }
  StoredSnapshot(const StoredSnapshot&) = delete;
  StoredSnapshot& operator=(const StoredSnapshot&) = delete;
  SimSnapshot snapshot;
  std::uint64_t id;
  SnapshotTally& tally;
};

// KPIECE's discretisation: the centroid, in cells of `cell` metres.
class CentroidProjection final : public ob::ProjectionEvaluator {
 public:
  CentroidProjection(const ob::StateSpace* space, double cell)
      : ob::ProjectionEvaluator(space), cell_(cell) {}
  [[nodiscard]] unsigned int getDimension() const override { return 3; }
  void defaultCellSizes() override { cellSizes_.assign(3, cell_); }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    projection << v[0], v[1], v[2];
  }

 private:
  double cell_;
};

class BodyStateSpace final : public ob::RealVectorStateSpace {
 public:
  class StateType final : public ob::RealVectorStateSpace::StateType {
   public:
    std::shared_ptr<const StoredSnapshot> snapshot;  // null for a sampled (target) state
    bool valid = true;                               // no limit broken on the way here
    bool at_goal = false;
    double goal_distance = std::numeric_limits<double>::infinity();  // m (+ orientation term)
  };

  // Velocities enter the distance scaled by `velocity_seconds` (m per m/s). `timed`: a 7th
  // coordinate, the simulator's clock, weighted by `time_speed` (m per s) — with moving
  // obstacles the same place at another time is another state, and the tree must spread in time.
  // `cell`: KPIECE's cell size (m) over the centroid.
  BodyStateSpace(double velocity_seconds, bool timed, double time_speed, double cell)
      : ob::RealVectorStateSpace(timed ? 7 : 6),
        velocity_seconds_(velocity_seconds),
        time_speed_(time_speed),
        cell_(cell) {
    setName("body");
  }

  // StateSpace::setup() replaces a default projection registered from outside that has no cell
  // sizes set by hand with a RealVectorRandomLinearProjectionEvaluator, whose matrix OMPL draws
  // from its process-wide seed sequence (and which KPIECE would then discretise instead of the
  // centroid). Registered here, the centroid is the default projection of every setup.
  void registerProjections() override {
    registerDefaultProjection(std::make_shared<CentroidProjection>(this, cell_));
  }

  ob::State* allocState() const override {
    auto* s = new StateType();
    s->values = new double[dimension_];
    live_.insert(s);
    return s;
  }
  void freeState(ob::State* state) const override {
    auto* s = static_cast<StateType*>(state);
    live_.erase(s);
    delete[] s->values;
    delete s;
  }
  // Frees the states nobody freed. OMPL 1.5's SST never frees its witnesses' states (and
  // controls): they would keep their snapshots alive after the plan. Call once every planner
  // object of the plan is gone.
  void free_leaked() const {
    while (!live_.empty()) freeState(*live_.begin());
  }
  void copyState(ob::State* destination, const ob::State* source) const override {
    ob::RealVectorStateSpace::copyState(destination, source);
    auto* d = static_cast<StateType*>(destination);
    const auto* s = static_cast<const StateType*>(source);
    d->snapshot = s->snapshot;
    d->valid = s->valid;
    d->at_goal = s->at_goal;
    d->goal_distance = s->goal_distance;
  }
  double distance(const ob::State* a, const ob::State* b) const override {
    const double* x = a->as<StateType>()->values;
    const double* y = b->as<StateType>()->values;
    double sum = 0.0;
    for (unsigned i = 0; i < dimension_; ++i) {
      const double w = i < 3 ? 1.0 : i < 6 ? velocity_seconds_ : time_speed_;
      sum += w * w * (x[i] - y[i]) * (x[i] - y[i]);
    }
    return std::sqrt(sum);
  }

 private:
  double velocity_seconds_;
  double time_speed_;
  double cell_;
  mutable std::unordered_set<ob::State*> live_;  // allocated and not freed
};
using BodyState = BodyStateSpace::StateType;

// OMPL's uniform control sampler with a seed of its own (ompl_rng.hpp).
class SeededControlSampler final : public oc::RealVectorControlUniformSampler {
 public:
  SeededControlSampler(const oc::ControlSpace* space, std::uint_fast32_t seed)
      : oc::RealVectorControlUniformSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// RealVectorControlSpace with the same bookkeeping as BodyStateSpace (free_leaked).
class BodyControlSpace final : public oc::RealVectorControlSpace {
 public:
  BodyControlSpace(const ob::StateSpacePtr& space, unsigned dimension)
      : oc::RealVectorControlSpace(space, dimension) {}
  oc::Control* allocControl() const override {
    oc::Control* c = oc::RealVectorControlSpace::allocControl();
    live_.insert(c);
    return c;
  }
  void freeControl(oc::Control* control) const override {
    live_.erase(control);
    oc::RealVectorControlSpace::freeControl(control);
  }
  void free_leaked() const {
    while (!live_.empty()) freeControl(*live_.begin());
  }

 private:
  mutable std::unordered_set<oc::Control*> live_;
};

// The control vector's layout: force (3), then squeeze (1) if enabled, then torque (3) if enabled.
struct ControlLayout {
  double max_force = 0.0;
  double squeeze = 0.0;
  double torque = 0.0;
  [[nodiscard]] unsigned dimension() const {
    return 3U + (squeeze > 0.0 ? 1U : 0U) + (torque > 0.0 ? 3U : 0U);
  }
  [[nodiscard]] Vec3 clipped(const Vec3& v, double limit) const {
    const double n = norm(v);
    return n > limit && n > 0.0 ? v * (limit / n) : v;
  }
  [[nodiscard]] BodyControl decode(const oc::Control* control) const {
    const double* c = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    BodyControl out;
    out.force = clipped({c[0], c[1], c[2]}, max_force);
    unsigned next = 3;
    if (squeeze > 0.0) out.squeeze = std::clamp(c[next++], 0.0, squeeze);
    if (torque > 0.0) out.torque = clipped({c[next], c[next + 1], c[next + 2]}, torque);
    return out;
  }
};

// How far a state is from the goal, in metres: the position distance plus, with an orientation
// goal, the arc the body's bounding radius would sweep to close the angle.
double goal_cost(const GoalReading& r, const GoalSpec& goal, double body_radius) {
  double cost = r.distance;
  if (goal.orientation.enabled)
    cost += body_radius * r.orientation_error_deg * std::numbers::pi / 180.0;
  return cost;
}

// Everything the propagator changes while OMPL plans (OMPL's propagate is const).
struct PropagationCounters {
  std::int64_t propagations = 0;
  std::int64_t invalid = 0;
  std::int64_t restores = 0;
  std::int64_t sim_steps = 0;
  std::uint64_t at_snapshot = 0;  // the stored snapshot the simulator is at (0: unknown)
};

class BodyPropagator final : public oc::StatePropagator {
 public:
  BodyPropagator(oc::SpaceInformation* si, const KinodynamicProblem& problem, Simulator& sim,
                 const ControlLayout& layout, SnapshotTally& tally, PropagationCounters& counters,
                 const PlanningStop& stop)
      : oc::StatePropagator(si),
        problem_(problem),
        sim_(sim),
        layout_(layout),
        tally_(tally),
        counters_(counters),
        stop_(stop),
        steps_(sim_steps_per_step(problem.settings, problem.dt)),
        forces_(sim.model().node_count()) {}

  void propagate(const ob::State* state, const oc::Control* control, double /*duration*/,
                 ob::State* result) const override {
    const auto* from = state->as<BodyState>();
    auto* to = result->as<BodyState>();
    // The budget and the stop hold inside a planner iteration too: one extension may ask for
    // control_samples × max_steps propagations.
    if (counters_.propagations >= problem_.settings.max_propagations ||
        stop_.due() != StopReason::kNone) {
      mark_invalid(from, to);
      return;
    }
    ++counters_.propagations;
    // A goal state is not propagated further: the motion ends where the goal test passed (the
    // planners judge the goal at the ends of motions, the replay at every propagation step).
    if (!from->snapshot || !from->valid || from->at_goal) {
      mark_invalid(from, to);
      return;
    }
    if (counters_.at_snapshot != from->snapshot->id) {
      if (!sim_.restore(from->snapshot->snapshot).ok()) {
        mark_invalid(from, to);
        return;
      }
      ++counters_.restores;
    }
    counters_.at_snapshot = 0;
    const BodyControl body_control = layout_.decode(control);
    if (!run_steps(body_control)) {
      ++counters_.invalid;
      mark_invalid(from, to);
      return;
    }
    const SoftBodyModel& model = sim_.model();
    const std::span<const Vec3> x = sim_.positions();
    const Vec3 c = mass_centroid(model, x);
    const Vec3 v = mean_velocity(model, sim_.velocities());
    const GoalReading reading = measure_goal(problem_.goal, model, x, c);
    to->values[0] = c.x;
    to->values[1] = c.y;
    to->values[2] = c.z;
    to->values[3] = v.x;
    to->values[4] = v.y;
    to->values[5] = v.z;
    if (si_->getStateDimension() > 6) to->values[6] = sim_.time();
    to->valid = true;
    to->at_goal = reading.reached();
    to->goal_distance = goal_cost(reading, problem_.goal, model.bounding_radius);
    to->snapshot = std::make_shared<const StoredSnapshot>(sim_.snapshot(), tally_);
    counters_.at_snapshot = to->snapshot->id;
  }

  [[nodiscard]] bool canPropagateBackward() const override { return false; }

 private:
  // One propagation step; false at a broken limit, a tunnelled node, an unstable step, the
  // bounds or the time limit.
  bool run_steps(const BodyControl& control) const {
    const SoftBodyModel& model = sim_.model();
    for (int k = 0; k < steps_; ++k) {
      if (sim_.time() + 0.5 * problem_.dt > problem_.max_time) return false;
      std::fill(forces_.begin(), forces_.end(), Vec3{});
      add_control_forces(model, sim_.positions(), control, forces_);
      sim_.set_external_forces(forces_);
      MaterialReading reading;
      const bool stepped = measured_step(
          sim_, problem_.dt, {problem_.obstacles, problem_.moving, problem_.penetration_margin},
          reading, scratch_);
      ++counters_.sim_steps;
      if (!stepped) return false;
      if (check_material(reading, problem_.limits) != MaterialViolation::kNone) return false;
    }
    return contains(problem_.bounds, mass_centroid(model, sim_.positions()));
  }

  void mark_invalid(const BodyState* from, BodyState* to) const {
    for (unsigned i = 0; i < si_->getStateDimension(); ++i) to->values[i] = from->values[i];
    to->valid = false;
    to->at_goal = false;
    to->goal_distance = std::numeric_limits<double>::infinity();
    to->snapshot.reset();
  }

  const KinodynamicProblem& problem_;
  Simulator& sim_;
  ControlLayout layout_;
  SnapshotTally& tally_;
  PropagationCounters& counters_;
  const PlanningStop& stop_;
  int steps_;
  mutable std::vector<Vec3> forces_;
  mutable StepScratch scratch_;
};

class BodyValidity final : public ob::StateValidityChecker {
 public:
  BodyValidity(ob::SpaceInformation* si, const Aabb& bounds)
      : ob::StateValidityChecker(si), bounds_(bounds) {}
  bool isValid(const ob::State* state) const override {
    const auto* s = state->as<BodyState>();
    if (!s->valid) return false;
    return contains(bounds_, {s->values[0], s->values[1], s->values[2]});
  }

 private:
  Aabb bounds_;
};

// The goal as OMPL sees it: satisfied when the propagated body passed the task's goal test;
// distance (for approximate solutions and SST's goal bias) the goal cost; goal samples at the
// goal point at rest.
class BodyGoalRegion final : public ob::GoalSampleableRegion {
 public:
  BodyGoalRegion(const ob::SpaceInformationPtr& si, const GoalSpec& goal, double goal_time)
      : ob::GoalSampleableRegion(si), goal_(goal), goal_time_(goal_time) {
    setThreshold(0.0);
  }
  bool isSatisfied(const ob::State* st) const override { return st->as<BodyState>()->at_goal; }
  bool isSatisfied(const ob::State* st, double* distance) const override {
    if (distance != nullptr) *distance = distanceGoal(st);
    return isSatisfied(st);
  }
  double distanceGoal(const ob::State* st) const override {
    const auto* s = st->as<BodyState>();
    if (s->snapshot) return s->goal_distance;
    return norm(Vec3{s->values[0], s->values[1], s->values[2]} - goal_.goal);
  }
  void sampleGoal(ob::State* st) const override {
    auto* s = st->as<BodyState>();
    const Vec3 g = goal_.region.kind != GoalRegionKind::kNone ? goal_.region.center : goal_.goal;
    s->values[0] = g.x;
    s->values[1] = g.y;
    s->values[2] = g.z;
    s->values[3] = s->values[4] = s->values[5] = 0.0;
    // Timed: any time will do; the middle of the window keeps the goal near every layer.
    if (si_->getStateDimension() > 6) s->values[6] = goal_time_;
    s->snapshot.reset();
    s->valid = true;
    s->at_goal = false;
  }
  [[nodiscard]] unsigned int maxSampleCount() const override { return 1; }

 private:
  GoalSpec goal_;
  double goal_time_;
};

// OMPL's control planners with their own generators (goal bias, KPIECE's cell choice) and their
// trees' nearest-neighbour structures seeded from the plan (ompl_rng.hpp); their state and
// control samplers come from the spaces. setup() gives the trees their distance.
class SeededRrt final : public oc::RRT {
 public:
  SeededRrt(const oc::SpaceInformationPtr& si, detail::RunSeeds& seeds) : oc::RRT(si) {
    rng_.setLocalSeed(seeds.next(detail::RngRole::kPlanner));
    nn_ = std::make_shared<detail::SeededGnat<Motion*>>(
        seeds.next(detail::RngRole::kNearestNeighbors));
  }
};

class SeededSst final : public oc::SST {
 public:
  SeededSst(const oc::SpaceInformationPtr& si, detail::RunSeeds& seeds) : oc::SST(si) {
    rng_.setLocalSeed(seeds.next(detail::RngRole::kPlanner));
    nn_ = std::make_shared<detail::SeededGnat<Motion*>>(
        seeds.next(detail::RngRole::kNearestNeighbors));
    witnesses_ = std::make_shared<detail::SeededGnat<Motion*>>(
        seeds.next(detail::RngRole::kNearestNeighbors));
  }
};

// KPIECE1 keeps no nearest-neighbour structure (a grid over the projection).
class SeededKpiece final : public oc::KPIECE1 {
 public:
  SeededKpiece(const oc::SpaceInformationPtr& si, detail::RunSeeds& seeds) : oc::KPIECE1(si) {
    rng_.setLocalSeed(seeds.next(detail::RngRole::kPlanner));
  }
};

using ControlPlannerMaker = ob::PlannerPtr (*)(const KinodynamicProblem& problem,
                                               const oc::SpaceInformationPtr& si,
                                               double body_radius, detail::RunSeeds& seeds);

ob::PlannerPtr make_rrt(const KinodynamicProblem& problem, const oc::SpaceInformationPtr& si,
                        double /*body_radius*/, detail::RunSeeds& seeds) {
  auto rrt = std::make_shared<SeededRrt>(si, seeds);
  rrt->setGoalBias(problem.settings.goal_bias);
  return rrt;
}

ob::PlannerPtr make_sst(const KinodynamicProblem& problem, const oc::SpaceInformationPtr& si,
                        double body_radius, detail::RunSeeds& seeds) {
  auto sst = std::make_shared<SeededSst>(si, seeds);
  sst->setGoalBias(problem.settings.goal_bias);
  // A witness per ~half a body radius; OMPL's defaults (0.2, 0.1) assume unit scales.
  sst->setSelectionRadius(0.5 * body_radius);
  sst->setPruningRadius(0.25 * body_radius);
  return sst;
}

ob::PlannerPtr make_kpiece(const KinodynamicProblem& /*problem*/, const oc::SpaceInformationPtr& si,
                           double /*body_radius*/, detail::RunSeeds& seeds) {
  return std::make_shared<SeededKpiece>(si, seeds);
}

// The kinodynamic planners' OMPL side; each is also an entry of the planner registry
// (planner_registry.cpp, traits.kinodynamic). OMPL types stay here, so the makers are a table of
// their own.
struct ControlPlanner {
  PlannerKind id;
  ControlPlannerMaker make;
};
constexpr ControlPlanner kControlPlanners[] = {
    {PlannerKind::kKinodynamicRrt, &make_rrt},
    {PlannerKind::kSst, &make_sst},
    {PlannerKind::kKpiece, &make_kpiece},
};

ob::PlannerPtr make_planner(const KinodynamicProblem& problem, const oc::SpaceInformationPtr& si,
                            double body_radius, detail::RunSeeds& seeds) {
  for (const ControlPlanner& p : kControlPlanners)
    if (p.id == problem.kind) return p.make(problem, si, body_radius, seeds);
  return make_rrt(problem, si, body_radius, seeds);
}

// The solution (exact or the closest state) as control steps.
void read_solution(oc::PathControl& path, double step_seconds, const ControlLayout& layout,
                   KinodynamicPlan& plan) {
  const std::vector<oc::Control*>& controls = path.getControls();
  const std::vector<double>& durations = path.getControlDurations();
  for (std::size_t i = 0; i < controls.size(); ++i) {
    ControlStep step;
    step.control = layout.decode(controls[i]);
    step.steps = static_cast<int>(std::lround(durations[i] / step_seconds));
    if (step.steps > 0) plan.controls.push_back(step);
  }
}

}  // namespace

void add_control_forces(const SoftBodyModel& model, std::span<const Vec3> positions,
                        const BodyControl& control, std::span<Vec3> forces) {
  add_uniform_force(model, control.force, forces);
  if (!(control.squeeze > 0.0) && squared_norm(control.torque) == 0.0) return;
  const Vec3 c = mass_centroid(model, positions);
  if (control.squeeze > 0.0 && norm(control.force) > 0.0)
    add_squeeze(model, positions, c, normalized(control.force), control.squeeze, forces);
  if (squared_norm(control.torque) > 0.0) add_torque(model, positions, c, control.torque, forces);
}

int sim_steps_per_step(const KinodynamicSettings& settings, double dt) {
  if (!(dt > 0.0)) return 1;
  const double n = std::round(settings.step_duration / dt);
  return n < 1.0 ? 1 : n > 1e6 ? 1'000'000 : static_cast<int>(n);
}

double KinodynamicPlan::duration(double dt) const {
  std::int64_t steps = 0;
  for (const ControlStep& c : controls) steps += c.steps;
  return static_cast<double>(steps) * sim_steps_per_step * dt;
}

namespace {

// The plan's state space: the centroid inside the bounds, the mean velocity within max_speed
// (or the start's, when faster), and with moving obstacles the clock from now to max_time.
std::shared_ptr<BodyStateSpace> make_state_space(const KinodynamicProblem& problem,
                                                 const Simulator& sim, double step_seconds,
                                                 double body_radius,
                                                 const std::shared_ptr<detail::RunSeeds>& seeds) {
  const KinodynamicSettings& k = problem.settings;
  const bool timed = problem.moving != nullptr && !problem.moving->empty();
  const double start_time = sim.time();
  const double horizon = std::max(problem.max_time - start_time, step_seconds);
  // Time weighted so that the whole horizon counts as much as the world's diagonal.
  const double time_speed = norm(problem.bounds.max - problem.bounds.min) / horizon;
  auto space = std::make_shared<BodyStateSpace>(step_seconds * 0.5 * (k.min_steps + k.max_steps),
                                                timed, time_speed, body_radius);
  space->setStateSamplerAllocator(detail::seeded_state_samplers(seeds));
  ob::RealVectorBounds bounds(timed ? 7 : 6);
  if (timed) {
    bounds.setLow(6, start_time);
    bounds.setHigh(6, problem.max_time);
  }
  const Vec3 lo = problem.bounds.min;
  const Vec3 hi = problem.bounds.max;
  // OMPL drops a start outside the state bounds: a body thrown faster than max_speed widens them.
  const Vec3 v0 = mean_velocity(sim.model(), sim.velocities());
  const double speed_bound =
      std::max({k.max_speed, std::abs(v0.x), std::abs(v0.y), std::abs(v0.z)}) * (1.0 + 1e-9);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, i == 0 ? lo.x : i == 1 ? lo.y : lo.z);
    bounds.setHigh(i, i == 0 ? hi.x : i == 1 ? hi.y : hi.z);
    bounds.setLow(i + 3, -speed_bound);
    bounds.setHigh(i + 3, speed_bound);
  }
  space->setBounds(bounds);
  return space;
}

// The control space of `layout`: the force within max_force, the squeeze in [0, squeeze], the
// torque within its limit.
std::shared_ptr<BodyControlSpace> make_control_space(
    const std::shared_ptr<BodyStateSpace>& space, const ControlLayout& layout, double max_force,
    const std::shared_ptr<detail::RunSeeds>& seeds) {
  auto controls = std::make_shared<BodyControlSpace>(space, layout.dimension());
  ob::RealVectorBounds control_bounds(layout.dimension());
  for (unsigned i = 0; i < layout.dimension(); ++i) {
    const bool squeeze_dim = layout.squeeze > 0.0 && i == 3;
    const double limit = i < 3 ? max_force : squeeze_dim ? layout.squeeze : layout.torque;
    control_bounds.setLow(i, squeeze_dim ? 0.0 : -limit);
    control_bounds.setHigh(i, limit);
  }
  controls->setBounds(control_bounds);
  controls->setControlSamplerAllocator([seeds](const oc::ControlSpace* s) {
    return std::make_shared<SeededControlSampler>(s, seeds->next(detail::RngRole::kControlSampler));
  });
  return controls;
}

// The simulator's current state as the plan's start (its snapshot stored); the start's goal cost
// is the plan's until a path says otherwise.
void set_start_state(oc::SimpleSetup& setup, const std::shared_ptr<BodyStateSpace>& space,
                     const KinodynamicProblem& problem, Simulator& sim, double body_radius,
                     SnapshotTally& tally, PropagationCounters& counters, KinodynamicPlan& plan) {
  const bool timed = problem.moving != nullptr && !problem.moving->empty();
  ob::ScopedState<BodyStateSpace> start(space);
  auto* s = start.get();
  const SoftBodyModel& model = sim.model();
  const Vec3 c = mass_centroid(model, sim.positions());
  const Vec3 v0 = mean_velocity(model, sim.velocities());
  const double values[7] = {c.x, c.y, c.z, v0.x, v0.y, v0.z, sim.time()};
  std::copy(std::begin(values), std::begin(values) + (timed ? 7 : 6), s->values);
  const GoalReading reading = measure_goal(problem.goal, model, sim.positions(), c);
  s->at_goal = reading.reached();
  s->goal_distance = goal_cost(reading, problem.goal, body_radius);
  plan.goal_distance = s->goal_distance;
  s->snapshot = std::make_shared<const StoredSnapshot>(sim.snapshot(), tally);
  counters.at_snapshot = s->snapshot->id;
  setup.setStartState(start);
}

// Runs the planner until the first exact solution, the propagation budget or the stop; the
// plan's end, controls, goal distance and tree size from what it found.
void solve(oc::SimpleSetup& setup, const KinodynamicProblem& problem, const PlanningStop& stop,
           const PropagationCounters& counters, double step_seconds, const ControlLayout& layout,
           KinodynamicPlan& plan) {
  const std::int64_t budget = problem.settings.max_propagations;
  StopReason stopped = StopReason::kNone;
  const ob::PlannerTerminationCondition ptc([&] {
    if (counters.propagations >= budget) return true;
    stopped = stop.due();
    return stopped != StopReason::kNone;
  });
  // The first exact solution ends planning: SST would go on improving it until the budget ran
  // out, and a run wants the sequence, not the best one.
  const ob::PlannerStatus status = setup.solve(ob::plannerOrTerminationCondition(
      ptc, ob::exactSolnPlannerTerminationCondition(setup.getProblemDefinition())));

  if (status == ob::PlannerStatus::EXACT_SOLUTION) {
    plan.end = KinodynamicEnd::kSolved;
  } else {
    plan.end = stopped == StopReason::kInterrupted ? KinodynamicEnd::kInterrupted
               : stopped == StopReason::kDeadline  ? KinodynamicEnd::kDeadline
                                                   : KinodynamicEnd::kBudget;
  }
  if (setup.haveSolutionPath()) {
    oc::PathControl& path = setup.getSolutionPath();
    read_solution(path, step_seconds, layout, plan);
    const auto* last = path.getStates().back()->as<BodyState>();
    plan.goal_distance = last->goal_distance;
  }
  oc::PlannerData data(setup.getSpaceInformation());
  setup.getPlannerData(data);
  plan.tree_states = data.numVertices();
}

}  // namespace

KinodynamicPlan plan_kinodynamic(const KinodynamicProblem& problem, Simulator& sim,
                                 const PlanningStop& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  detail::setup_ompl_logging();
  const auto seeds = std::make_shared<detail::RunSeeds>(problem.seed);
  const KinodynamicSettings& k = problem.settings;
  KinodynamicPlan plan;
  plan.sim_steps_per_step = sim_steps_per_step(k, problem.dt);
  const double step_seconds = plan.sim_steps_per_step * problem.dt;
  const double body_radius = std::max(sim.model().bounding_radius, 1e-3);
  const double start_time = sim.time();
  const double horizon = std::max(problem.max_time - start_time, step_seconds);

  auto space = make_state_space(problem, sim, step_seconds, body_radius, seeds);
  const ControlLayout layout{k.max_force, k.squeeze_force,
                             problem.goal.orientation.enabled ? k.max_torque : 0.0};
  auto controls = make_control_space(space, layout, k.max_force, seeds);

  // Declared before the setup: the states it frees on destruction release their snapshots.
  SnapshotTally tally;
  PropagationCounters counters;
  {  // every OMPL object of the plan lives in this block
    oc::SimpleSetup setup(controls);
    const oc::SpaceInformationPtr& si = setup.getSpaceInformation();
    setup.setStatePropagator(
        std::make_shared<BodyPropagator>(si.get(), problem, sim, layout, tally, counters, stop));
    setup.setStateValidityChecker(std::make_shared<BodyValidity>(si.get(), problem.bounds));
    si->setPropagationStepSize(step_seconds);
    si->setMinMaxControlDuration(static_cast<unsigned>(k.min_steps),
                                 static_cast<unsigned>(k.max_steps));
    const auto samples = static_cast<unsigned>(k.control_samples);
    si->setDirectedControlSamplerAllocator([samples](const oc::SpaceInformation* s) {
      return std::make_shared<oc::SimpleDirectedControlSampler>(s, samples);
    });
    set_start_state(setup, space, problem, sim, body_radius, tally, counters, plan);
    setup.setGoal(std::make_shared<BodyGoalRegion>(si, problem.goal, start_time + 0.5 * horizon));
    setup.setPlanner(make_planner(problem, si, body_radius, *seeds));
    // What SST optimises (and would otherwise warn that it picked): the length of the state path.
    // Any solution satisfies it (threshold +inf), so SST returns its first one, as RRT does,
    // rather than improving it until the budget is spent.
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    setup.setOptimizationObjective(objective);
    solve(setup, problem, stop, counters, step_seconds, layout, plan);
  }
  // What is still allocated now leaked inside OMPL (SST's witnesses).
  space->free_leaked();
  controls->free_leaked();
  plan.propagations = counters.propagations;
  plan.invalid_propagations = counters.invalid;
  plan.restores = counters.restores;
  plan.sim_steps = counters.sim_steps;
  plan.peak_snapshots = tally.peak;
  plan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace softplan
