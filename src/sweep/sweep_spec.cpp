// The sweep spec loader (sweep_spec.hpp), on the scene layer's strict YAML readers.

#include "sweep/sweep_spec.hpp"

#include <glob.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <limits>
#include <set>
#include <string_view>

#include "scene/scene_enums.hpp"
#include "scene/yaml_reader.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::sweep {
namespace {

using scene_detail::DiagnosticSink;
using scene_detail::MapReader;

constexpr int kSpecFormatVersion = 1;
constexpr std::array<std::string_view, 10> kTopKeys{
    "softplan_sweep", "name",  "scenes",    "backends",  "planners",
    "samplers",       "seeds", "followers", "overrides", "limits"};
constexpr std::array<std::string_view, 2> kLimitKeys{"max_wall_seconds", "kill_after_seconds"};
constexpr std::array<std::string_view, 2> kSeedRangeKeys{"from", "to"};
// A seed range longer than this is surely a typo (kMaxSweepRuns bounds the whole product).
constexpr std::int64_t kMaxSeeds = 100000;

// The node as a list: a sequence, or one scalar standing for a list of one. Reports anything
// else (and an empty list) at `key`.
std::vector<YAML::Node> list_items(const MapReader& map, std::string_view key) {
  const YAML::Node node = map.value(key);
  if (node.IsScalar()) return {node};
  if (!node.IsSequence() || node.size() == 0) {
    map.error(key, "expected a non-empty list, got " + scene_detail::describe_node(node));
    return {};
  }
  return {node.begin(), node.end()};
}

std::string dotted(const std::string& key, std::size_t index) {
  return key + "." + std::to_string(index);
}

// A fixed axis: names from `allowed`, each once.
void read_name_axis(const MapReader& top, std::string_view list_key, std::string axis_key,
                    std::span<const std::string_view> allowed, SweepSpec& spec) {
  if (!top.has(list_key)) return;
  DiagnosticSink& sink = top.sink();
  Axis axis{std::move(axis_key), false, {}};
  const std::vector<YAML::Node> items = list_items(top, list_key);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YAML::Node& item = items[i];
    const std::string key = dotted(std::string(list_key), i);
    if (!item.IsScalar() || item.Scalar().empty()) {
      sink.error(sink.at(item), key, "expected a name, got " + scene_detail::describe_node(item));
      continue;
    }
    const std::string& name = item.Scalar();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string message = "unknown " + axis.key + " `" + name + "`; expected one of:";
      for (const std::string_view a : allowed) message += " " + std::string(a);
      sink.error(sink.at(item), key, message);
      continue;
    }
    const bool repeated = std::any_of(axis.values.begin(), axis.values.end(),
                                      [&](const AxisValue& v) { return v.text == name; });
    if (repeated) {
      sink.error(sink.at(item), key, "`" + name + "` is listed twice");
      continue;
    }
    axis.values.push_back(AxisValue{name, sink.at(item)});
  }
  if (!axis.values.empty()) spec.axes.push_back(std::move(axis));
}

std::vector<std::string_view> backend_names() {
  const std::span<const std::string_view> names = simulator_backend_names();
  return {names.begin(), names.end()};
}

// Matches of one `scenes` entry, sorted; a plain path is its own match when it exists.
std::vector<std::string> expand_scene_entry(const std::filesystem::path& base,
                                            const std::string& entry) {
  const std::filesystem::path pattern = base / entry;
  const bool has_wildcard = entry.find_first_of("*?[") != std::string::npos;
  if (!has_wildcard) {
    std::error_code ec;
    return std::filesystem::exists(pattern, ec) ? std::vector<std::string>{entry}
                                                : std::vector<std::string>{};
  }
  glob_t matches{};
  std::vector<std::string> out;
  if (glob(pattern.c_str(), 0, nullptr, &matches) == 0) {
    const std::string prefix = base.empty() ? std::string() : base.string() + "/";
    for (std::size_t i = 0; i < matches.gl_pathc; ++i) {
      std::string match = matches.gl_pathv[i];
      if (!prefix.empty() && match.rfind(prefix, 0) == 0) match = match.substr(prefix.size());
      out.push_back(std::move(match));
    }
  }
  globfree(&matches);
  std::sort(out.begin(), out.end());
  return out;
}

