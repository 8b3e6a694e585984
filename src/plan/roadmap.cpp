// The only translation unit that includes OMPL (one OMPL TU costs ~4 s / 400 MB to compile:
// docs/planning.md, "OMPL facts this code relies on"). A thin subclass of ompl::geometric::PRM
// exposes the protected graph so that the loop can query by milestone id and remove edges
// without rebuilding anything.

#include "plan/roadmap.hpp"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/BridgeTestValidStateSampler.h>
#include <ompl/base/samplers/GaussianValidStateSampler.h>
#include <ompl/base/samplers/MaximizeClearanceValidStateSampler.h>
#include <ompl/base/samplers/ObstacleBasedValidStateSampler.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <set>
#include <string>
#include <unordered_set>
#include <utility>

#include "plan/ompl_log.hpp"
#include "plan/ompl_rng.hpp"
#include "plan/planner_registry.hpp"

namespace softplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Vec3 to_vec(const ob::State* s) {
  const auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
  return {rv->values[0], rv->values[1], rv->values[2]};
}

void set_state(ob::State* s, const Vec3& p) {
  auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
  rv->values[0] = p.x;
  rv->values[1] = p.y;
  rv->values[2] = p.z;
}

// Closest distance from c to the segment p -> q.
double segment_point_distance(const Vec3& p, const Vec3& q, const Vec3& c) {
  const Vec3 d = q - p;
  const double dd = squared_norm(d);
  const double t = dd > 0.0 ? std::clamp(dot(c - p, d) / dd, 0.0, 1.0) : 0.0;
  return norm(p + t * d - c);
}

// First parameter t in [0, 1] at which p + t(q − p) is inside the ball, or nullopt.
std::optional<double> segment_ball_entry(const Vec3& p, const Vec3& q, const BlockedRegion& ball) {
  const Vec3 d = q - p;
  const Vec3 f = p - ball.center;
  const double r2 = ball.radius * ball.radius;
  if (squared_norm(f) < r2) return 0.0;
  const double a = squared_norm(d);
  if (a <= 0.0) return std::nullopt;
  // |f + t d|² = r²  (quadratic in t), smallest root.
  const double b = dot(f, d);
  const double disc = b * b - a * (squared_norm(f) - r2);
  if (disc <= 0.0) return std::nullopt;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t < 0.0 || t > 1.0) return std::nullopt;
  return t;
}

// What validity and motion checks share; owned by Roadmap::Impl, referenced by the OMPL checkers.
struct CheckContext {
  PointValidity validity;
  PointClearance clearance;
  Aabb bounds;
  std::vector<BlockedRegion> blocked;
  bool accept_all_motions = false;  // lazy growth: edges go in unchecked
  mutable std::int64_t motion_checks = 0;

  [[nodiscard]] bool in_bounds(const Vec3& p) const {
    return p.x >= bounds.min.x && p.y >= bounds.min.y && p.z >= bounds.min.z &&
           p.x <= bounds.max.x && p.y <= bounds.max.y && p.z <= bounds.max.z;
  }
  [[nodiscard]] bool point_valid(const Vec3& p) const {
    if (!is_finite(p) || !in_bounds(p)) return false;
    for (const BlockedRegion& b : blocked)
      if (squared_norm(p - b.center) < b.radius * b.radius) return false;
    return validity(p);
  }
  [[nodiscard]] std::optional<double> first_blocked(const Vec3& p, const Vec3& q) const {
    std::optional<double> first;
    for (const BlockedRegion& b : blocked) {
      const std::optional<double> t = segment_ball_entry(p, q, b);
      if (t && (!first || *t < *first)) first = t;
    }
    return first;
  }
};

class PointValidityChecker : public ob::StateValidityChecker {
 public:
  PointValidityChecker(ob::SpaceInformation* si, const CheckContext* context)
      : ob::StateValidityChecker(si), context_(context) {}
  bool isValid(const ob::State* state) const override {
    return context_->point_valid(to_vec(state));
  }
  double clearance(const ob::State* state) const override {
    return context_->clearance ? context_->clearance(to_vec(state)) : 0.0;
  }

 private:
  const CheckContext* context_;
};

