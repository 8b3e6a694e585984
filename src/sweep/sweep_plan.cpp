// Expanding a sweep spec into its runs (sweep_plan.hpp), and the run inputs they carry.

#include "sweep/sweep_plan.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "softplan/base/result.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "sweep/json_file.hpp"
#include "sweep/run_inputs.hpp"

namespace softplan::sweep {
namespace {

using nlohmann::json;

constexpr const char* kPlanFormat = "softplan-sweep-plan";
constexpr int kPlanVersion = 1;

// One point of the cross product of the axes (seeds aside): an index into each axis's values.
using Configuration = std::vector<std::size_t>;

// Every configuration, the first axis slowest (an odometer over the axes' values).
std::vector<Configuration> configurations(const std::vector<Axis>& axes) {
  std::vector<Configuration> out;
  Configuration c(axes.size(), 0);
  for (;;) {
    out.push_back(c);
    std::size_t a = axes.size();
    while (a > 0 && ++c[a - 1] == axes[a - 1].values.size()) c[--a] = 0;
    if (a == 0) return out;
  }
}

std::string configuration_label(const std::vector<Axis>& axes, const Configuration& c) {
  std::string label;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    if (!label.empty()) label += " / ";
    const std::string& value = axes[a].values[c[a]].text;
    label += axes[a].is_override ? axes[a].key + "=" + value : value;
  }
  return label.empty() ? "default" : label;
}

// A problem with a scene under one configuration: an error about an overridden key is moved to
// the value in the spec that set it; any other keeps its place in the scene file.
Diagnostic relocate(Diagnostic d, const std::vector<Axis>& axes, const Configuration& c,
                    const std::string& scene, const std::string& label) {
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const AxisValue& value = axes[a].values[c[a]];
    const std::string scene_key = axis_scene_key(axes[a]);
    if (d.where.file == "<override " + scene_key + ">" || d.key == scene_key) {
      d.where = value.where;
      d.message = "scene " + scene + " with " + axes[a].key + " = " + value.text + ": " + d.message;
      return d;
    }
  }
  d.message += " (scene " + scene + ", configuration " + label + ")";
  return d;
}

// The run inputs of one configuration, without a seed.
RunInputs inputs_for(const SweepSpec& spec, const SweepSpec::SceneFile& scene,
                     const Configuration& c) {
  RunInputs inputs;
  inputs.scene_path = scene.path;
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    inputs.axis_values.emplace_back(spec.axes[a].key, spec.axes[a].values[c[a]].text);
  inputs.max_wall_seconds = spec.limits.max_wall_seconds;
  return inputs;
}

// Loads the scene as one configuration's runs will, reporting into `problems`; the scene's name
// when it loads.
std::optional<std::string> check_configuration(const SweepSpec& spec,
                                               const SweepSpec::SceneFile& scene,
                                               const std::string& text, const Configuration& c,
                                               std::vector<Diagnostic>& problems) {
  const std::string label = configuration_label(spec.axes, c);
  Result<Scene> loaded = load_run_scene(text, inputs_for(spec, scene, c));
  if (!loaded.ok()) {
    for (const Diagnostic& d : loaded.diagnostics()) {
      if (d.severity == Severity::kError)
        problems.push_back(relocate(d, spec.axes, c, scene.relative, label));
    }
    return std::nullopt;
  }
  return loaded->name;
}

std::string run_id(const SweepSpec& spec, const SweepSpec::SceneFile& scene,
                   const std::string& scene_bytes, const Configuration& c,
                   std::optional<unsigned> seed) {
  std::ostringstream key;
  key << "softplan-sweep-run 1\nscene " << scene.relative << "\nscene-bytes "
      << content_hash(scene_bytes) << "\n";
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    key << (spec.axes[a].is_override ? "override " : "axis ") << spec.axes[a].key << "="
        << spec.axes[a].values[c[a]].text << "\n";
  key << "seed " << (seed ? std::to_string(*seed) : "scene") << "\n";
  if (spec.limits.max_wall_seconds) {
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", *spec.limits.max_wall_seconds);
    key << "max-wall " << text << "\n";
  }
  return content_hash(key.str());
}

