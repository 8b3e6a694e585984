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
// Growth is bounded by milestone *count*, never by wall-clock time, so a fixed seed gives the
// same roadmap on every run (see `seed` below for the one process-wide caveat).
//
// Removing edges never rebuilds the roadmap. OMPL headers stay in src/plan.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/geometry/vec3.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

class ObstacleField;

using MilestoneId = std::int32_t;

struct RoadmapEdge {
  MilestoneId a = -1;  // a < b
  MilestoneId b = -1;
};

// A ball (centre m, radius m) the point robot treats as solid from the moment it is blocked:
// no milestone is sampled inside, no new edge passes through it.
struct BlockedRegion {
  Vec3 center;
  double radius = 0.0;
};

// True when the point robot may occupy p (m).
using PointValidity = std::function<bool(const Vec3& p)>;

struct RoadmapConfig {
  PlannerKind kind = PlannerKind::kPrm;
  Aabb bounds{{-5, -5, -5}, {5, 5, 5}};  // m, sampling region
  int k_nearest = 10;                    // kPrm / kLazyPrm connections per new milestone
  double motion_resolution = 0.02;       // m, step of the straight-line edge check
  bool shortcut = false;  // shortest paths are shortcut to a subsequence of their milestones
  // Seeds OMPL's process-wide generator when the roadmap is constructed. OMPL derives the seed of
  // every sampler / nearest-neighbour structure / planner from one global sequence in
  // construction order, so two roadmaps built one after the other in the same process with the
  // same seed are identical only because the constructor re-seeds that sequence first; roadmaps
  // built concurrently (other threads) are not deterministic.
  unsigned seed = 1;
  // kRrtConnect: planner iterations one query may take before it reports "no path".
  int rrt_max_iterations = 20000;
};

RoadmapConfig roadmap_config(const Scene& scene);

class Roadmap {
 public:
  Roadmap(const RoadmapConfig& config, PointValidity validity);
  ~Roadmap();
  Roadmap(Roadmap&&) noexcept;
  Roadmap& operator=(Roadmap&&) noexcept;
  Roadmap(const Roadmap&) = delete;
  Roadmap& operator=(const Roadmap&) = delete;

  [[nodiscard]] const RoadmapConfig& config() const;

  // Samples until `count` more milestones are added (uniform in the bounds, rejected where
  // invalid), connecting each by the kind's strategy. Gives up after 1000·count + 10000 samples
  // (a space with almost no free volume) and returns the number actually added. kRrtConnect
  // grows nothing (returns 0).
  int grow(int count);

  // The milestone at p: an existing one at exactly p, else a new milestone connected like a
  // sampled one. An error when p is outside the bounds or invalid.
  Result<MilestoneId> attach(const Vec3& p);

  // Shortest (Euclidean length, A* with the straight-line heuristic) milestone sequence from
  // `from` to `to`, both included; empty when `to` is unreachable. kLazyPrm validates the edges
  // of the candidate and drops invalid ones; kRrtConnect falls back to an RRTConnect query.
  // With config.shortcut the result is greedily shortcut: consecutive milestones of the result
  // are joined by straight valid edges (added to the graph), never re-adding a removed edge.
  std::vector<MilestoneId> shortest_path(MilestoneId from, MilestoneId to);

  // Removes the edge a–b (either order). It is never re-created (a shortcut or a new milestone
  // cannot add it back). False when there was no such edge.
  bool remove_edge(MilestoneId a, MilestoneId b);

  // Blocks a ball: removes every edge whose segment passes closer than `radius` to `center` and
  // keeps all future samples and connections out of it. Returns the number of edges removed.
  int block_region(const Vec3& center, double radius);

  // Whether the point robot could move straight from p to q (validity at motion_resolution,
  // blocked regions included).
  [[nodiscard]] bool motion_valid(const Vec3& p, const Vec3& q) const;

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
// planner.clearance). `field` must outlive the roadmap.
Roadmap make_scene_roadmap(const Scene& scene, const ObstacleField& field);

struct PathQuery {
  std::vector<MilestoneId> path;  // empty when no path
  int milestones_added = 0;       // by growth during this query
  int searches = 0;               // shortest-path searches run
};

// The query of the original report's loop: the shortest path from `from` to `to`; while there is
// none, grows `growth_step` more milestones and searches again, until the roadmap holds
// `max_milestones` (then the path is empty: "no path" within the budget).
PathQuery find_path(Roadmap& roadmap, MilestoneId from, MilestoneId to, int max_milestones,
                    int growth_step = 250);

}  // namespace softplan
