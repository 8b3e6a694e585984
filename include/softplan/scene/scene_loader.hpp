#pragma once
// Strict scene loading: every error is reported with file, line, column and key, and all of them
// at once (a file with three mistakes gets three messages). Unknown keys suggest the nearest known
// one. OBJ paths are resolved relative to the scene file.

#include <string>

#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

Result<Scene> load_scene(const std::string& path);

// Same, from text already in memory; `source_name` is used in messages and to resolve OBJ paths.
Result<Scene> load_scene_from_string(const std::string& yaml_text, const std::string& source_name);

}  // namespace softplan
