#pragma once
// TetGen's .node + .ele pair, read by softplan itself (TetGen is AGPL: it is run as a command,
// never linked). .node: a header `#points 3 #attributes #markers`, then rows
// `index x y z [attributes] [marker]`; .ele: `#tets 4|10 #attributes`, then rows
// `index a b c d [more nodes] [attributes]`. `#` starts a comment. Indices start at the first
// row's index (0 or 1, as the input TetGen read), rows are numbered consecutively from it.

#include <string>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tet_mesh.hpp"

namespace softplan {

// `path` names the .node or the .ele file; the other is the same name with the other extension.
// The tets as written (orientation and use of vertices not yet checked), or a located error:
// header fields, counts beyond the file or the limits, row numbers out of sequence, a first
// index other than 0 or 1, coordinates that are not finite within 1e15, corners outside the
// node list, a file that ends early.
Result<TetMesh> read_tetgen(const std::string& path);

}  // namespace softplan
