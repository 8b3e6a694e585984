#pragma once
// Roadmap: the point-robot planner of the deformable-PRM loop. A point in R³ moves inside the
// world bounds; a position is valid when a caller-supplied predicate says so (for scenes: the
// point keeps `planner.clearance` from every obstacle, ObstacleField::is_clear). The body is
// expected to squeeze through passages narrower than its rest diameter: the simulator, not the
// planner, handles its extent.
//
// One persistent graph of milestones (positions, m) and straight edges, identified by stable
// MilestoneId values (never reused, never invalidated). Every planner kind keeps that graph:
//   kPrm       OMPL PRM, k-nearest connections, every edge checked when its milestone is added.
//   kPrmStar   OMPL PRM with the PRM* connection strategy (k grows with log n).
//   kLazyPrm   the same graph, edges added unchecked and validated only when a shortest path
//              uses them (Bohlin & Kavraki's lazy PRM); an invalid edge is dropped and the
//              search repeated.
//   kRrtConnect no roadmap of its own: each query that the graph cannot answer runs OMPL
//              RRTConnect between the two milestones and inserts the returned path into the
//              graph as a chain of milestones. Removing an edge therefore removes a segment of a
//              previous solution; the next RRTConnect query avoids it only through the blocked
//              regions (block_region), since a fresh tree has no memory of the edge itself.
// Milestones come from one of OMPL's valid-state samplers (RoadmapConfig::sampler): uniform, or
// one that concentrates samples near obstacles and in narrow passages (docs/planning.md,
// "Samplers"). Growth is bounded by milestone *count*, so a fixed seed gives the same roadmap on
// every run, in any thread (see `seed` below); a PlanningStop (a wall-clock deadline, an
// interrupt flag) can end it early, which is the one non-deterministic exit.
//
// An edge weighs its length; with soft obstacles weighed (RoadmapConfig::edge_energy and
// soft_cost, make_scene_roadmap) its length plus their estimated deformation cost, and every
// search is least-cost over those weights.
//
// Removing edges never rebuilds the roadmap. OMPL headers stay in src/plan.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "plan/planner_registry.hpp"
#include "scene/obstacle_field.hpp"
#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/geometry/vec3.hpp"
#include "softplan/plan/plan_records.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

class ObstacleField;

// A ball (centre m, radius m) the point robot treats as solid from the moment it is blocked:
// no milestone is sampled inside, no new edge passes through it.
struct BlockedRegion {
  Vec3 center;
  double radius = 0.0;
};

// True when the point robot may occupy p (m).
using PointValidity = std::function<bool(const Vec3& p)>;
// Distance (m) from p to the nearest obstacle surface (negative inside), for the max_clearance
// sampler. Optional: without it that sampler sees every valid point as equally clear.
using PointClearance = std::function<double(const Vec3& p)>;

// Why long planning work stopped early.
enum class StopReason { kNone, kDeadline, kInterrupted };

// Ends long planning work early: growth and RRTConnect queries poll it between samples.
// The default never stops.
struct PlanningStop {
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  // Non-zero once set (by a signal handler with the signal's number, by another thread).
  const std::atomic<int>* interrupt = nullptr;
  // Called with the roadmap's size every 256 milestones grow() adds (a progress line).
  std::function<void(std::size_t milestones)> heartbeat;

  [[nodiscard]] StopReason due() const;
};

// A roadmap as plain arrays, for the cache (roadmap_cache.hpp) and tests.
struct RoadmapGraph {
  std::vector<Vec3> milestones;        // #milestones, indexed by MilestoneId, m
  std::vector<RoadmapEdge> edges;      // sorted by (a, b)
  std::vector<RoadmapEdge> unchecked;  // kLazyPrm: edges not validated yet, sorted
};