// The discrete straight-line check plus the blocked balls (and the lazy-growth switch).
class BlockingMotionValidator : public ob::MotionValidator {
 public:
  BlockingMotionValidator(ob::SpaceInformation* si, const CheckContext* context)
      : ob::MotionValidator(si), discrete_(si), context_(context) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (context_->accept_all_motions) return true;
    ++context_->motion_checks;
    const bool ok =
        !context_->first_blocked(to_vec(s1), to_vec(s2)) && discrete_.checkMotion(s1, s2);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (context_->accept_all_motions) return true;
    ++context_->motion_checks;
    std::pair<ob::State*, double> discrete_last{last_valid.first, 1.0};
    const bool discrete_ok = discrete_.checkMotion(s1, s2, discrete_last);
    double t_fail = discrete_ok ? 2.0 : discrete_last.second;
    if (const std::optional<double> t_block = context_->first_blocked(to_vec(s1), to_vec(s2)))
      t_fail = std::min(t_fail, *t_block);
    if (t_fail > 1.0) {
      ++valid_;
      return true;
    }
    ++invalid_;
    last_valid.second = t_fail;
    if (last_valid.first != nullptr)
      si_->getStateSpace()->interpolate(s1, s2, t_fail, last_valid.first);
    return false;
  }

 private:
  ob::DiscreteMotionValidator discrete_;
  const CheckContext* context_;
};

// Path length plus the deformation cost (RoadmapConfig::edge_energy, soft_cost): PRM weighs every
// edge it adds by the objective's motionCost, and add_edge below does too, so every edge of the
// graph (grown, attached, imported, restored, an RRTConnect chain) carries this weight. The
// heuristic stays the straight-line distance, a lower bound of this cost.
class DeformationObjective final : public ob::PathLengthOptimizationObjective {
 public:
  DeformationObjective(const ob::SpaceInformationPtr& si,
                       std::function<double(const Vec3&, const Vec3&)> energy, double soft_cost)
      : ob::PathLengthOptimizationObjective(si), energy_(std::move(energy)), soft_cost_(soft_cost) {
    description_ = "Path length plus deformation cost";
  }
  [[nodiscard]] ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    return ob::Cost(si_->distance(s1, s2) + soft_cost_ * energy_(to_vec(s1), to_vec(s2)));
  }

 private:
  std::function<double(const Vec3&, const Vec3&)> energy_;
  double soft_cost_;
};

// Whether the config weighs deformation at all (else the roadmap is the length-only one).
bool weighs_deformation(const RoadmapConfig& config) {
  return config.edge_energy && config.soft_cost > 0.0 && std::isfinite(config.soft_cost);
}

// R³ without OMPL's default projection: PRM and RRTConnect use none, and OMPL's default for
// three or more dimensions is a random one, drawn from its process-wide seed sequence at every
// setup (ompl_rng.hpp).
class PointSpace final : public ob::RealVectorStateSpace {
 public:
  PointSpace() : ob::RealVectorStateSpace(3) {}
  void registerProjections() override {}
};

// PRM with its protected graph made reachable (docs/planning.md, "OMPL facts this code relies
// on"), and its generators seeded from the plan (ompl_rng.hpp): its own (unused by the calls made
// here, seeded all the same) and its nearest-neighbour structure's.
class RoadmapPrm : public og::PRM {
 public:
  RoadmapPrm(const ob::SpaceInformationPtr& si, bool star, detail::RunSeeds& seeds)
      : og::PRM(si, star) {
    rng_.setLocalSeed(seeds.next(detail::RngRole::kPlanner));
    nn_ = std::make_shared<detail::SeededGnat<Vertex>>(
        seeds.next(detail::RngRole::kNearestNeighbors));
    nn_->setDistanceFunction([this](Vertex a, Vertex b) { return distanceFunction(a, b); });
  }

  Vertex add_connected(ob::State* state) { return addMilestone(state); }

  // A milestone without connection attempts (RRTConnect chains): the bookkeeping of
  // PRM::addMilestone minus the connection loop.
  Vertex add_unconnected(ob::State* state) {
    const Vertex m = boost::add_vertex(g_);
    stateProperty_[m] = state;
    totalConnectionAttemptsProperty_[m] = 1;
    successfulConnectionAttemptsProperty_[m] = 0;
    disjointSets_.make_set(m);
    nn_->add(m);
    return m;
  }

  void add_edge(Vertex a, Vertex b) {
    const ob::Cost weight = opt_->motionCost(stateProperty_[a], stateProperty_[b]);
    boost::add_edge(a, b, Graph::edge_property_type(weight), g_);
  }

