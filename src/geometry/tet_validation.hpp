#pragma once
// The checks every tetrahedral mesh passes before a body is made of it (the file readers and the
// scene's own meshes): what a simulator needs and a file may not give.

#include <string_view>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tet_mesh.hpp"

namespace softplan {

// A flat tet: |V| at most this times its longest edge cubed (a regular tet has 0.118).
inline constexpr double kFlatTetRatio = 1e-9;

// `mesh` made ready for a simulator, or the errors at `shown_name` (tets and vertices named by
// their 0-based place in the input):
//   errors: no tetrahedra; a corner index outside the vertices; a tet naming a vertex twice; a
//     non-finite coordinate; two tets with the same corners; a triangle shared by more than two
//     tets; a flat tet (kFlatTetRatio); tets of both orientations (the first one against the
//     majority is named);
//   notices: every tet negatively oriented (a file convention): all flipped; vertices no tet uses:
//     dropped (the rest renumbered in order); a boundary that is not a closed 2-manifold (an
//     edge on other than two boundary faces).
[[nodiscard]] Result<TetMesh> validate_tet_mesh(TetMesh mesh, std::string_view shown_name);

}  // namespace softplan
