#pragma once
// Legacy VTK files (.vtk) of an UNSTRUCTURED_GRID, ASCII or BINARY (big-endian, as VTK's, Gmsh's,
// meshio's and Bullet's writers make them): POINTS (float or double), CELLS in the classic form
// (per cell: #points, then its indices) or the VTK 5.1 one (OFFSETS and CONNECTIVITY arrays),
// CELL_TYPES. Only tetrahedra (cell type 10) are kept; other cells are read and dropped, and what
// follows CELL_TYPES (point and cell data) is not read.

#include <string>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tet_mesh.hpp"

namespace softplan {

// The tets as written (vertices: every point), or a located error (line and column in text, byte
// offset in binary data): not an unstructured grid, counts that disagree or exceed the file or the
// limits, offsets that do not rise from 0 to the connectivity's size, indices outside the points,
// a type-10 cell without 4 points, coordinates that are not finite within 1e15, a file that ends
// early.
Result<TetMesh> read_vtk(const std::string& path);

}  // namespace softplan
