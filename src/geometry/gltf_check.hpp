#pragma once
// glTF 2.0 files (.gltf and .glb) checked before Assimp reads them, each problem Assimp would
// crash on, hang on, or silently work around: a GLB whose lengths claim more than the file
// holds (glb_check.hpp), JSON nested deep enough to overflow Assimp's recursive reader
// (json_depth_check.hpp), buffer and image URIs outside the mesh's folder or naming a FIFO
// (mesh_references.hpp), nodes that are not a tree, and indices past their primitive's vertices
// (gltf_primitives.hpp).

#include <optional>
#include <string>

#include "geometry/mesh_references.hpp"
#include "softplan/base/diagnostic.hpp"

namespace softplan::detail {

// nullopt when the glTF 2.0 file at `path` (binary: a .glb) passes every check above; otherwise
// the first problem, located at the file (and at line:column of a .gltf where the JSON is at
// fault).
std::optional<Diagnostic> check_gltf(const std::string& path, bool binary,
                                     const MeshFolder& folder);

}  // namespace softplan::detail