void read_scenes(const MapReader& top, const std::string& source_name, SweepSpec& spec) {
  if (!top.require("scenes")) return;
  DiagnosticSink& sink = top.sink();
  const std::filesystem::path base = std::filesystem::path(source_name).parent_path();
  std::set<std::string> seen;
  const std::vector<YAML::Node> items = list_items(top, "scenes");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YAML::Node& item = items[i];
    const std::string key = dotted("scenes", i);
    if (!item.IsScalar() || item.Scalar().empty()) {
      sink.error(sink.at(item), key,
                 "expected a scene file or a glob, got " + scene_detail::describe_node(item));
      continue;
    }
    const std::vector<std::string> files = expand_scene_entry(base, item.Scalar());
    if (files.empty()) {
      sink.error(sink.at(item), key,
                 "`" + item.Scalar() + "` matches no file (relative to the spec's folder `" +
                     (base.empty() ? std::string(".") : base.string()) + "`)");
      continue;
    }
    for (const std::string& file : files) {
      const std::string normal = std::filesystem::path(file).lexically_normal().string();
      if (!seen.insert(normal).second) continue;
      spec.scenes.push_back({normal, (base / normal).lexically_normal().string()});
    }
  }
}

// A name that is safe as a folder name (it is the default --out) and as one word in logs.
void read_name(const MapReader& top, SweepSpec& spec) {
  std::string name;
  if (!top.read_string("name", name)) return;
  const bool safe =
      name != "." && name != ".." && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
      });
  if (!safe) {
    top.error("name",
              "expected a name of letters, digits, _ - and . (it names the output "
              "folder), got \"" +
                  name + "\"");
    return;
  }
  spec.name = std::move(name);
}

// `seeds: [1, 2, 7]` or `seeds: {from: 1, to: 5}` (inclusive).
void read_seeds(const MapReader& top, SweepSpec& spec) {
  if (!top.has("seeds")) return;
  DiagnosticSink& sink = top.sink();
  const YAML::Node node = top.value("seeds");
  constexpr std::int64_t kMaxSeed = std::numeric_limits<unsigned>::max();
  if (node.IsMap()) {
    const MapReader range = top.child("seeds", kSeedRangeKeys);
    std::int64_t from = 0;
    std::int64_t to = 0;
    const bool ok = range.require("from") && range.require("to") &&
                    range.read_integer("from", from, 0, kMaxSeed) &&
                    range.read_integer("to", to, 0, kMaxSeed);
    if (!ok) return;
    if (to < from) {
      range.error("to", "the range ends before it starts (from " + std::to_string(from) + ", to " +
                            std::to_string(to) + ")");
      return;
    }
    if (to - from + 1 > kMaxSeeds) {
      range.error("to", "the range holds " + std::to_string(to - from + 1) + " seeds; at most " +
                            std::to_string(kMaxSeeds) + " per sweep");
      return;
    }
    for (std::int64_t s = from; s <= to; ++s) spec.seeds.push_back(static_cast<unsigned>(s));
    return;
  }
  std::set<unsigned> seen;
  const std::vector<YAML::Node> items = list_items(top, "seeds");
  for (std::size_t i = 0; i < items.size(); ++i) {
    std::int64_t seed = 0;
    if (!scene_detail::parse_integer(items[i], seed) || seed < 0 || seed > kMaxSeed) {
      sink.error(sink.at(items[i]), dotted("seeds", i),
                 "expected a seed, a whole number in [0, " + std::to_string(kMaxSeed) + "], got " +
                     scene_detail::describe_node(items[i]));
      continue;
    }
    if (!seen.insert(static_cast<unsigned>(seed)).second) {
      sink.error(sink.at(items[i]), dotted("seeds", i),
                 "seed " + std::to_string(seed) + " is listed twice");
      continue;
    }
    spec.seeds.push_back(static_cast<unsigned>(seed));
  }
}

