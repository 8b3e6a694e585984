#pragma once
// A sweep spec expanded into its runs, in a fixed order (scene, then each axis in spec order,
// seeds innermost), each with the id that names its folder: a hash of everything that decides
// its result (the scene file's path relative to the spec and its bytes, every axis value, the
// seed, the limits). The same spec over the same scene files always gives the same plan; the plan
// is what `sweep.json` records and what `softplan sweep collect` reads back.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "softplan/base/result.hpp"
#include "sweep/sweep_spec.hpp"

namespace softplan::sweep {

struct PlannedRun {
  std::size_t index = 0;      // position in the plan
  std::string id;             // 16 hex digits; the folder is runs/<id>
  std::string scene;          // the scene file as the spec names it (relative to the spec)
  std::string scene_path;     // the scene file as it opens from the working folder
  std::string scene_hash;     // content_hash of the scene file's bytes when it was planned
  std::string scene_name;     // the scene's `name` (default: its file stem): the OMPL experiment
  std::string configuration;  // the axis values but scene and seed: "prm", "bullet / gaussian"
  // Each axis of the spec with this run's value (key, value text), in spec order.
  std::vector<std::pair<std::string, std::string>> axis_values;
  std::optional<unsigned> seed;  // absent: the scene's planner.seed
};

struct SweepPlan {
  std::string name;
  std::string spec_path;
  std::string spec_hash;  // hash of the expanded plan: array tasks check they run this plan
  std::vector<std::string> axis_keys;  // the spec's axes, in order (the CSV's input columns)
  bool has_seeds = false;
  SweepLimits limits;
  std::vector<PlannedRun> runs;
};

// Expands `spec`. Each scene is loaded once per configuration (seeds do not change whether a
// scene loads) with that configuration's values, so that a value no scene accepts is reported
// before anything runs, located at the spec and at the scene key it was given for.
Result<SweepPlan> plan_sweep(const SweepSpec& spec);

// 64-bit FNV-1a of `bytes` as 16 lower-case hex digits: stable across machines and builds.
[[nodiscard]] std::string content_hash(const std::string& bytes);

// The runs of array task `task` when the plan is cut into chunks of `chunk` runs (the last chunk
// may be shorter); empty past the end.
[[nodiscard]] std::vector<const PlannedRun*> chunk_runs(const SweepPlan& plan, std::size_t task,
                                                        std::size_t chunk);
[[nodiscard]] std::size_t chunk_count(const SweepPlan& plan, std::size_t chunk);

// sweep.json: the plan as JSON, and back (a missing, torn or foreign file is a located error).
[[nodiscard]] std::string plan_json(const SweepPlan& plan);
Result<SweepPlan> read_plan_json(const std::string& path);

}  // namespace softplan::sweep
