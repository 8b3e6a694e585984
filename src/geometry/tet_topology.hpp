#pragma once
// Small free functions on tetrahedral meshes (TetMesh, #V by 3 positions in m, #T by 4 indices):
// signed volumes and the boundary surface.

#include <cstdint>
#include <vector>

#include "softplan/geometry/tet_mesh.hpp"
#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

// (1/6) (b − a)·((c − a) × (d − a)), m³: positive for a positively oriented tetrahedron.
[[nodiscard]] double tet_signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
// Σ over tets of their signed volumes, m³.
[[nodiscard]] double tet_mesh_volume(const TetMesh& mesh);

// The boundary of a tet mesh: every triangle that belongs to exactly one tetrahedron, wound
// counter-clockwise seen from outside (away from the tet's fourth vertex), with the tet it
// bounds. Faces index the mesh's own vertices (interior vertices are on no face). Ordered by
// tet, then by local face (opposite vertex 3, 2, 1, 0): the same mesh gives the same list.
struct TetBoundary {
  std::vector<Face> faces;              // #B boundary triangles, outward
  std::vector<std::int32_t> face_tets;  // #B, the tet each face belongs to
};
[[nodiscard]] TetBoundary tet_boundary(const TetMesh& mesh);

// The boundary as a TriMesh over all the mesh's vertices (the body's surface for contact,
// rendering and volume), faces as tet_boundary's.
[[nodiscard]] TriMesh tet_surface_mesh(const TetMesh& mesh);

}  // namespace softplan
