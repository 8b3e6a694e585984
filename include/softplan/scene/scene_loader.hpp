#pragma once
/// @file
/// Strict scene loading: every error is reported with file, line, column and key, and all of them
/// at once (a file with three mistakes gets three messages). Unknown keys suggest the nearest known
/// one. OBJ paths are resolved relative to the scene file.

#include <span>
#include <string>

#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
namespace softplan {

template <class E>
class EnumTable;

/// What a caller may change about how a file is read.
struct LoadOptions {
  /// The planner.type names the loader accepts (and lists in its error); null: the built-in ones.
  /// A caller with planners of its own passes its registry's names (it must outlive the call).
  const EnumTable<PlannerKind>* planners = nullptr;
};

/// Loads and validates the scene file at `path` (YAML, `softplan: 1`; docs/scene-format.md): the
/// Scene with SI values and every default filled in, mesh files read and repaired, plus its
/// notices. Errors (all of them, sorted by line): an unreadable or non-regular file, YAML syntax,
/// unknown or duplicate keys, wrong types, values out of range, invalid meshes, a start or goal
/// outside world.bounds or inside an obstacle (the CLI exits 2, kBadInput).
Result<Scene> load_scene(const std::string& path, const LoadOptions& options = {});

/// Same, from text already in memory; `source_name` is used in messages and to resolve OBJ paths.
Result<Scene> load_scene_from_string(const std::string& yaml_text, const std::string& source_name,
                                     const LoadOptions& options = {});

/// The text of a scene file (the checks of load_scene: a regular, readable file).
Result<std::string> read_scene_file(const std::string& path);

/// One key of a scene set from outside the file (Python's Scene.override, sweeps): a dotted path
/// ("body.stiffness", "obstacles.1.friction", "task.goal") and its value as YAML text ("500",
/// "[1.2, 0, 0]", "prm").
struct SceneOverride {
  std::string key;         ///< dotted path ("body.stiffness", "obstacles.1.friction")
  std::string yaml_value;  ///< the new value as YAML text ("500", "[1.2, 0, 0]", "prm")
};

/// The scene of `yaml_text` with each override applied (replacing the key, or adding it and the
/// maps above it), then validated exactly as a file is. Errors about an overridden key are
/// located at "<override KEY>"; a path through a scalar, an index past a list's end or a value
/// that is not YAML is an error of the override itself.
Result<Scene> load_scene_with_overrides(const std::string& yaml_text,
                                        const std::string& source_name,
                                        std::span<const SceneOverride> overrides);

}  // namespace softplan