// The scene's bytes, or its load errors (reported once, not once per configuration).
std::optional<std::string> read_scene(const SweepSpec::SceneFile& scene,
                                      std::vector<Diagnostic>& problems) {
  Result<std::string> text = read_scene_file(scene.path);
  if (!text.ok()) {
    problems.insert(problems.end(), text.diagnostics().begin(), text.diagnostics().end());
    return std::nullopt;
  }
  Result<Scene> plain = load_scene_from_string(text.value(), scene.path);
  if (!plain.ok()) {
    for (const Diagnostic& d : plain.diagnostics())
      if (d.severity == Severity::kError) problems.push_back(d);
    return std::nullopt;
  }
  return std::move(text).value();
}

void add_scene_runs(const SweepSpec& spec, const SweepSpec::SceneFile& scene,
                    const std::vector<Configuration>& configs, SweepPlan& plan,
                    std::vector<Diagnostic>& problems) {
  const std::optional<std::string> bytes = read_scene(scene, problems);
  if (!bytes) return;
  for (const Configuration& c : configs) {
    const std::optional<std::string> name = check_configuration(spec, scene, *bytes, c, problems);
    if (!name) continue;
    std::vector<std::optional<unsigned>> seeds(spec.seeds.begin(), spec.seeds.end());
    if (seeds.empty()) seeds.emplace_back(std::nullopt);
    for (const std::optional<unsigned> seed : seeds) {
      PlannedRun run;
      run.index = plan.runs.size();
      run.id = run_id(spec, scene, *bytes, c, seed);
      run.scene = scene.relative;
      run.scene_path = scene.path;
      run.scene_hash = content_hash(*bytes);
      run.scene_name = *name;
      run.configuration = configuration_label(spec.axes, c);
      run.axis_values = inputs_for(spec, scene, c).axis_values;
      run.seed = seed;
      plan.runs.push_back(std::move(run));
    }
  }
}

