#pragma once
// Reading tetrahedral meshes from the files the common meshers write: TetGen (.node + .ele),
// Gmsh .msh (version 4, ASCII and binary) and VTK unstructured grids (legacy .vtk, XML .vtu).

#include <string>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tet_mesh.hpp"

namespace softplan {

// The tetrahedra of the file at `path` (the format from its extension: .node or .ele (the other
// of the pair beside it), .msh, .vtk, .vtu), validated (tet_validation.hpp), in the file's units;
// the readers (tet_io_tetgen.hpp, tet_io_msh.hpp, tet_io_vtk.hpp, tet_io_vtu.hpp) say what each
// one reads. Errors are located in the file (line and column, or the byte offset in binary data;
// the validation's at the path alone, naming the tet). Notices (the mesh is still used): every
// tet flipped (the file wound them all the other way), vertices no tet uses dropped, a boundary
// that is not a closed 2-manifold. docs/tet-meshes.md has the whole list.
[[nodiscard]] Result<TetMesh> read_tet_file(const std::string& path);

}  // namespace softplan
