#pragma once
// glTF primitives checked before Assimp reads them: Assimp drops a triangle whose index is past
// its vertex count without a word (and so does the remainder of an index list that is not a
// multiple of three), which turns a broken file into a wrong mesh. Here every index of every
// primitive is read from its accessor (bounded: an accessor must fit its buffer view, the view
// its buffer) and held against the primitive's POSITION count.

#include <nlohmann/json.hpp>
#include <optional>

#include "geometry/gltf_buffers.hpp"
#include "softplan/base/diagnostic.hpp"

namespace softplan::detail {

// nullopt when every primitive of every mesh has a POSITION accessor that fits its buffer and
// indices (if any, and their sparse substitutes) within it; otherwise the first problem, naming
// the mesh, the primitive and the position of the index.
std::optional<Diagnostic> check_gltf_primitives(const nlohmann::json& doc, GltfBuffers& buffers,
                                                const SourceLocation& where);

}  // namespace softplan::detail
