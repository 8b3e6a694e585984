#pragma once
// A sweep spec (docs/sweeps.md): the scenes and the axes whose cross product `softplan sweep`
// runs. Read as strictly as a scene: every error at once, each with file, line, column and key,
// unknown keys with the nearest known one.
//
//   name: example                      # optional; default: the spec file's stem (letters,
//                                      # digits, _ - .: it names the default output folder)
//   scenes: [../detour.yaml, "../plate_hole*.yaml"]   # files or globs, relative to the spec
//   backends: [native, bullet]         # each axis optional; absent: the scene's own value
//   planners: [prm, rrt_connect]
//   samplers: [uniform, gaussian]
//   followers: [hybrid]
//   seeds: {from: 1, to: 5}            # or a list of seeds
//   overrides:                         # any scene key, each with its list of values
//     body.stiffness: [100, 500, 1000]
//   limits:
//     max_wall_seconds: 120            # per run: the run ends early with a complete report
//     kill_after_seconds: 300          # per run: a process still alive then is killed

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "softplan/base/diagnostic.hpp"
#include "softplan/base/result.hpp"

namespace softplan::sweep {

// One value of one axis, with the place in the spec it came from (for errors found later, when a
// scene is loaded with it).
struct AxisValue {
  std::string text;  // a name ("prm"), or an override's value as YAML text ("500", "[1, 0, 0]")
  SourceLocation where;
};

// One axis of the cross product: a fixed axis ("backend", "planner", "sampler", "follower") or a
// scene override (its dotted key, "body.stiffness").
struct Axis {
  std::string key;
  bool is_override = false;
  std::vector<AxisValue> values;  // at least one
};

struct SweepLimits {
  std::optional<double> max_wall_seconds;    // s; absent: each scene's simulation.max_wall_seconds
  std::optional<double> kill_after_seconds;  // s; absent: 2 * max_wall_seconds + 60, or never
  // The kill deadline in effect (s; 0: never).
  [[nodiscard]] double kill_deadline() const;
};

struct SweepSpec {
  std::string name;
  std::string path;  // the spec file as given
  // The scene files, in spec order, each once (globs expanded and sorted); as the spec names them
  // relative to its folder ("../detour.yaml"), and as a path that opens from here.
  struct SceneFile {
    std::string relative;
    std::string path;
  };
  std::vector<SceneFile> scenes;
  std::vector<Axis> axes;       // backend, planner, sampler, follower, then overrides in spec order
  std::vector<unsigned> seeds;  // empty: each scene's planner.seed
  SweepLimits limits;
};

Result<SweepSpec> load_sweep_spec(const std::string& path);
// Same, from text in memory; `source_name` names it in messages and is the folder scene paths
// are relative to.
Result<SweepSpec> load_sweep_spec_from_string(const std::string& yaml_text,
                                              const std::string& source_name);

// The number of runs the spec expands to: scenes x each axis's values x seeds.
[[nodiscard]] std::uint64_t run_count(const SweepSpec& spec);

// More runs than this in one spec is refused (a typo in a seed range must not fill a disk).
inline constexpr std::uint64_t kMaxSweepRuns = 1000000;

}  // namespace softplan::sweep
