#pragma once
// Strict scene loading: every error is reported with file, line, column and key, and all of them
// at once (a file with three mistakes gets three messages). Unknown keys suggest the nearest known
// one. OBJ paths are resolved relative to the scene file.

#include <span>
#include <string>

#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_enums.hpp"

namespace softplan {

// What a caller may change about how a file is read. `planners`: the planner.type names the
// loader accepts (and lists in its error), the built-in ones by default; a caller with planners
// of its own passes PlannerRegistry::names() of its registry (plan/planner_registry.hpp). The
// table must outlive the call.
struct LoadOptions {
  EnumTable<PlannerKind> planners = kPlannerKinds;
};

Result<Scene> load_scene(const std::string& path, const LoadOptions& options = {});

// Same, from text already in memory; `source_name` is used in messages and to resolve OBJ paths.
Result<Scene> load_scene_from_string(const std::string& yaml_text, const std::string& source_name,
                                     const LoadOptions& options = {});

// The text of a scene file (the checks of load_scene: a regular, readable file).
Result<std::string> read_scene_file(const std::string& path);

// One key of a scene set from outside the file (Python's Scene.override, sweeps): a dotted path
// ("body.stiffness", "obstacles.1.friction", "task.goal") and its value as YAML text ("500",
// "[1.2, 0, 0]", "prm").
struct SceneOverride {
  std::string key;
  std::string yaml_value;
};

// The scene of `yaml_text` with each override applied (replacing the key, or adding it and the
// maps above it), then validated exactly as a file is. Errors about an overridden key are
// located at "<override KEY>"; a path through a scalar, an index past a list's end or a value
// that is not YAML is an error of the override itself.
Result<Scene> load_scene_with_overrides(const std::string& yaml_text,
                                        const std::string& source_name,
                                        std::span<const SceneOverride> overrides);

}  // namespace softplan