// `overrides: {KEY: [values]}`: each value kept as YAML text, checked when the scenes load.
void read_overrides(const MapReader& top, SweepSpec& spec) {
  if (!top.has("overrides")) return;
  DiagnosticSink& sink = top.sink();
  const YAML::Node node = top.value("overrides");
  if (!node.IsMap() || node.size() == 0) {
    top.error("overrides", "expected a map of scene keys to lists of values, got " +
                               scene_detail::describe_node(node));
    return;
  }
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;
    const YAML::Node values = it->second;
    if (!key.IsScalar() || key.Scalar().empty()) {
      sink.error(sink.at(key), "overrides",
                 "expected a dotted scene key, got " + scene_detail::describe_node(key));
      continue;
    }
    const std::string path = "overrides." + key.Scalar();
    if (!seen.insert(key.Scalar()).second) {
      sink.error(sink.at(key), path, "the key is given twice");
      continue;
    }
    if (!values.IsSequence() || values.size() == 0) {
      sink.error(sink.at(values.IsNull() ? key : values), path,
                 "expected a non-empty list of values, got " + scene_detail::describe_node(values));
      continue;
    }
    Axis axis{key.Scalar(), true, {}};
    for (std::size_t i = 0; i < values.size(); ++i) {
      YAML::Emitter out;
      out.SetSeqFormat(YAML::Flow);
      out.SetMapFormat(YAML::Flow);
      out << values[i];
      const std::string text = out.c_str();
      // Two equal values would be two runs with one id, racing for one folder.
      const bool repeated = std::any_of(axis.values.begin(), axis.values.end(),
                                        [&](const AxisValue& v) { return v.text == text; });
      if (repeated) {
        sink.error(sink.at(values[i]), path + "." + std::to_string(i),
                   "the value " + text + " is listed twice");
        continue;
      }
      axis.values.push_back(AxisValue{text, sink.at(values[i])});
    }
    spec.axes.push_back(std::move(axis));
  }
}

void read_limits(const MapReader& top, SweepSpec& spec) {
  const MapReader limits = top.child("limits", kLimitKeys);
  double value = 0.0;
  if (limits.read_number("max_wall_seconds", value, scene_detail::NumberRule::positive()))
    spec.limits.max_wall_seconds = value;
  if (limits.read_number("kill_after_seconds", value, scene_detail::NumberRule::positive()))
    spec.limits.kill_after_seconds = value;
}

void read_version(const MapReader& top) {
  if (!top.has("softplan_sweep")) {
    top.error("softplan_sweep", "missing `softplan_sweep: 1` (the spec format version)");
    return;
  }
  std::int64_t version = 0;
  if (!top.read_integer("softplan_sweep", version, 0, 1000000)) return;
  if (version != kSpecFormatVersion)
    top.error("softplan_sweep", "unsupported sweep format version " + std::to_string(version) +
                                    " (this softplan reads version 1)");
}

// An override of a key another part of the spec already sets would run one thing under the
// label of another (planners: [prm] with planner.type: [rrt_connect] runs RRT-Connect as "prm").
void check_conflicts(const MapReader& top, const SweepSpec& spec) {
  struct Owner {
    const char* key;
    const char* owner;
    bool present;
  };
  const auto has_axis = [&](const char* name) {
    return std::any_of(spec.axes.begin(), spec.axes.end(),
                       [&](const Axis& a) { return !a.is_override && a.key == name; });
  };
  const std::array<Owner, 7> owners{{
      {"simulation.backend", "backends", has_axis("backend")},
      {"planner.type", "planners", has_axis("planner")},
      {"planner.sampler", "samplers", has_axis("sampler")},
      {"follower.type", "followers", has_axis("follower")},
      {"planner.seed", "seeds", !spec.seeds.empty()},
      {"simulation.seed", "seeds", !spec.seeds.empty()},
      {"simulation.max_wall_seconds", "limits.max_wall_seconds",
       spec.limits.max_wall_seconds.has_value()},
  }};
  for (const Axis& axis : spec.axes) {
    if (!axis.is_override) continue;
    for (const Owner& o : owners) {
      if (o.present && axis.key == o.key)
        top.sink().error(
            axis.values.front().where, "overrides." + axis.key,
            "`" + axis.key + "` is already set by `" + o.owner + "`; give its values there");
    }
  }
  const SweepLimits& l = spec.limits;
  if (l.kill_after_seconds && l.max_wall_seconds && *l.kill_after_seconds <= *l.max_wall_seconds)
    top.error("limits",
              "kill_after_seconds must exceed max_wall_seconds (a run ends by itself "
              "at max_wall_seconds; the kill is for one that does not)");
}

void check_size(const MapReader& top, const SweepSpec& spec) {
  if (spec.scenes.empty()) return;
  const std::uint64_t runs = run_count(spec);
  if (runs > kMaxSweepRuns)
    top.error("", "the spec expands to more than " + std::to_string(kMaxSweepRuns) +
                      " runs, the most one sweep may have");
}

