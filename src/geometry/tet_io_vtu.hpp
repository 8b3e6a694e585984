#pragma once
// VTK XML unstructured grids (.vtu), read by softplan itself with a small strict scanner for the
// subset VTK, meshio and ParaView write: one <Piece> of <UnstructuredGrid> with a <Points>
// DataArray (3 components) and <Cells> DataArrays named connectivity, offsets and types; each
// format="ascii", "binary" (base64 of a byte-count header, UInt32 or UInt64 per header_type, then
// the data) or "appended" (offset into <AppendedData>, encoding raw or base64). Compressed files
// (a compressor attribute) are refused. Only tetrahedra (cell type 10) are kept.

#include <string>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tet_mesh.hpp"

namespace softplan {

// The tets as written (vertices: every point), or a located error (line and column of the
// element at fault; byte offsets inside binary data): malformed or too deeply nested XML, another
// file type, compression, a missing or repeated array, a DataArray type or format this reader
// does not know, byte counts or value counts that disagree with the Piece's counts, offsets that
// do not rise to the connectivity's size, indices outside the points, a type-10 cell without 4
// points, coordinates that are not finite within 1e15, data that ends early.
Result<TetMesh> read_vtu(const std::string& path);

}  // namespace softplan
