// Scene glue and the growing query; no OMPL here.

#include <array>

#include "softplan/plan/roadmap.hpp"
#include "softplan/scene/obstacle_field.hpp"

namespace softplan {
namespace {

constexpr std::array<std::string_view, 4> kPlannerNames = {"prm", "lazy_prm", "prm_star",
                                                           "rrt_connect"};
constexpr std::array<PlannerKind, 4> kPlannerKinds = {
    PlannerKind::kPrm, PlannerKind::kLazyPrm, PlannerKind::kPrmStar, PlannerKind::kRrtConnect};

}  // namespace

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

std::string_view planner_kind_name(PlannerKind kind) {
  for (std::size_t i = 0; i < kPlannerKinds.size(); ++i)
    if (kPlannerKinds[i] == kind) return kPlannerNames[i];
  return "unknown";
}

std::optional<PlannerKind> parse_planner_kind(std::string_view name) {
  for (std::size_t i = 0; i < kPlannerNames.size(); ++i)
    if (kPlannerNames[i] == name) return kPlannerKinds[i];
  return std::nullopt;
}

std::span<const std::string_view> planner_kind_names() { return kPlannerNames; }

}  // namespace softplan