struct RoadmapConfig {
  PlannerKind kind = PlannerKind::kPrm;
  PlannerRegistry planners;              // where `kind` is looked up (its traits and search)
  Aabb bounds{{-5, -5, -5}, {5, 5, 5}};  // m, sampling region
  SamplerKind sampler = SamplerKind::kUniform;
  PointClearance clearance;  // used by SamplerKind::kMaxClearance
  // m, kGaussian / kBridgeTest: how far from its first state the sampler draws the second;
  // 0: OMPL's default, 10% of the bounds' diagonal.
  double sampler_std_dev = 0.0;
  int k_nearest = 10;               // kPrm / kLazyPrm connections per new milestone
  double motion_resolution = 0.02;  // m, step of the straight-line edge check
  bool shortcut = false;  // shortest paths are shortcut to a subsequence of their milestones
  // A multi-query roadmap's find_path runs one RRTConnect query (tree_seed_path) the first time
  // its graph cannot join a pair with a given target, before growing (docs/planning.md, "The
  // default planner").
  bool tree_seed = false;
  // The roadmap's own randomness: every sampler, nearest-neighbour structure and planner of this
  // roadmap gets a seed derived from this one (OMPL's process-wide seed is not used), so the same
  // seed gives the same roadmap whatever other roadmaps or threads do meanwhile.
  unsigned seed = 1;
  // kRrtConnect: planner iterations one query may take before it reports "no path", and the
  // longest extension of its trees (m; 0: OMPL's default, 20% of the bounds' diagonal).
  int rrt_max_iterations = 200'000;
  double rrt_range = 0.0;
  // Soft obstacles (docs/planning.md, "Deformation cost"): the estimated deformation energy (J)
  // of moving straight from p to q. With soft_cost > 0 an edge weighs its length plus
  // soft_cost × that energy, and every search is least-cost; null or soft_cost 0: length alone
  // (then the roadmap is exactly the one without soft obstacles).
  std::function<double(const Vec3& p, const Vec3& q)> edge_energy;
  double soft_cost = 0.0;  // m per J
};

RoadmapConfig roadmap_config(const Scene& scene, const PlannerRegistry& planners = {});

class Roadmap {
 public:
  Roadmap(const RoadmapConfig& config, PointValidity validity);
  ~Roadmap();
  Roadmap(Roadmap&&) noexcept;
  Roadmap& operator=(Roadmap&&) noexcept;
  Roadmap(const Roadmap&) = delete;
  Roadmap& operator=(const Roadmap&) = delete;

  [[nodiscard]] const RoadmapConfig& config() const;
  // The entry of config.kind in config.planners.
  [[nodiscard]] const PlannerEntry& planner() const;

  // Samples until `count` more milestones are added (config.sampler, only valid states),
  // connecting each by the kind's strategy. Gives up after about 1000·count + 10000 raw samples
  // (a space with almost no free volume) or when `stop` is due, and returns the number actually
  // added. kRrtConnect grows nothing (returns 0).
  int grow(int count, const PlanningStop& stop = {});

  // Adds the straight edge a–b when the motion is valid and the edge was never removed; true
  // when the edge exists afterwards. The loop's direct start–goal attempt.
  bool connect(MilestoneId a, MilestoneId b);

  // Replaces the sampler by a fresh one seeded from `seed`, so that growth from here on does not
  // depend on how the roadmap got to this point (grown, or loaded from a cache).
  void reseed(unsigned seed);

  // The whole graph, and its inverse on an empty roadmap of the same config (an error when the
  // roadmap is not empty or an edge names a milestone that does not exist). Imported milestones
  // and edges are taken as they are: the cache checks that they belong to this config.
  [[nodiscard]] RoadmapGraph graph() const;
  Result<bool> import_graph(const RoadmapGraph& graph);

  [[nodiscard]] RoadmapCounters counters() const;

  // The milestone at p: an existing one at exactly p, else a new milestone connected like a
  // sampled one. An error when p is outside the bounds or invalid.
  Result<MilestoneId> attach(const Vec3& p);

  // Shortest (edge weights: Euclidean length, plus the deformation cost when config.soft_cost
  // weighs one; A* with the straight-line heuristic, admissible either way) milestone sequence
  // from `from` to `to`, both included; empty when `to` is unreachable. kLazyPrm validates the
  // edges of the candidate and drops invalid ones; kRrtConnect falls back to an RRTConnect query.
  // With config.shortcut the result is greedily shortcut: consecutive milestones of the result
  // are joined by straight valid edges (added to the graph), never re-adding a removed edge, and
  // with a deformation cost never one that costs more than the stretch of path it replaces.
  std::vector<MilestoneId> shortest_path(MilestoneId from, MilestoneId to,
                                         const PlanningStop& stop = {});

  // OMPL RRTConnect between two milestones, its path inserted as a chain of new milestones (the
  // rrt_connect planner's search); empty when it finds none within config.rrt_max_iterations or
  // `stop`, or when its only path is a removed edge.
  std::vector<MilestoneId> rrt_connect_path(MilestoneId from, MilestoneId to,
                                            const PlanningStop& stop = {});

