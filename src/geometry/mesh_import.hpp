#pragma once
// Mesh files in, one entry point for obstacles and bodies, the format chosen by the extension:
//   .obj             tinyobjloader, double precision (coordinates as written)
//   .off             read_off (off_io.hpp), double precision, checked as it is read
//   .stl .ply        Assimp (ASCII and binary), single precision as the formats store
//   .dae             Assimp; COLLADA <unit> and <up_axis> become node transforms, applied
//   .gltf .glb       Assimp; node transforms applied
// Positions only; polygons are triangulated; every mesh of a multi-mesh file is placed by its
// node's world transform and merged into one TriMesh (#V by 3 in metres after the file's own
// unit, #F by 3 indices). Nothing is welded or repaired here: that is repair_mesh's job, so the
// repair summary counts what the file really held.
//
// Strict like a compiler: a missing or unreadable file, an unknown extension, a parse error, a
// non-finite or overflowing coordinate, an index out of range or a file without triangles is an
// error located at the file (and at the line and column for OBJ, ASCII STL, OFF and ASCII PLY,
// whose numbers are checked before the parser, which would read a word as 0). What was applied
// from the file (node transforms, unit, up axis) is reported as notices.
//
// Mesh files are untrusted input, also where Assimp reads them: every format whose reader trusts
// its input is checked first (src/geometry/*_check.hpp), so a file Assimp would crash on, hang on,
// allocate gigabytes for or silently mend is an error instead:
//   .gltf .glb  JSON nested deeper than 256 levels (located); a GLB header or chunk claiming
//               more bytes than the file holds; nodes that are not trees; an accessor past its
//               buffer view, a view past its buffer; an index past its primitive's vertices
//               (naming mesh, primitive and index position); a TRIANGLES list not a multiple
//               of 3; glTF other than 2.0.
//   .dae        XML nested deeper than 256 elements; a node that instantiates itself (directly,
//               through a cycle, via <library_nodes>); instance chains expanding to more than
//               100 000 nodes; instance_node / instance_visual_scene URLs that are not '#id'
//               of the file (all located at line:column).
//   .stl        a binary STL whose size is not 84 + 50·n for the n triangles its header counts.
//   .obj        an mtllib that is no regular file or lies outside the mesh's folder.
// Files a mesh refers to (glTF buffers and images, OBJ material libraries, anything Assimp asks
// for) are read only if they are regular files inside the mesh's own folder, symlinks resolved,
// within SOFTPLAN_MAX_MESH_BYTES (or data: URIs); anything else is an error naming the URI or
// path, also where Assimp would have carried on without it (mesh_references.hpp).
// Line and point primitives (COLLADA <lines>, a modeller's drawn edges; glTF modes 0-3) beside
// triangles are skipped with a notice that counts them; a file with no triangles is refused.
// Messages about a face or vertex name the file's mesh and the index within it.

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
