// One sweep run's scene and overrides (run_inputs.hpp).

#include "sweep/run_inputs.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "softplan/scene/scene_loader.hpp"

namespace softplan::sweep {

namespace {

// Whether the scene's own text sets simulation.threads (`auto` included). A text that is not YAML
// sets nothing here: the loader reports what is wrong with it.
bool scene_sets_threads(const std::string& scene_text) {
  try {
    const YAML::Node top = YAML::Load(scene_text);
    if (!top.IsMap()) return false;
    const YAML::Node simulation = top["simulation"];
    return simulation.IsMap() && simulation["threads"].IsDefined();
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace

std::string axis_scene_key(const std::string& axis_key) {
  if (axis_key == "backend") return "simulation.backend";
  if (axis_key == "planner") return "planner.type";
  if (axis_key == "sampler") return "planner.sampler";
  if (axis_key == "follower") return "follower.type";
  return axis_key;
}

std::string axis_scene_key(const Axis& axis) {
  return axis.is_override ? axis.key : axis_scene_key(axis.key);
}

RunInputs run_inputs(const PlannedRun& run, const SweepLimits& limits) {
  RunInputs inputs;
  inputs.scene_path = run.scene_path;
  inputs.axis_values = run.axis_values;
  inputs.seed = run.seed;
  inputs.max_wall_seconds = limits.max_wall_seconds;
  return inputs;
}

run::RunOverrides run_overrides(const RunInputs& inputs) {
  run::RunOverrides overrides;
  overrides.seed = inputs.seed;
  overrides.max_wall_seconds = inputs.max_wall_seconds;
  return overrides;
}

std::vector<SceneOverride> run_scene_overrides(const std::string& scene_text,
                                               const RunInputs& inputs) {
  std::vector<SceneOverride> overrides;
  for (const auto& [key, value] : inputs.axis_values)
    overrides.push_back(SceneOverride{axis_scene_key(key), value});
  // A sweep runs `-j N` runs at once: each takes one thread unless its scene or the spec asks for
  // more, so that the runs, not one run's threads, fill the cores (the result is the same).
  const bool spec_sets = std::any_of(overrides.begin(), overrides.end(),
                                     [](const auto& o) { return o.key == kThreadsKey; });
  if (!spec_sets && !scene_sets_threads(scene_text))
    overrides.insert(overrides.begin(), SceneOverride{std::string(kThreadsKey), "1"});
  return overrides;
}

Result<Scene> load_run_scene(const std::string& scene_text, const RunInputs& inputs) {
  const std::vector<SceneOverride> overrides = run_scene_overrides(scene_text, inputs);
  Result<Scene> scene = load_scene_with_overrides(scene_text, inputs.scene_path, overrides);
  if (!scene.ok()) return scene;
  std::vector<Diagnostic> notices = scene.diagnostics();
  Scene applied = run::apply_overrides(std::move(scene).value(), run_overrides(inputs));
  std::vector<Diagnostic> problems = run::check_runnable(applied);
  if (has_errors(problems)) return Result<Scene>::failure(std::move(problems));
  return Result<Scene>(std::move(applied), std::move(notices));
}

std::string run_inputs_json(const PlannedRun& run, const RunInputs& inputs) {
  nlohmann::json axes = nlohmann::json::object();
  for (const auto& [key, value] : inputs.axis_values) axes[axis_scene_key(key)] = value;
  const nlohmann::json j = {
      {"id", run.id},
      {"scene", run.scene},
      {"configuration", run.configuration},
      {"overrides", std::move(axes)},
      {"seed", inputs.seed ? nlohmann::json(*inputs.seed) : nlohmann::json(nullptr)},
      {"max_wall_seconds", inputs.max_wall_seconds ? nlohmann::json(*inputs.max_wall_seconds)
                                                   : nlohmann::json(nullptr)}};
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace softplan::sweep
