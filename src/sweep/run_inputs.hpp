#pragma once
// What one run of a sweep is: a scene file and the values the sweep sets in it. Every axis is a
// scene key set as an override (scene_loader.hpp), so that a sweep's run is exactly the run
// `softplan run` makes of a scene file with those keys edited:
//   backend -> simulation.backend, planner -> planner.type, sampler -> planner.sampler,
//   follower -> follower.type, any other axis -> its own dotted key;
// and the seed as `softplan run --seed` sets it (planner.seed and simulation.seed).

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_spec.hpp"

namespace softplan::sweep {

struct RunInputs {
  std::string scene_path;                                        // opens from the working folder
  std::vector<std::pair<std::string, std::string>> axis_values;  // (axis key, YAML text)
  std::optional<unsigned> seed;
  std::optional<double> max_wall_seconds;
};

// The scene key an axis sets ("simulation.backend" for "backend"; an override's own key).
[[nodiscard]] std::string axis_scene_key(const Axis& axis);
[[nodiscard]] std::string axis_scene_key(const std::string& axis_key);

// The key a sweep sets to 1 in every run whose scene and spec leave it unset (run_scene_overrides).
inline constexpr std::string_view kThreadsKey = "simulation.threads";

// The overrides a run's scene loads with: the axis values, and `simulation.threads: 1` first
// when neither `scene_text` nor an axis sets simulation.threads.
[[nodiscard]] std::vector<SceneOverride> run_scene_overrides(const std::string& scene_text,
                                                             const RunInputs& inputs);

// The inputs of a planned run.
[[nodiscard]] RunInputs run_inputs(const PlannedRun& run, const SweepLimits& limits);

// The scene of `scene_text` (the bytes of inputs.scene_path) with the axis values set, checked as
// `softplan run` checks a scene before it starts (check_runnable); errors about a value are
// located at "<override KEY>".
Result<Scene> load_run_scene(const std::string& scene_text, const RunInputs& inputs);

// The seed and wall-clock limit, as RunContext::create takes them.
[[nodiscard]] run::RunOverrides run_overrides(const RunInputs& inputs);

// inputs.json in a run's folder: what produced it, readable by a person.
[[nodiscard]] std::string run_inputs_json(const PlannedRun& run, const RunInputs& inputs);

}  // namespace softplan::sweep