  bool remove_edge(Vertex a, Vertex b) {
    if (!boost::edge(a, b, g_).second) return false;
    boost::remove_edge(a, b, g_);
    return true;
  }

  [[nodiscard]] const Graph& graph() const { return g_; }
  [[nodiscard]] const ob::State* state(Vertex v) const { return stateProperty_[v]; }
  [[nodiscard]] double weight(const Edge& e) const { return weightProperty_[e].value(); }
};

using Vertex = RoadmapPrm::Vertex;

// RRTConnect with its generator and both trees' nearest-neighbour structures seeded from the plan
// (its samplers come from the space: ompl_rng.hpp). setup() gives the trees their distance.
// Its three seeds are drawn when the roadmap is made (RrtSeeds), right after PRM's, so that the
// planner made at the first query gets the same ones whatever the roadmap did meanwhile (a
// reseed restarts the streams).
struct RrtSeeds {
  explicit RrtSeeds(detail::RunSeeds& seeds)
      : planner(seeds.next(detail::RngRole::kPlanner)),
        start_tree(seeds.next(detail::RngRole::kNearestNeighbors)),
        goal_tree(seeds.next(detail::RngRole::kNearestNeighbors)) {}
  std::uint_fast32_t planner;
  std::uint_fast32_t start_tree;
  std::uint_fast32_t goal_tree;
};

class SeededRrtConnect final : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, const RrtSeeds& seeds) : og::RRTConnect(si) {
    rng_.setLocalSeed(seeds.planner);
    tStart_ = std::make_shared<detail::SeededGnat<Motion*>>(seeds.start_tree);
    tGoal_ = std::make_shared<detail::SeededGnat<Motion*>>(seeds.goal_tree);
  }
};

// The tree seed's share of planner.rrt_max_iterations (1/4: 50 000 of the default 200 000;
// the traps' seeds took at most 18 300, seeds 1-20, docs/planning.md "The default planner").
constexpr int kSeedShare = 4;

std::uint64_t edge_key(MilestoneId a, MilestoneId b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32U) |
         static_cast<std::uint32_t>(b);
}

// The Gaussian and bridge-test samplers draw their second state at this standard deviation
// from the first (OMPL's default is 10% of the bounds' diagonal).
double pair_std_dev(const RoadmapConfig& config) {
  const double extent = norm(config.bounds.max - config.bounds.min);
  return config.sampler_std_dev > 0.0 ? config.sampler_std_dev : 0.1 * extent;
}

ob::ValidStateSamplerPtr make_valid_sampler(const RoadmapConfig& config,
                                            const ob::SpaceInformation* si) {
  switch (config.sampler) {
    case SamplerKind::kGaussian: {
      auto s = std::make_shared<ob::GaussianValidStateSampler>(si);
      s->setStdDev(pair_std_dev(config));
      return s;
    }
    case SamplerKind::kObstacleBased:
      return std::make_shared<ob::ObstacleBasedValidStateSampler>(si);
    case SamplerKind::kBridgeTest: {
      auto s = std::make_shared<ob::BridgeTestValidStateSampler>(si);
      s->setStdDev(pair_std_dev(config));
      return s;
    }
    case SamplerKind::kMaxClearance:
      return std::make_shared<ob::MaximizeClearanceValidStateSampler>(si);
    case SamplerKind::kUniform:
      break;
  }
  return std::make_shared<ob::UniformValidStateSampler>(si);
}

}  // namespace

struct Roadmap::Impl {
  RoadmapConfig config;
  const PlannerEntry* planner = nullptr;  // config.planners.at(config.kind)
  CheckContext context;
  // Shared with the space's sampler allocator; this plan's alone (ompl_rng.hpp).
  std::shared_ptr<detail::RunSeeds> seeds;
  std::shared_ptr<PointSpace> space;
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
  std::shared_ptr<RoadmapPrm> prm;
  std::shared_ptr<SeededRrtConnect> rrt;  // made at the first rrt_connect_path
  std::optional<RrtSeeds> rrt_seeds;
  ob::ValidStateSamplerPtr sampler;
  RoadmapCounters counters;
  std::set<std::uint64_t> removed;              // edges that must never come back
  std::unordered_set<std::uint64_t> unchecked;  // kLazyPrm: edges not validated yet
  // Targets tree_seed_path has seeded, or shortest_path has answered: no tree seed for them.
  std::set<MilestoneId> seeded_targets;

