#pragma once
// The point-robot side of narrow-passage planning, measured without the simulator: for a scene,
// a planner and a sampler, over a range of seeds, the first query of a planning run (the
// initial roadmap, start and goal attached, the direct start-goal segment tried, then growth in
// rounds to planner.max_milestones). `softplan bench` reports one row per shipped scene with the
// scene's own settings, and `softplan bench --planning-matrix` the sampler x planner x scene
// table of docs/planning.md.

#include <string>
#include <vector>

#include "softplan/scene/scene.hpp"

namespace softplan::bench {

struct PlanningCell {
  std::string scene;  // scene name
  PlannerKind planner = PlannerKind::kPrm;
  SamplerKind sampler = SamplerKind::kUniform;
  int seeds = 0;
  int connected = 0;               // seeds whose first query found a path
  double median_seconds = 0.0;     // s of wall time, over all seeds
  double max_seconds = 0.0;        // s
  double median_milestones = 0.0;  // roadmap size when the query ended
};

// One cell: seeds 1..seeds of `scene` with the planner and sampler replaced.
PlanningCell plan_cell(const Scene& scene, PlannerKind planner, SamplerKind sampler, int seeds);

// `softplan bench --planning-matrix`: the sampler x planner table of docs/planning.md ("Narrow
// passages, measured") for each scene, on stdout. Returns the exit code (bad input when a scene
// does not load or has no task).
int print_planning_matrix(const std::vector<std::string>& scenes, int seeds);

}  // namespace softplan::bench
