#pragma once
// COLLADA (.dae) files checked before Assimp reads them. Assimp's COLLADA reader recurses once
// per nested <node> and once per <instance_node>, and follows instance_node references without
// remembering where it has been: a node that instantiates itself (directly, A -> B -> A, or via
// <library_nodes>) recurses until the stack overflows, as does XML nested 100 000 deep; and a
// chain of nodes that each instantiate the next twice makes 2^n nodes. So the element nesting
// and the graph of nodes (containment, instance_node, instance_visual_scene) are read here
// first, by a small XML scanner that needs no recursion.

#include <cstddef>
#include <optional>
#include <string>

#include "softplan/base/diagnostic.hpp"

namespace softplan::detail {

inline constexpr std::size_t kMaxXmlDepth = 256;
// Node placements the file's scenes may expand to (each one an aiNode, about 1 KiB).
inline constexpr std::size_t kMaxNodePlacements = 100000;

// nullopt when the COLLADA file at `path` nests at most kMaxXmlDepth elements, every
// instance_node / instance_visual_scene URL is '#id' naming a node / visual scene of the file,
// no node instantiates itself through any chain of references, and the scenes expand to at most
// kMaxNodePlacements nodes, and the geometry data fits together (collada_geometry_check.hpp);
// otherwise the first problem, at line:column.
std::optional<Diagnostic> check_collada(const std::string& path);

}  // namespace softplan::detail