  Impl(const RoadmapConfig& cfg, PointValidity validity)
      : config(cfg), planner(&cfg.planners.at(cfg.kind)) {
    context.validity = std::move(validity);
    context.clearance = cfg.clearance;
    context.bounds = cfg.bounds;
    detail::setup_ompl_logging();
    seeds = std::make_shared<detail::RunSeeds>(cfg.seed);

    space = std::make_shared<PointSpace>();
    space->setStateSamplerAllocator(detail::seeded_state_samplers(seeds));
    ob::RealVectorBounds b(3);
    for (int i = 0; i < 3; ++i) {
      b.setLow(static_cast<unsigned>(i), cfg.bounds.min[i]);
      b.setHigh(static_cast<unsigned>(i), cfg.bounds.max[i]);
    }
    space->setBounds(b);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<PointValidityChecker>(si.get(), &context));
    si->setMotionValidator(std::make_shared<BlockingMotionValidator>(si.get(), &context));
    // OMPL takes the resolution as a fraction of the space's maximum extent, not in metres
    // (docs/planning.md, "OMPL facts this code relies on").
    si->setStateValidityCheckingResolution(
        std::clamp(cfg.motion_resolution / space->getMaximumExtent(), 1e-9, 1.0));
    si->setup();

    pdef = std::make_shared<ob::ProblemDefinition>(si);
    const ob::OptimizationObjectivePtr objective =
        weighs_deformation(cfg)
            ? std::make_shared<DeformationObjective>(si, cfg.edge_energy, cfg.soft_cost)
            : std::make_shared<ob::PathLengthOptimizationObjective>(si);
    objective->setCostThreshold(objective->infiniteCost());
    pdef->setOptimizationObjective(objective);

