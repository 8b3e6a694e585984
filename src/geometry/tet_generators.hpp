#pragma once
// Generated tetrahedral meshes (TetMesh: #V by 3 positions in m, #T by 4 positively oriented
// indices), centred at the origin.

#include <array>

#include "softplan/geometry/tet_mesh.hpp"

namespace softplan {

// How many lattice cells a tet_box has along x, y and z: `resolution` along its longest side, the
// other sides in proportion (rounded, at least 1), so the cells are as close to cubes as it gets.
[[nodiscard]] std::array<int, 3> tet_box_cells(const Vec3& size, int resolution);

// An axis-aligned box of `size` (m, all > 0) centred at the origin: tet_box_cells lattice cells,
// each cut into the six tetrahedra around its main diagonal (Kuhn's subdivision: every cell cut the
// same way, so neighbouring cells share their faces' diagonals and the mesh is conforming).
// (nx+1)(ny+1)(nz+1) vertices, 6·nx·ny·nz tets. resolution in [1, 256].
[[nodiscard]] TetMesh make_tet_box(const Vec3& size, int resolution);

// A ball of `radius` (m, > 0) centred at the origin filled with positively oriented tetrahedra,
// finer with `level` (in [0, 6]): a cube lattice of 2(level + 1) cells a side, six tets a cell,
// mapped onto the ball (the method is in the .cpp); every boundary vertex lies on the sphere.
//   level:          0      1      2      3      4      5       6
//   vertices:       27     125    343    729    1331   2197    3375
//   tets:           48     384    1296   3072   6000   10368   16464
//   min dihedral:   45°    30.9°  27.9°  26.2°  25.2°  24.6°   24.2°
//   volume error:   22 %   6.7 %  3.1 %  1.8 %  1.1 %  0.80 %  0.59 %  (below 4/3 π r³)
[[nodiscard]] TetMesh make_tet_ball(double radius, int level);

}  // namespace softplan
