#pragma once
// Mesh generators. All meshes but the sheet are closed, outward-wound (CCW seen from outside);
// all are centred at the origin, in metres.

#include <cstddef>

#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

// Vertex count of an icosphere of the given subdivision level: 10·4^level + 2
// (level 0 = icosahedron, 12; level 2 = 162; 3 = 642; 4 = 2 562; 5 = 10 242; 6 = 40 962;
// 7 = 163 842).
constexpr std::size_t icosphere_vertex_count(int level) {
  return 10 * (std::size_t{1} << (2 * level)) + 2;
}

// Icosahedron subdivided `level` times (each triangle into four, new vertices projected onto the
// sphere). level in [0, 8]; radius > 0. Deterministic vertex order.
TriMesh make_icosphere(int level, double radius);

// Icosphere of the level scaled to semi-axes radii (x, y, z), all > 0.
TriMesh make_ellipsoid(int level, const Vec3& radii);

// Axis-aligned box with the given half extents: 8 vertices, 12 triangles.
TriMesh make_box(const Vec3& half_extents);

// An open rectangle in the x–y plane (z = 0), width along x, height along y, both > 0: a grid of
// (resolution + 1)² vertices, row by row from (−w/2, −h/2), and resolution² quads of two
// triangles each, wound CCW seen from +z. resolution in [1, 256].
TriMesh make_sheet(double width, double height, int resolution);

}  // namespace softplan
