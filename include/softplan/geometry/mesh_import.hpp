#pragma once
// Mesh files in, one entry point for obstacles and bodies, the format chosen by the extension:
//   .obj             tinyobjloader, double precision (coordinates as written)
//   .stl .ply .off   Assimp (ASCII and binary STL/PLY), single precision as the formats store
//   .dae             Assimp; COLLADA <unit> and <up_axis> become node transforms, applied
//   .gltf .glb       Assimp; node transforms applied
// Positions only; polygons are triangulated; every mesh of a multi-mesh file is placed by its
// node's world transform and merged into one TriMesh (#V by 3 in metres after the file's own
// unit, #F by 3 indices). Nothing is welded or repaired here: that is repair_mesh's job, so the
// repair summary counts what the file really held.
//
// Strict like a compiler: a missing or unreadable file, an unknown extension, a parse error, a
// non-finite or overflowing coordinate, an index out of range, a face with fewer than three
// vertices (points and lines) or a file without faces is an error located at the file (and at
// the line and column for OBJ, ASCII STL, OFF and ASCII PLY, whose numbers are checked before
// the parser, which would read a word as 0). What was applied from the file (node transforms,
// unit, up axis) is reported as notices.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

// The most triangles one scene's meshes may hold in total (2^28): indices are 32-bit and a soup
// of this many has 3·2^28 < 2^31 vertices.
inline constexpr std::size_t kMaxMeshTriangles = std::size_t{1} << 28U;

// The lower-case extensions import_mesh accepts, with the dot (".obj", ".stl", ...).
std::span<const std::string_view> supported_mesh_extensions();

Result<TriMesh> import_mesh(const std::string& path);

}  // namespace softplan
