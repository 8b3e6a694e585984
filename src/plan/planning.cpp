// Scene glue and the growing query; no OMPL here.

#include <algorithm>
#include <memory>
#include <optional>
#include <utility>

#include "plan/deformation_cost.hpp"
#include "plan/planner_registry.hpp"
#include "plan/roadmap.hpp"
#include "scene/obstacle_field.hpp"

namespace softplan {
RoadmapConfig roadmap_config(const Scene& scene, const PlannerRegistry& planners) {
  RoadmapConfig config;
  config.kind = scene.planner.kind;
  config.planners = planners;
  config.sampler = scene.planner.sampler;
  // Narrow passages are about as wide as the clearance band they lie between (docs/planning.md,
  // "Samplers": the spread measured best on the shipped scenes).
  config.sampler_std_dev =
      scene.planner.sampler_std_dev > 0.0
          ? scene.planner.sampler_std_dev
          : std::max(2.0 * scene.planner.clearance, 4.0 * scene.planner.motion_resolution);
  config.rrt_range = scene.planner.rrt_range;
  config.rrt_max_iterations = scene.planner.rrt_max_iterations;
  config.bounds = scene.world.bounds;
  config.k_nearest = scene.planner.k_nearest;
  config.motion_resolution = scene.planner.motion_resolution;
  // auto (unset): a tree planner's path is a chain of random tree states, up to 2.3 times longer
  // than the roadmap's in large environments, so it is shortcut; a roadmap's shortest path keeps
  // the scene's choice (docs/planning.md, "The default planner").
  const PlannerTraits& traits = planners.at(scene.planner.kind).traits;
  const bool tree_planner = !traits.kinodynamic && traits.connection == RoadmapConnection::kNone;
  config.shortcut = scene.planner.shortcut.value_or(tree_planner);
  config.tree_seed = scene.planner.tree_seed;
  config.seed = scene.planner.seed;
  return config;
}

namespace {

// The scene's soft obstacles in the roadmap (make_scene_roadmap): planned around (avoid) or
// weighed (cost). The estimate is shared by the roadmap's closures, so the roadmap owns it.
Roadmap make_soft_scene_roadmap(const Scene& scene, const ObstacleField& field,
                                RoadmapConfig config, double horizon) {
  const double clearance = scene.planner.clearance;
  auto soft = std::make_shared<const DeformationEstimate>(scene);
  if (scene.planner.soft_obstacles == SoftObstaclePolicy::kAvoid) {
    config.clearance = [&field, soft, horizon](const Vec3& p) {
      const std::optional<ObstacleHit> hit = field.nearest(p, horizon);
      return std::min(hit ? hit->signed_distance : horizon, soft->distance(p, horizon));
    };
    return Roadmap(config, [&field, soft, clearance](const Vec3& p) {
      return field.is_clear(p, clearance) && soft->is_clear(p, clearance);
    });
  }
  const double resolution = scene.planner.motion_resolution;
  config.edge_energy = [soft, resolution](const Vec3& p, const Vec3& q) {
    return soft->edge_energy(p, q, resolution);
  };
  config.soft_cost = scene.planner.soft_cost;
  return Roadmap(config, [&field, soft, clearance](const Vec3& p) {
    return field.is_clear(p, clearance) && soft->within_limits(p);
  });
}

}  // namespace

Roadmap make_scene_roadmap(const Scene& scene, const ObstacleField& field,
                           const PlannerRegistry& planners) {
  const double clearance = scene.planner.clearance;
  RoadmapConfig config = roadmap_config(scene, planners);
  // How far beyond the planner clearance the max_clearance sampler looks for a better sample.
  const double horizon = clearance + norm(scene.world.bounds.max - scene.world.bounds.min);
  config.clearance = [&field, horizon](const Vec3& p) {
    const std::optional<ObstacleHit> hit = field.nearest(p, horizon);
    return hit ? hit->signed_distance : horizon;
  };
  if (!scene.soft_obstacles.empty())
    return make_soft_scene_roadmap(scene, field, std::move(config), horizon);
  return Roadmap(config,
                 [&field, clearance](const Vec3& p) { return field.is_clear(p, clearance); });
}

PathQuery find_path(Roadmap& roadmap, MilestoneId from, MilestoneId to, int max_milestones,
                    int growth_step, const PlanningStop& stop) {
  PathQuery query;
  const int step = growth_step > 0 ? growth_step : 250;
  bool seed_tried = false;
  const auto stopped = [&] {
    const StopReason why = stop.due();
    if (why == StopReason::kNone) return false;
    query.end = why == StopReason::kInterrupted ? QueryEnd::kInterrupted : QueryEnd::kDeadline;
    return true;
  };
  for (;;) {
    query.path = roadmap.shortest_path(from, to, stop);
    ++query.searches;
    if (!query.path.empty()) {
      query.end = QueryEnd::kFound;
      return query;
    }
    if (stopped()) return query;
    // The tree seed, tried once per query (and once per target: Roadmap::tree_seed_path).
    if (roadmap.config().tree_seed && roadmap.planner().traits.multi_query && !seed_tried) {
      seed_tried = true;
      query.tree_seeded = !roadmap.tree_seed_path(from, to, stop).empty();
      if (query.tree_seeded) continue;
      if (stopped()) return query;
    }
    // A planner that does not grow a roadmap has nothing more to try.
    if (!roadmap.planner().traits.multi_query) {
      query.end = QueryEnd::kPlannerGaveUp;
      return query;
    }
    const auto have = static_cast<int>(roadmap.milestone_count());
    if (have >= max_milestones) {
      query.end = QueryEnd::kMilestoneBudget;
      return query;
    }
    const int added = roadmap.grow(std::min(step, max_milestones - have), stop);
    ++query.rounds;
    query.milestones_added += added;
    if (stopped()) return query;
    if (added == 0) {
      query.end = QueryEnd::kNoFreeSpace;
      return query;
    }
  }
}

}  // namespace softplan