    const bool star = planner->traits.connection == RoadmapConnection::kStar;
    prm = std::make_shared<RoadmapPrm>(si, star, *seeds);
    prm->setProblemDefinition(pdef);
    if (!star) prm->setMaxNearestNeighbors(static_cast<unsigned>(std::max(1, cfg.k_nearest)));
    if (!prm->isSetup()) prm->setup();
    rrt_seeds.emplace(*seeds);
    sampler = make_valid_sampler(cfg, si.get());
  }

  [[nodiscard]] bool lazy() const { return planner->traits.lazy_edges; }
  [[nodiscard]] MilestoneId count() const {
    return static_cast<MilestoneId>(boost::num_vertices(prm->graph()));
  }
  [[nodiscard]] bool valid_id(MilestoneId id) const { return id >= 0 && id < count(); }
  [[nodiscard]] Vec3 position(MilestoneId id) const {
    return to_vec(prm->state(static_cast<Vertex>(id)));
  }

  // Adds a milestone connected by the kind's strategy; lazy edges are recorded as unchecked.
  MilestoneId add_connected(ob::State* state) {
    context.accept_all_motions = lazy();
    const Vertex m = prm->add_connected(state);
    context.accept_all_motions = false;
    if (lazy()) {
      const auto [begin, end] = boost::out_edges(m, prm->graph());
      for (auto e = begin; e != end; ++e)
        unchecked.insert(edge_key(static_cast<MilestoneId>(m),
                                  static_cast<MilestoneId>(boost::target(*e, prm->graph()))));
    }
    return static_cast<MilestoneId>(m);
  }

  MilestoneId add_unconnected(const Vec3& p) {
    ob::State* s = si->allocState();
    set_state(s, p);
    return static_cast<MilestoneId>(prm->add_unconnected(s));
  }

  void add_checked_edge(MilestoneId a, MilestoneId b) {
    if (!boost::edge(static_cast<Vertex>(a), static_cast<Vertex>(b), prm->graph()).second)
      prm->add_edge(static_cast<Vertex>(a), static_cast<Vertex>(b));
  }

  [[nodiscard]] bool motion_valid(const Vec3& p, const Vec3& q) const {
    ob::State* a = si->allocState();
    ob::State* b = si->allocState();
    set_state(a, p);
    set_state(b, q);
    const bool ok = si->isValid(a) && si->isValid(b) && si->checkMotion(a, b);
    si->freeState(a);
    si->freeState(b);
    return ok;
  }

  // A* over the graph's edge weights (length, plus the deformation cost when weighed) and the
  // straight-line heuristic (admissible: no weight is below its edge's length).
  // Ties break on the lower vertex id, so the result is deterministic.
  [[nodiscard]] std::vector<MilestoneId> astar(MilestoneId from, MilestoneId to) const {
    const auto& g = prm->graph();
    const std::size_t n = boost::num_vertices(g);
    const Vec3 goal = position(to);
    std::vector<double> cost(n, std::numeric_limits<double>::infinity());
    std::vector<MilestoneId> parent(n, -1);
    std::vector<char> closed(n, 0);
    using Entry = std::pair<double, MilestoneId>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    cost[static_cast<std::size_t>(from)] = 0.0;
    open.emplace(norm(position(from) - goal), from);
    while (!open.empty()) {
      const MilestoneId u = open.top().second;
      open.pop();
      if (closed[static_cast<std::size_t>(u)] != 0) continue;
      closed[static_cast<std::size_t>(u)] = 1;
      if (u == to) break;
      const auto [begin, end] = boost::out_edges(static_cast<Vertex>(u), g);
      for (auto e = begin; e != end; ++e) {
        const auto v = static_cast<MilestoneId>(boost::target(*e, g));
        const double c = cost[static_cast<std::size_t>(u)] + prm->weight(*e);
        if (c < cost[static_cast<std::size_t>(v)]) {
          cost[static_cast<std::size_t>(v)] = c;
          parent[static_cast<std::size_t>(v)] = u;
          open.emplace(c + norm(position(v) - goal), v);
        }
      }
    }
    if (from != to && parent[static_cast<std::size_t>(to)] < 0) return {};
    std::vector<MilestoneId> path{to};
    while (path.back() != from) path.push_back(parent[static_cast<std::size_t>(path.back())]);
    std::reverse(path.begin(), path.end());
    return path;
  }

  // kLazyPrm: validate the candidate's unchecked edges; false (and the bad edge dropped) when one
  // fails.
  bool validate_lazy(const std::vector<MilestoneId>& path) {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const std::uint64_t key = edge_key(path[i], path[i + 1]);
      if (unchecked.count(key) == 0) continue;
      unchecked.erase(key);
      if (!motion_valid(position(path[i]), position(path[i + 1]))) {
        prm->remove_edge(static_cast<Vertex>(path[i]), static_cast<Vertex>(path[i + 1]));
        return false;
      }
    }
    return true;
  }

  // RRTConnect from `from` to `to`; its inner states become milestones, each connected by the
  // kind's strategy when `connect_states` (the tree seed of a roadmap) or not at all (the
  // rrt_connect planner's chain), and joined by the solution's own (valid) segments.
  std::vector<MilestoneId> rrt_query(MilestoneId from, MilestoneId to, const PlanningStop& stop,
                                     bool connect_states = false) {
    ++counters.rrt_queries;
    pdef->clearStartStates();
    pdef->clearGoal();
    pdef->clearSolutionPaths();
    pdef->setStartAndGoalStates(prm->state(static_cast<Vertex>(from)),
                                prm->state(static_cast<Vertex>(to)), 1e-9);
    if (!rrt) {
      rrt = std::make_shared<SeededRrtConnect>(si, *rrt_seeds);
      if (config.rrt_range > 0.0) rrt->setRange(config.rrt_range);
    }
    rrt->clear();
    rrt->setProblemDefinition(pdef);
    int iterations = 0;
    // The tree seed gets a quarter of the budget: it is a shortcut to a connection growth would
    // also find, and where there is none (a sealed passage) the growth rounds still follow.
    const int limit = std::max(
        1, connect_states ? config.rrt_max_iterations / kSeedShare : config.rrt_max_iterations);
    // Bounded by iterations (evaluations of the condition), not time: deterministic unless the
    // stop ends it first.
    const ob::PlannerTerminationCondition ptc(
        [&] { return ++iterations > limit || stop.due() != StopReason::kNone; });
    ob::PlannerStatus status;
    try {
      status = rrt->solve(ptc);
    } catch (const ompl::Exception&) {
      return {};
    }
    if (status != ob::PlannerStatus::EXACT_SOLUTION) return {};
    const auto& states = pdef->getSolutionPath()->as<og::PathGeometric>()->getStates();
    // A two-state solution is the straight from–to edge: never re-add it once removed.
    if (states.size() == 2 && removed.count(edge_key(from, to)) != 0) return {};
    std::vector<MilestoneId> path{from};
    for (std::size_t i = 1; i + 1 < states.size(); ++i) {
      const MilestoneId id = connect_states ? add_connected(si->cloneState(states[i]))
                                            : add_unconnected(to_vec(states[i]));
      add_valid_edge(path.back(), id);
      path.push_back(id);
    }
    add_valid_edge(path.back(), to);
    path.push_back(to);
    return path;
  }

  // An edge known to be valid (a segment of an RRTConnect solution): checked, even where a lazy
  // connection put it in unchecked.
  void add_valid_edge(MilestoneId a, MilestoneId b) {
    unchecked.erase(edge_key(a, b));
    add_checked_edge(a, b);
  }

  [[nodiscard]] double motion_cost(const Vec3& p, const Vec3& q) const {
    const double length = norm(q - p);
    if (!weighs_deformation(config)) return length;
    return length + config.soft_cost * config.edge_energy(p, q);
  }

  // With a deformation cost, a straight jump may cross a soft obstacle the path went round: it
  // is taken only when it costs no more than the stretch path[i..j] it replaces.
  [[nodiscard]] bool jump_pays(const std::vector<MilestoneId>& path, std::size_t i,
                               std::size_t j) const {
    if (!weighs_deformation(config)) return true;
    double along = 0.0;
    for (std::size_t k = i; k < j; ++k)
      along += motion_cost(position(path[k]), position(path[k + 1]));
    return motion_cost(position(path[i]), position(path[j])) <= along;
  }

  // Greedy: from each kept milestone jump to the farthest later one reachable in a straight
  // valid line (that edge is added to the roadmap, a removed one never).
  std::vector<MilestoneId> shortcut(const std::vector<MilestoneId>& path) {
    if (path.size() < 3) return path;
    std::vector<MilestoneId> out{path.front()};
    std::size_t i = 0;
    while (i + 1 < path.size()) {
      std::size_t next = i + 1;
      for (std::size_t j = path.size() - 1; j > i + 1; --j) {
        if (removed.count(edge_key(path[i], path[j])) != 0) continue;
        if (motion_valid(position(path[i]), position(path[j])) && jump_pays(path, i, j)) {
          next = j;
          break;
        }
      }
      if (next > i + 1) add_checked_edge(path[i], path[next]);
      out.push_back(path[next]);
      i = next;
    }
    return out;
  }
};

