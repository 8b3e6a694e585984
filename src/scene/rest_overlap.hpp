#pragma once
// Whether two rest meshes in the world overlap: the loader's check that a soft obstacle does not
// start in the body (docs/scene-format.md, "soft_obstacles").

#include <optional>
#include <string>

#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

// Why `a` and `b` overlap, in words naming them `a_name` / `b_name` ("node 12 of the body at
// [..] is inside soft obstacle `blob`"), or nullopt when they do not. They overlap when a node of
// one is inside the other's closed volume (a closed mesh is a solid; an open one, a sheet, has no
// inside), when a node of one is within `margin` (m, ≥ 0) of a triangle of the other, or when an
// edge of one crosses a triangle of the other (their surfaces cross, also where no node is near).
std::optional<std::string> rest_mesh_overlap(const TriMesh& a, const std::string& a_name,
                                             const TriMesh& b, const std::string& b_name,
                                             double margin);

}  // namespace softplan
