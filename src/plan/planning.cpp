// Scene glue and the growing query; no OMPL here.

#include <algorithm>

#include "softplan/plan/roadmap.hpp"
#include "softplan/scene/obstacle_field.hpp"

namespace softplan {
RoadmapConfig roadmap_config(const Scene& scene) {
  RoadmapConfig config;
  config.kind = scene.planner.kind;
  config.bounds = scene.world.bounds;
  config.k_nearest = scene.planner.k_nearest;
  config.motion_resolution = scene.planner.motion_resolution;
  config.shortcut = scene.planner.shortcut;
  config.seed = scene.planner.seed;
  return config;
}

Roadmap make_scene_roadmap(const Scene& scene, const ObstacleField& field) {
  const double clearance = scene.planner.clearance;
  return Roadmap(roadmap_config(scene),
                 [&field, clearance](const Vec3& p) { return field.is_clear(p, clearance); });
}

PathQuery find_path(Roadmap& roadmap, MilestoneId from, MilestoneId to, int max_milestones,
                    int growth_step) {
  PathQuery query;
  const int step = growth_step > 0 ? growth_step : 250;
  for (;;) {
    query.path = roadmap.shortest_path(from, to);
    ++query.searches;
    if (!query.path.empty()) return query;
    const auto have = static_cast<int>(roadmap.milestone_count());
    if (have >= max_milestones || roadmap.config().kind == PlannerKind::kRrtConnect) return query;
    const int added = roadmap.grow(std::min(step, max_milestones - have));
    query.milestones_added += added;
    if (added == 0) return query;  // no free space left to sample
  }
}

}  // namespace softplan