Roadmap::Roadmap(const RoadmapConfig& config, PointValidity validity)
    : impl_(std::make_unique<Impl>(config, std::move(validity))) {}
Roadmap::~Roadmap() = default;
Roadmap::Roadmap(Roadmap&&) noexcept = default;
Roadmap& Roadmap::operator=(Roadmap&&) noexcept = default;

const RoadmapConfig& Roadmap::config() const { return impl_->config; }
const PlannerEntry& Roadmap::planner() const { return *impl_->planner; }

StopReason PlanningStop::due() const {
  if (interrupt != nullptr && interrupt->load(std::memory_order_relaxed) != 0)
    return StopReason::kInterrupted;
  if (deadline != std::chrono::steady_clock::time_point::max() &&
      std::chrono::steady_clock::now() >= deadline)
    return StopReason::kDeadline;
  return StopReason::kNone;
}

int Roadmap::grow(int count, const PlanningStop& stop) {
  if (count <= 0 || !impl_->planner->traits.multi_query) return 0;
  // Each sampler call makes up to getNrAttempts() raw attempts.
  const std::int64_t max_calls =
      (1000LL * count + 10000) / std::max(1U, impl_->sampler->getNrAttempts()) + 1;
  ob::State* work = impl_->si->allocState();
  int added = 0;
  for (std::int64_t s = 0; s < max_calls && added < count; ++s) {
    if ((s & 15) == 0 && stop.due() != StopReason::kNone) break;
    ++impl_->counters.sampler_calls;
    if (!impl_->sampler->sample(work) || !impl_->si->isValid(work)) continue;
    impl_->add_connected(impl_->si->cloneState(work));
    ++added;
    if (stop.heartbeat && added % 256 == 0) stop.heartbeat(milestone_count());
  }
  impl_->si->freeState(work);
  impl_->counters.milestones_grown += added;
  return added;
}

