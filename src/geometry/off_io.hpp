#pragma once
// Object File Format (.off, Geomview/Princeton) input, read by softplan itself: the format is a
// header, a counts line, #V vertex lines and #F face lines, and a reader that checks every field
// as it goes leaves nothing for a lenient parser to misread (Assimp 5.2's reads a comment line as
// a vertex, drops faces over 9 corners, clamps indices and aborts on some inconsistent files).
//
// Accepted: an optional `OFF` keyword, also with the ST, C and N prefixes (texture coordinates,
// colours and normals after x y z are skipped); `#` comments and blank lines anywhere; the counts
// `#V #F [#E]` on the keyword's line or the next; faces `n i_0 ... i_{n-1}` (colour fields after
// the indices are skipped). Polygons become triangles by triangulate_polygon. Positions in the
// file's unit (taken for metres), in double precision as written.

#include <string>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

// Errors, located at path:line:column: control bytes, a binary, homogeneous (4OFF) or
// n-dimensional (nOFF) file, counts that are not whole numbers, more than 2^31 - 1 vertices or
// 2^28 triangles, a coordinate that is not a finite number within 1e15, a face of fewer than 3
// corners, an index outside [0, #V), a concave face of more than kMaxConcavePolygonCorners
// corners, a file that ends inside its lists, no faces.
Result<TriMesh> read_off(const std::string& path);

}  // namespace softplan
