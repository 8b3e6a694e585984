#pragma once
// The material libraries an OBJ file names (`mtllib`), checked before tinyobjloader opens them:
// it opens each one beside the OBJ without looking, so a FIFO there blocks the load for ever.
// The same rule as for every file a mesh refers to (mesh_references.hpp): regular files inside
// the mesh's folder, or none (a missing library only costs the materials, which are not used).

#include <optional>
#include <string>

#include "geometry/mesh_references.hpp"
#include "softplan/base/diagnostic.hpp"

namespace softplan::detail {

// nullopt when every `mtllib` name of the OBJ at `path` is missing or a file MeshFolder allows;
// otherwise the first that is not, at its line and column.
std::optional<Diagnostic> check_obj_mtllibs(const std::string& path, const MeshFolder& folder);

}  // namespace softplan::detail