bool is_run_id(const std::string& id) {
  return id.size() == 16 && std::all_of(id.begin(), id.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

std::string plan_hash(const SweepPlan& plan) {
  std::string ids = plan.name + "\n";
  for (const PlannedRun& run : plan.runs) ids += run.id + "\n";
  return content_hash(ids);
}

json run_json(const PlannedRun& run) {
  json axes = json::array();
  for (const auto& [key, value] : run.axis_values) {
    json pair = json::array();
    pair.push_back(key);
    pair.push_back(value);
    axes.push_back(std::move(pair));
  }
  json j;
  j["index"] = run.index;
  j["id"] = run.id;
  j["scene"] = run.scene;
  j["scene_path"] = run.scene_path;
  j["scene_hash"] = run.scene_hash;
  j["scene_name"] = run.scene_name;
  j["configuration"] = run.configuration;
  j["axes"] = std::move(axes);
  j["seed"] = nullptr;
  if (run.seed) j["seed"] = *run.seed;
  return j;
}

PlannedRun run_from_json(const json& j) {
  PlannedRun run;
  run.index = j.at("index").get<std::size_t>();
  run.id = j.at("id").get<std::string>();
  run.scene = j.at("scene").get<std::string>();
  run.scene_path = j.at("scene_path").get<std::string>();
  run.scene_hash = j.at("scene_hash").get<std::string>();
  run.scene_name = j.at("scene_name").get<std::string>();
  run.configuration = j.at("configuration").get<std::string>();
  for (const json& pair : j.at("axes"))
    run.axis_values.emplace_back(pair.at(0).get<std::string>(), pair.at(1).get<std::string>());
  if (!j.at("seed").is_null()) run.seed = j.at("seed").get<unsigned>();
  return run;
}

}  // namespace

std::string content_hash(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ULL;  // FNV-1a 64 offset basis
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;  // FNV 64 prime
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

Result<SweepPlan> plan_sweep(const SweepSpec& spec) {
  SweepPlan plan;
  plan.name = spec.name;
  plan.spec_path = spec.path;
  plan.has_seeds = !spec.seeds.empty();
  plan.limits = spec.limits;
  for (const Axis& axis : spec.axes) plan.axis_keys.push_back(axis.key);
  const std::vector<Configuration> configs = configurations(spec.axes);
  std::vector<Diagnostic> problems;
  for (const SweepSpec::SceneFile& scene : spec.scenes)
    add_scene_runs(spec, scene, configs, plan, problems);
  if (!problems.empty()) return Result<SweepPlan>::failure(std::move(problems));
  // Distinct inputs hash to distinct ids (the spec refuses repeated values); two runs with one id
  // would share a folder, so a collision is refused, never run.
  std::set<std::string> ids;
  for (const PlannedRun& run : plan.runs) {
    if (!ids.insert(run.id).second)
      return make_error(SourceLocation{spec.path, 0, 0}, "",
                        "two runs of the sweep have the same id " + run.id + " (" + run.scene +
                            ", " + run.configuration + "); make their inputs differ");
  }
  plan.spec_hash = plan_hash(plan);
  return plan;
}

std::size_t chunk_count(const SweepPlan& plan, std::size_t chunk) {
  if (chunk == 0) return 0;
  return (plan.runs.size() + chunk - 1) / chunk;
}

std::vector<const PlannedRun*> chunk_runs(const SweepPlan& plan, std::size_t task,
                                          std::size_t chunk) {
  std::vector<const PlannedRun*> out;
  if (chunk == 0) return out;
  for (std::size_t i = task * chunk; i < plan.runs.size() && i < (task + 1) * chunk; ++i)
    out.push_back(&plan.runs[i]);
  return out;
}

std::string plan_json(const SweepPlan& plan) {
  json j;
  j["format"] = kPlanFormat;
  j["version"] = kPlanVersion;
  j["name"] = plan.name;
  j["spec"] = plan.spec_path;
  j["spec_hash"] = plan.spec_hash;
  j["axes"] = plan.axis_keys;
  j["has_seeds"] = plan.has_seeds;
  json limits = json::object();
  if (plan.limits.max_wall_seconds) limits["max_wall_seconds"] = *plan.limits.max_wall_seconds;
  if (plan.limits.kill_after_seconds)
    limits["kill_after_seconds"] = *plan.limits.kill_after_seconds;
  j["limits"] = std::move(limits);
  json runs = json::array();
  for (const PlannedRun& run : plan.runs) runs.push_back(run_json(run));
  j["runs"] = std::move(runs);
  return j.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

Result<SweepPlan> read_plan_json(const std::string& path) {
  const SourceLocation where{path, 0, 0};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return make_error(where, "",
                      "cannot open the sweep's plan (is this the --out folder of a sweep?)");
  const json j = detail::read_json_file(path);
  const auto format = j.is_object() ? j.find("format") : j.end();
  if (!j.is_object() || format == j.end() || *format != kPlanFormat)
    return make_error(where, "", "not a softplan sweep plan (torn or foreign file)");
  try {
    if (j.at("version").get<int>() != kPlanVersion)
      return make_error(where, "version", "unsupported sweep plan version");
    SweepPlan plan;
    plan.name = j.at("name").get<std::string>();
    plan.spec_path = j.at("spec").get<std::string>();
    plan.spec_hash = j.at("spec_hash").get<std::string>();
    for (const json& axis : j.at("axes")) plan.axis_keys.push_back(axis.get<std::string>());
    plan.has_seeds = j.at("has_seeds").get<bool>();
    const json& limits = j.at("limits");
    if (limits.contains("max_wall_seconds"))
      plan.limits.max_wall_seconds = limits.at("max_wall_seconds").get<double>();
    if (limits.contains("kill_after_seconds"))
      plan.limits.kill_after_seconds = limits.at("kill_after_seconds").get<double>();
    for (const json& run : j.at("runs")) {
      plan.runs.push_back(run_from_json(run));
      // A hand-edited plan must not name folders outside runs/ or misalign the CSV's columns.
      const PlannedRun& added = plan.runs.back();
      if (!is_run_id(added.id) || added.axis_values.size() != plan.axis_keys.size() ||
          added.index + 1 != plan.runs.size())
        return make_error(where, "runs." + std::to_string(plan.runs.size() - 1),
                          "malformed sweep plan: a run's id, index or axes do not fit the plan");
    }
    return plan;
  } catch (const json::exception& e) {
    return make_error(where, "", std::string("malformed sweep plan: ") + e.what());
  }
}

}  // namespace softplan::sweep
