#pragma once
// Validation of meshes before they are simulated. Never repairs silently: the only change it makes
// is flipping a consistently inward-wound closed mesh outward, and it says so with a notice.

#include <string>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

// A soft body must be: non-empty, every index in range, no degenerate face (repeated index or zero
// area), no duplicate face, a closed 2-manifold (every edge shared by exactly two faces, in
// opposite directions = consistent winding), one connected component, non-zero volume.
// `name` prefixes every message ("ball.obj: edge (12,40) is shared by 3 faces").
// Returns the mesh (flipped outward if its signed volume was negative, with a notice).
Result<TriMesh> validate_soft_body_mesh(TriMesh mesh, const std::string& name);

}  // namespace softplan
