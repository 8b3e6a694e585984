#pragma once
/// @file
/// TetMesh: a tetrahedral mesh as two flat arrays. Positions in metres.
///   vertices: #V by 3 doubles
///   tets:     #T by 4 vertex indices, positively oriented: (b − a)·((c − a) × (d − a)) > 0

#include <array>
#include <cstdint>
#include <vector>

#include "softplan/geometry/vec3.hpp"

namespace softplan {

/// One tetrahedron: four indices into TetMesh::vertices, positively oriented (see the file
/// comment).
using Tet = std::array<std::int32_t, 4>;

/// A tetrahedral mesh as two flat arrays (see the file comment).
struct TetMesh {
  std::vector<Vec3> vertices;  ///< #V positions, m
  std::vector<Tet> tets;       ///< #T tetrahedra, positively oriented
};

}  // namespace softplan
