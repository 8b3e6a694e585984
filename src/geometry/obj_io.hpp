#pragma once
// Wavefront OBJ input through tinyobjloader (the Debian package). Polygons are fan-triangulated,
// only positions are kept; vertex indices are those of the file.

#include <string>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

// Errors (located at the file): unreadable or missing file, parse errors, no faces, an index out of
// range, a non-finite coordinate.
Result<TriMesh> load_obj(const std::string& path);

}  // namespace softplan
