#include "harness/bench_narrow.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "harness/data_directory.hpp"
#include "plan/roadmap.hpp"
#include "scene/obstacle_field.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::bench {
namespace {

constexpr double kMedianTarget = 0.5;  // s
constexpr double kP95Target = 2.0;     // s

// One way of planning the first query: a planner map on top of the defaults.
struct Candidate {
  const char* name;
  void (*apply)(PlannerSettings&);
};

const Candidate kDefault{"default", [](PlannerSettings&) {}};
const Candidate kCandidates[] = {
    {"prm, no tree seed (old default)", [](PlannerSettings& p) { p.tree_seed = false; }},
    {"prm gaussian, no tree seed",
     [](PlannerSettings& p) {
       p.tree_seed = false;
       p.sampler = SamplerKind::kGaussian;
     }},
    {"lazy_prm, no tree seed",
     [](PlannerSettings& p) {
       p.tree_seed = false;
       p.kind = PlannerKind::kLazyPrm;
     }},
    {"lazy_prm + tree seed", [](PlannerSettings& p) { p.kind = PlannerKind::kLazyPrm; }},
    {"rrt_connect", [](PlannerSettings& p) { p.kind = PlannerKind::kRrtConnect; }},
};

struct Timing {
  double median = 0.0;       // s of CPU; infinite when half the seeds or more never connected
  double p95 = 0.0;          // s of CPU, nearest rank; infinite when a top-5% seed never connected
  double wall_median = 0.0;  // s of wall time, the same seeds
  double wall_p95 = 0.0;
  int connected = 0;
  int seeds = 0;
};

// s of CPU time of this thread: on a shared machine the planner's own cost, which is its wall
// time on an idle core (planning is single-threaded).
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Seconds {
  double cpu = 0.0;   // infinite when the query never connects
  double wall = 0.0;  // likewise
};

// The first query of a run for one seed.
Seconds first_query_seconds(const Scene& scene, const ObstacleField& field) {
  const double c0 = thread_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  Roadmap roadmap = make_scene_roadmap(scene, field);
  roadmap.grow(scene.planner.initial_milestones);
  roadmap.reseed(scene.planner.seed);
  const Result<MilestoneId> from = roadmap.attach(scene.task->start);
  const Result<MilestoneId> to = roadmap.attach(scene.task->goal);
  constexpr double kMiss = std::numeric_limits<double>::infinity();
  if (!from || !to) return {kMiss, kMiss};
  roadmap.connect(from.value(), to.value());
  const PathQuery q = find_path(roadmap, from.value(), to.value(), scene.planner.max_milestones,
                                scene.planner.growth_step);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = thread_cpu_seconds() - c0;
  if (q.path.empty()) return {kMiss, kMiss};
  return {cpu, wall};
}

// Median and nearest-rank 95th percentile of `s` (sorted here).
std::pair<double, double> median_p95(std::vector<double> s) {
  std::sort(s.begin(), s.end());
  const std::size_t n = s.size();
  const double median = n % 2 == 1 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  return {median, s[std::max<std::size_t>(rank, 1) - 1]};
}

Timing time_candidate(const Scene& base, const Candidate& c, int seeds) {
  const ObstacleField field(base.obstacles);
  std::vector<double> cpu;
  std::vector<double> wall;
  Timing t;
  t.seeds = seeds;
  for (int seed = 1; seed <= seeds; ++seed) {
    Scene scene = base;
    PlannerSettings p;  // the defaults, but for the scene's clearance
    p.clearance = base.planner.clearance;
    c.apply(p);
    p.seed = static_cast<unsigned>(seed);
    scene.planner = p;
    const Seconds one = first_query_seconds(scene, field);
    cpu.push_back(one.cpu);
    wall.push_back(one.wall);
    t.connected += std::isfinite(one.cpu) ? 1 : 0;
  }
  std::tie(t.median, t.p95) = median_p95(cpu);
  std::tie(t.wall_median, t.wall_p95) = median_p95(wall);
  return t;
}

void add_rows(const std::string& scene, const Candidate& c, const Timing& t, bool targeted,
              const std::function<void(BenchRow)>& add) {
  const auto shown = [](double s) { return std::isfinite(s) ? s : -1.0; };  // -1: a miss
  const auto wall = [&](double s) {
    char text[64];
    std::snprintf(text, sizeof text, "wall %.3f s", shown(s));
    return std::string(text);
  };
  const std::string seeds = std::to_string(t.connected) + "/" + std::to_string(t.seeds) +
                            " seeds connected" + (t.seeds < 20 ? " (quick: fewer seeds)" : "");
  BenchRow median{"narrow",        "-",     scene + " " + c.name + " median",  t.seeds + 0.0,
                  shown(t.median), "s cpu", seeds + ", " + wall(t.wall_median)};
  BenchRow p95{"narrow",     "-",     scene + " " + c.name + " p95",    t.seeds + 0.0,
               shown(t.p95), "s cpu", wall(t.wall_p95) + "; -1: a miss"};
  if (targeted) {
    median =
        with_target(std::move(median), "≤ 0.5 s median over 20 seeds", t.median <= kMedianTarget);
    p95 = with_target(std::move(p95), "≤ 2 s p95 over 20 seeds", t.p95 <= kP95Target);
  }
  add(std::move(median));
  add(std::move(p95));
}

}  // namespace

void bench_narrow(bool quick, const std::function<void(BenchRow)>& add) {
  std::printf("narrow: the default planner on the traps (first query, planner defaults)\n");
  const int seeds = quick ? 5 : 20;
  for (const char* name : {"bug_trap", "long_tunnel_trap"}) {
    Result<Scene> scene = load_scene(data_directory() + "/scenes/" + name + ".yaml");
    if (!scene || !scene->task) {
      add({"narrow", "-", name, 0, 0, "", "does not load"});
      continue;
    }
    add_rows(name, kDefault, time_candidate(scene.value(), kDefault, seeds), true, add);
    if (quick) continue;
    for (const Candidate& c : kCandidates)
      add_rows(name, c, time_candidate(scene.value(), c, seeds), false, add);
  }
}

}  // namespace softplan::bench
