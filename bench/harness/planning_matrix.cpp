#include "harness/planning_matrix.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "plan/planner_registry.hpp"
#include "plan/roadmap.hpp"
#include "scene/obstacle_field.hpp"
#include "scene/scene_enums.hpp"
#include "softplan/base/exit_codes.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::bench {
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

int print_planning_matrix(const std::vector<std::string>& scenes, int seeds) {
  std::printf("| scene | planner | sampler | connected | median s | max s | median milestones |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const std::string& path : scenes) {
    Result<Scene> scene = load_scene(path);
    if (!scene || !scene->task) {
      std::fprintf(stderr, "softplan bench: %s: not a scene with a task\n", path.c_str());
      return to_int(ExitCode::kBadInput);
    }
    for (const auto& planner : kPlannerKinds.entries()) {
      const PlannerTraits& traits = builtin_planner(planner.value).traits;
      if (traits.kinodynamic) continue;  // no point-robot roadmap to measure
      for (const auto& sampler : kSamplerKinds.entries()) {
        if (!traits.multi_query && sampler.value != SamplerKind::kUniform)
          continue;  // grows no roadmap: its search draws its own states
        const PlanningCell c = plan_cell(scene.value(), planner.value, sampler.value, seeds);
        std::printf("| %s | %s | %s | %d/%d | %.3f | %.3f | %.0f |\n", c.scene.c_str(),
                    std::string(planner.name).c_str(), std::string(sampler.name).c_str(),
                    c.connected, c.seeds, c.median_seconds, c.max_seconds, c.median_milestones);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

}  // namespace softplan::bench