  // The tree seed of a narrow passage: RRTConnect between two milestones (rrt_connect_path's
  // query, the same seeds), its path's states added as milestones connected by the kind's own
  // strategy (k nearest, PRM*), so the roadmap grows around the path and later queries and
  // replans search the graph as before. Only for a first query: empty when `to` was seeded or
  // answered by shortest_path before (a run's replans all aim at its goal, so they are never
  // seeded), or when RRTConnect finds nothing within a quarter of config.rrt_max_iterations or
  // `stop`.
  std::vector<MilestoneId> tree_seed_path(MilestoneId from, MilestoneId to,
                                          const PlanningStop& stop = {});

  // Removes the edge a–b (either order). It is never re-created (a shortcut or a new milestone
  // cannot add it back). False when there was no such edge.
  bool remove_edge(MilestoneId a, MilestoneId b);
  // Puts back an edge remove_edge took out (a temporary block: a moving obstacle that was in the
  // way has passed). The edge was valid when it was added, and the static obstacles have not
  // changed; an edge through a region blocked since (block_region) stays out. True when the edge
  // exists afterwards.
  bool restore_edge(MilestoneId a, MilestoneId b);

  // Blocks a ball: removes every edge whose segment passes closer than `radius` to `center` and
  // keeps all future samples and connections out of it. Returns the number of edges removed.
  int block_region(const Vec3& center, double radius);

  // Whether the point robot could move straight from p to q (validity at motion_resolution,
  // blocked regions included).
  [[nodiscard]] bool motion_valid(const Vec3& p, const Vec3& q) const;

  // The weight of a straight move p -> q: its length, plus config.soft_cost × its energy when the
  // roadmap weighs deformation (what every edge's weight is).
  [[nodiscard]] double motion_cost(const Vec3& p, const Vec3& q) const;
  // J: config.edge_energy summed over the path's consecutive milestones (0 without it).
  [[nodiscard]] double path_energy(std::span<const MilestoneId> path) const;

  [[nodiscard]] std::size_t milestone_count() const;
  [[nodiscard]] std::size_t edge_count() const;
  [[nodiscard]] Vec3 milestone(MilestoneId id) const;
  [[nodiscard]] std::vector<Vec3> milestones() const;    // #milestones, indexed by MilestoneId
  [[nodiscard]] std::vector<RoadmapEdge> edges() const;  // sorted by (a, b)
  [[nodiscard]] bool has_edge(MilestoneId a, MilestoneId b) const;
  [[nodiscard]] std::span<const BlockedRegion> blocked_regions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A roadmap for the scene: validity = inside world.bounds and ObstacleField::is_clear(p,
// planner.clearance). `field` must outlive the roadmap. A scene with soft obstacles adds them
// (DeformationEstimate, deformation_cost.hpp, owned by the roadmap): `planner.soft_obstacles:
// avoid` keeps the clearance from their rest meshes too; `cost` leaves their volume free and
// weighs each edge by planner.soft_cost × its estimated deformation energy.
Roadmap make_scene_roadmap(const Scene& scene, const ObstacleField& field,
                           const PlannerRegistry& planners = {});

// Why find_path returned.
enum class QueryEnd {
  kFound,            // a path
  kMilestoneBudget,  // the roadmap holds max_milestones and has no path
  kNoFreeSpace,      // growth found no valid sample (the free space is all but empty)
  kPlannerGaveUp,    // kRrtConnect: a query used its iterations without a path
  kDeadline,         // the stop's deadline passed
  kInterrupted,      // the stop's interrupt flag was set
};

struct PathQuery {
  std::vector<MilestoneId> path;  // empty when no path
  QueryEnd end = QueryEnd::kFound;
  int milestones_added = 0;  // by growth during this query
  int searches = 0;          // shortest-path searches run
  int rounds = 0;            // growth rounds run
  bool tree_seeded = false;  // an RRTConnect path was added first (RoadmapConfig::tree_seed)
};

// The query of the original report's loop, grown in rounds: the shortest path from `from` to
// `to`; with config.tree_seed, when there is none, first the tree seed (tree_seed_path); while
// there is still none, grows `growth_step` more milestones and searches again, until the
// roadmap holds `max_milestones` or `stop` is due (then the path is empty and `end` says why).
PathQuery find_path(Roadmap& roadmap, MilestoneId from, MilestoneId to, int max_milestones,
                    int growth_step = 250, const PlanningStop& stop = {});

}  // namespace softplan
