#pragma once
// Gmsh's MSH 4.1 files, ASCII and binary, read by softplan itself (Gmsh is GPL: it is run as a
// command, never linked). Read: $MeshFormat (version 4.1, file type 0 or 1, data size 4 or 8; a
// binary file's endianness marker, the int 1), $Nodes (entity blocks; tags may be sparse and in
// any order) and $Elements, of which only 4-node tetrahedra (type 4) are kept; every other
// section ($Entities, $PhysicalNames, data) is skipped to its $End line.

#include <string>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tet_mesh.hpp"

namespace softplan {

// The tets as written (vertices: every node of $Nodes, in file order), or a located error (line
// and column in text, byte offset in binary data): another version, a bad endianness marker,
// counts that disagree with the blocks or exceed the file or the limits, a repeated node tag, a
// corner tag that no node has, an element type this reader does not know, coordinates that are
// not finite within 1e15, a file that ends early, no $Nodes or $Elements.
Result<TetMesh> read_msh(const std::string& path);

}  // namespace softplan
