// Planner figures for docs/performance.md ("Planner"): roadmap growth, the shortest-path query,
// and one replan step of the loop (remove the failing edge, block its region, re-query), on the
// shipped scenes through the simulator's ObstacleField.
//   build/bin/bench_plan --benchmark_min_time=0.2

#include <benchmark/benchmark.h>

#include <string>

#include "plan/roadmap.hpp"
#include "scene/obstacle_field.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

const Scene& scene_named(const std::string& name) {
  static const Scene narrow = load_scene(SOFTPLAN_SOURCE_DIR "/scenes/narrow_gap.yaml").value();
  static const Scene jumble = load_scene(SOFTPLAN_SOURCE_DIR "/scenes/jumble.yaml").value();
  return name == "jumble" ? jumble : narrow;
}

Scene with(const std::string& name, PlannerKind kind) {
  Scene scene = scene_named(name);
  scene.planner.kind = kind;
  return scene;
}

// Growth by milestone count: state(0) milestones from an empty roadmap.
void grow(benchmark::State& state, const std::string& name, PlannerKind kind) {
  const Scene scene = with(name, kind);
  const ObstacleField field(scene.obstacles);
  std::size_t edges = 0;
  for (auto _ : state) {
    Roadmap roadmap = make_scene_roadmap(scene, field);
    roadmap.grow(static_cast<int>(state.range(0)));
    edges = roadmap.edge_count();
    benchmark::DoNotOptimize(edges);
  }
  state.counters["edges"] = static_cast<double>(edges);
}

// Shortest start -> goal path on a grown roadmap (A*).
void query(benchmark::State& state, const std::string& name) {
  const Scene scene = with(name, PlannerKind::kPrm);
  const ObstacleField field(scene.obstacles);
  Roadmap roadmap = make_scene_roadmap(scene, field);
  roadmap.grow(static_cast<int>(state.range(0)));
  const MilestoneId s = roadmap.attach(scene.task->start).value();
  const MilestoneId g = roadmap.attach(scene.task->goal).value();
  std::size_t length = 0;
  for (auto _ : state) {
    length = roadmap.shortest_path(s, g).size();
    benchmark::DoNotOptimize(length);
  }
  state.counters["path_milestones"] = static_cast<double>(length);
}

// One replan of the loop: the middle edge of the current path fails; remove it, block a 0.1 m
// ball around its midpoint, re-query from its first milestone. Each iteration rebuilds the
// roadmap outside the timer, so every replan starts from the same roadmap.
void replan(benchmark::State& state, const std::string& name) {
  const Scene scene = with(name, PlannerKind::kPrm);
  const ObstacleField field(scene.obstacles);
  for (auto _ : state) {
    state.PauseTiming();
    Roadmap roadmap = make_scene_roadmap(scene, field);
    roadmap.grow(static_cast<int>(state.range(0)));
    const MilestoneId s = roadmap.attach(scene.task->start).value();
    const MilestoneId g = roadmap.attach(scene.task->goal).value();
    const std::vector<MilestoneId> path = roadmap.shortest_path(s, g);
    const std::size_t mid = path.size() / 2 - 1;
    const MilestoneId a = path[mid];
    const MilestoneId b = path[mid + 1];
    const Vec3 where = 0.5 * (roadmap.milestone(a) + roadmap.milestone(b));
    state.ResumeTiming();
    roadmap.remove_edge(a, b);
    roadmap.block_region(where, 0.1);
    benchmark::DoNotOptimize(roadmap.shortest_path(a, g));
  }
}

BENCHMARK_CAPTURE(grow, narrow_gap_prm, std::string("narrow_gap"), PlannerKind::kPrm)
    ->Arg(500)
    ->Arg(2000)
    ->Arg(5000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(grow, narrow_gap_prm_star, std::string("narrow_gap"), PlannerKind::kPrmStar)
    ->Arg(500)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(grow, narrow_gap_lazy_prm, std::string("narrow_gap"), PlannerKind::kLazyPrm)
    ->Arg(500)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(grow, jumble_prm, std::string("jumble"), PlannerKind::kPrm)
    ->Arg(800)
    ->Arg(5000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(query, narrow_gap, std::string("narrow_gap"))
    ->Arg(500)
    ->Arg(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(query, jumble, std::string("jumble"))
    ->Arg(800)
    ->Arg(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(replan, narrow_gap, std::string("narrow_gap"))
    ->Arg(500)
    ->Arg(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(replan, jumble, std::string("jumble"))
    ->Arg(800)
    ->Arg(5000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace softplan
