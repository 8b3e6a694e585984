#include "planning_matrix.hpp"

#include <algorithm>
#include <chrono>

#include "softplan/plan/roadmap.hpp"
#include "softplan/scene/obstacle_field.hpp"

namespace softplan::app {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

PlanningCell plan_cell(const Scene& scene, PlannerKind planner, SamplerKind sampler, int seeds) {
  PlanningCell cell;
  cell.scene = scene.name;
  cell.planner = planner;
  cell.sampler = sampler;
  cell.seeds = seeds;
  if (!scene.task) return cell;
  const ObstacleField field(scene.obstacles);
  std::vector<double> seconds;
  std::vector<double> milestones;
  for (int seed = 1; seed <= seeds; ++seed) {
    Scene s = scene;
    s.planner.kind = planner;
    s.planner.sampler = sampler;
    s.planner.seed = static_cast<unsigned>(seed);
    const auto t0 = std::chrono::steady_clock::now();
    Roadmap roadmap = make_scene_roadmap(s, field);
    roadmap.grow(s.planner.initial_milestones);
    roadmap.reseed(s.planner.seed);
    const Result<MilestoneId> from = roadmap.attach(s.task->start);
    const Result<MilestoneId> to = roadmap.attach(s.task->goal);
    bool found = false;
    if (from && to) {
      roadmap.connect(from.value(), to.value());
      found = !find_path(roadmap, from.value(), to.value(), s.planner.max_milestones,
                         s.planner.growth_step)
                   .path.empty();
    }
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    milestones.push_back(static_cast<double>(roadmap.milestone_count()));
    cell.connected += found ? 1 : 0;
  }
  cell.median_seconds = median(seconds);
  cell.max_seconds = *std::max_element(seconds.begin(), seconds.end());
  cell.median_milestones = median(milestones);
  return cell;
}

}  // namespace softplan::app