bool Roadmap::connect(MilestoneId a, MilestoneId b) {
  if (!impl_->valid_id(a) || !impl_->valid_id(b) || a == b) return false;
  if (has_edge(a, b)) {
    // kLazyPrm: an edge attach() added unchecked is validated now, so that "connected" is true.
    if (impl_->unchecked.erase(edge_key(a, b)) == 0) return true;
    if (impl_->motion_valid(impl_->position(a), impl_->position(b))) return true;
    impl_->prm->remove_edge(static_cast<Vertex>(a), static_cast<Vertex>(b));
    return false;
  }
  if (impl_->removed.count(edge_key(a, b)) != 0) return false;
  if (!impl_->motion_valid(impl_->position(a), impl_->position(b))) return false;
  impl_->add_checked_edge(a, b);
  return true;
}

void Roadmap::reseed(unsigned seed) {
  // Generation 1: a reseed with the constructor's seed must not replay the constructor's samples.
  impl_->seeds->restart(seed, 1U);
  impl_->sampler = make_valid_sampler(impl_->config, impl_->si.get());
}

RoadmapGraph Roadmap::graph() const {
  RoadmapGraph g;
  g.milestones = milestones();
  g.edges = edges();
  for (const std::uint64_t key : impl_->unchecked)
    g.unchecked.push_back(
        {static_cast<MilestoneId>(key >> 32U), static_cast<MilestoneId>(key & 0xffffffffU)});
  std::sort(g.unchecked.begin(), g.unchecked.end(), [](const RoadmapEdge& l, const RoadmapEdge& r) {
    return l.a != r.a ? l.a < r.a : l.b < r.b;
  });
  return g;
}

Result<bool> Roadmap::import_graph(const RoadmapGraph& graph) {
  if (impl_->count() != 0) return make_error({}, "", "the roadmap is not empty");
  const auto n = static_cast<MilestoneId>(graph.milestones.size());
  const auto bad = [n](const RoadmapEdge& e) {
    return e.a < 0 || e.b < 0 || e.a >= n || e.b >= n || e.a == e.b;
  };
  for (const RoadmapEdge& e : graph.edges)
    if (bad(e)) return make_error({}, "", "an edge names a milestone that does not exist");
  for (const RoadmapEdge& e : graph.unchecked)
    if (bad(e)) return make_error({}, "", "an edge names a milestone that does not exist");
  // PRM's bookkeeping for each vertex, edges added like grown ones (same weights).
  for (const Vec3& p : graph.milestones) impl_->add_unconnected(p);
  for (const RoadmapEdge& e : graph.edges) impl_->add_checked_edge(e.a, e.b);
  for (const RoadmapEdge& e : graph.unchecked) impl_->unchecked.insert(edge_key(e.a, e.b));
  return true;
}

RoadmapCounters Roadmap::counters() const {
  RoadmapCounters c = impl_->counters;
  c.motion_checks = impl_->context.motion_checks;
  return c;
}

Result<MilestoneId> Roadmap::attach(const Vec3& p) {
  for (MilestoneId id = 0; id < impl_->count(); ++id)
    if (impl_->position(id) == p) return id;
  if (!impl_->context.in_bounds(p))
    return make_error({}, "", "position is outside the world bounds");
  if (!impl_->context.point_valid(p))
    return make_error({}, "", "position is not clear of the obstacles by the planner clearance");
  ob::State* s = impl_->si->allocState();
  set_state(s, p);
  if (impl_->planner->traits.connection == RoadmapConnection::kNone)
    return static_cast<MilestoneId>(impl_->prm->add_unconnected(s));
  return impl_->add_connected(s);
}

std::vector<MilestoneId> Roadmap::shortest_path(MilestoneId from, MilestoneId to,
                                                const PlanningStop& stop) {
  if (!impl_->valid_id(from) || !impl_->valid_id(to)) return {};
  std::vector<MilestoneId> path;
  for (;;) {
    path = impl_->astar(from, to);
    if (path.empty() || !impl_->lazy() || impl_->validate_lazy(path)) break;
  }
  if (path.empty() && impl_->planner->search != nullptr)
    path = impl_->planner->search(*this, from, to, stop);
  if (impl_->config.shortcut) path = impl_->shortcut(path);
  // A target the roadmap has answered is no first query any more: its replans are the roadmap's.
  if (!path.empty()) impl_->seeded_targets.insert(to);
  return path;
}