// The whole file, `top` its root map (the two keys that are only in a scene, softplan and
// world, get a specific message).
void parse_spec(const YAML::Node& root, DiagnosticSink& sink, SweepSpec& spec) {
  if (root.IsMap() && root["softplan"] && !root["softplan_sweep"]) {
    sink.error(sink.at(root), "",
               "this is a scene file, not a sweep spec (a spec starts with `softplan_sweep: 1` "
               "and names scenes under `scenes:`; docs/sweeps.md)");
    return;
  }
  constexpr std::array<std::string_view, 8> kSceneKeys{
      "softplan", "world", "obstacles", "body", "task", "simulation", "planner", "follower"};
  const MapReader top(sink, root, "", kTopKeys, kSceneKeys,
                      "belongs in a scene file, not a sweep spec (sweep a scene key with "
                      "`overrides: {KEY: [values]}`)");
  if (!top.is_map()) return;
  read_version(top);
  read_name(top, spec);
  read_scenes(top, spec.path, spec);
  read_name_axis(top, "backends", "backend", backend_names(), spec);
  read_name_axis(top, "planners", "planner", kPlannerKinds.names(), spec);
  read_name_axis(top, "samplers", "sampler", kSamplerKinds.names(), spec);
  read_name_axis(top, "followers", "follower", kFollowerKinds.names(), spec);
  read_seeds(top, spec);
  read_overrides(top, spec);
  read_limits(top, spec);
  check_conflicts(top, spec);
  check_size(top, spec);
}

}  // namespace

double SweepLimits::kill_deadline() const {
  if (kill_after_seconds) return *kill_after_seconds;
  return max_wall_seconds ? 2.0 * *max_wall_seconds + 60.0 : 0.0;
}

std::uint64_t run_count(const SweepSpec& spec) {
  // Saturating at kMaxSweepRuns + 1: 64 axes of two values must not wrap to 0 and pass the check.
  constexpr std::uint64_t kCap = kMaxSweepRuns + 1;
  std::uint64_t runs = std::min<std::uint64_t>(spec.scenes.size(), kCap);
  auto times = [&](std::uint64_t factor) {
    runs = factor != 0 && runs > kCap / factor ? kCap : std::min(kCap, runs * factor);
  };
  for (const Axis& axis : spec.axes) times(axis.values.size());
  times(std::max<std::uint64_t>(1, spec.seeds.size()));
  return runs;
}

Result<SweepSpec> load_sweep_spec_from_string(const std::string& yaml_text,
                                              const std::string& source_name) {
  std::vector<Diagnostic> diagnostics;
  DiagnosticSink sink(source_name, diagnostics);
  SweepSpec spec;
  spec.path = source_name;
  // The default name is the file's stem, made safe the way an explicit name must be.
  spec.name = std::filesystem::path(source_name).stem().string();
  for (char& c : spec.name)
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_' && c != '-' && c != '.')
      c = '_';
  if (spec.name.empty() || spec.name == "." || spec.name == "..") spec.name = "sweep";
  // Never YAML::LoadAll: it can loop forever on malformed input (load_one_document).
  Result<YAML::Node> document = scene_detail::load_one_document(yaml_text, source_name);
  if (!document.ok()) return Result<SweepSpec>::failure(document.diagnostics());
  try {
    if (document->IsNull()) {
      sink.error(SourceLocation{source_name, 0, 0}, "",
                 "the spec is empty; a sweep spec starts with `softplan_sweep: 1`");
    } else {
      parse_spec(document.value(), sink, spec);
    }
  } catch (const YAML::Exception& e) {
    sink.error(sink.at(e.mark), "", "YAML syntax error: " + e.msg);
  }
  scene_detail::sort_in_file_order(diagnostics);
  if (has_errors(diagnostics)) return Result<SweepSpec>::failure(std::move(diagnostics));
  return Result<SweepSpec>(std::move(spec), std::move(diagnostics));
}

Result<SweepSpec> load_sweep_spec(const std::string& path) {
  // The same file checks as a scene's (no FIFO, device, folder or oversize file).
  Result<std::string> text = read_scene_file(path);
  if (!text.ok()) {
    std::vector<Diagnostic> diagnostics = text.diagnostics();
    for (Diagnostic& d : diagnostics) {
      const std::string scene_word = "scene file";
      if (const std::size_t at = d.message.find(scene_word); at != std::string::npos)
        d.message.replace(at, scene_word.size(), "sweep spec");
    }
    return Result<SweepSpec>::failure(std::move(diagnostics));
  }
  return load_sweep_spec_from_string(text.value(), path);
}

}  // namespace softplan::sweep