std::vector<MilestoneId> Roadmap::rrt_connect_path(MilestoneId from, MilestoneId to,
                                                   const PlanningStop& stop) {
  if (!impl_->valid_id(from) || !impl_->valid_id(to)) return {};
  return impl_->rrt_query(from, to, stop);
}

std::vector<MilestoneId> Roadmap::tree_seed_path(MilestoneId from, MilestoneId to,
                                                 const PlanningStop& stop) {
  if (!impl_->valid_id(from) || !impl_->valid_id(to)) return {};
  if (!impl_->seeded_targets.insert(to).second) return {};
  const bool connect = impl_->planner->traits.connection != RoadmapConnection::kNone;
  return impl_->rrt_query(from, to, stop, connect);
}

bool Roadmap::remove_edge(MilestoneId a, MilestoneId b) {
  if (!impl_->valid_id(a) || !impl_->valid_id(b)) return false;
  impl_->removed.insert(edge_key(a, b));
  impl_->unchecked.erase(edge_key(a, b));
  return impl_->prm->remove_edge(static_cast<Vertex>(a), static_cast<Vertex>(b));
}

bool Roadmap::restore_edge(MilestoneId a, MilestoneId b) {
  if (!impl_->valid_id(a) || !impl_->valid_id(b) || a == b) return false;
  if (has_edge(a, b)) return true;
  if (impl_->context.first_blocked(impl_->position(a), impl_->position(b))) return false;
  impl_->removed.erase(edge_key(a, b));
  impl_->add_checked_edge(a, b);
  return true;
}

int Roadmap::block_region(const Vec3& center, double radius) {
  if (!(radius > 0.0) || !is_finite(center)) return 0;
  impl_->context.blocked.push_back({center, radius});
  int removed_count = 0;
  for (const RoadmapEdge& e : edges()) {
    if (segment_point_distance(milestone(e.a), milestone(e.b), center) < radius) {
      remove_edge(e.a, e.b);
      ++removed_count;
    }
  }
  return removed_count;
}

bool Roadmap::motion_valid(const Vec3& p, const Vec3& q) const { return impl_->motion_valid(p, q); }

double Roadmap::motion_cost(const Vec3& p, const Vec3& q) const { return impl_->motion_cost(p, q); }

double Roadmap::path_energy(std::span<const MilestoneId> path) const {
  if (!impl_->config.edge_energy) return 0.0;
  double e = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    e += impl_->config.edge_energy(milestone(path[i]), milestone(path[i + 1]));
  return e;
}

std::size_t Roadmap::milestone_count() const { return static_cast<std::size_t>(impl_->count()); }
std::size_t Roadmap::edge_count() const { return boost::num_edges(impl_->prm->graph()); }
Vec3 Roadmap::milestone(MilestoneId id) const {
  return impl_->valid_id(id) ? impl_->position(id) : Vec3{};
}

std::vector<Vec3> Roadmap::milestones() const {
  std::vector<Vec3> out;
  out.reserve(milestone_count());
  for (MilestoneId id = 0; id < impl_->count(); ++id) out.push_back(impl_->position(id));
  return out;
}

std::vector<RoadmapEdge> Roadmap::edges() const {
  const auto& g = impl_->prm->graph();
  std::vector<RoadmapEdge> out;
  out.reserve(boost::num_edges(g));
  const auto [begin, end] = boost::edges(g);
  for (auto e = begin; e != end; ++e) {
    auto a = static_cast<MilestoneId>(boost::source(*e, g));
    auto b = static_cast<MilestoneId>(boost::target(*e, g));
    if (a > b) std::swap(a, b);
    out.push_back({a, b});
  }
  std::sort(out.begin(), out.end(), [](const RoadmapEdge& l, const RoadmapEdge& r) {
    return l.a != r.a ? l.a < r.a : l.b < r.b;
  });
  return out;
}

bool Roadmap::has_edge(MilestoneId a, MilestoneId b) const {
  if (!impl_->valid_id(a) || !impl_->valid_id(b)) return false;
  return boost::edge(static_cast<Vertex>(a), static_cast<Vertex>(b), impl_->prm->graph()).second;
}

std::span<const BlockedRegion> Roadmap::blocked_regions() const { return impl_->context.blocked; }

}  // namespace softplan
