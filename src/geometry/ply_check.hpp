#pragma once
// The PLY format checked before Assimp reads it. Assimp's PLY reader trusts its input: a header
// line with a stray byte sent it into an endless loop (found by fuzz_obj), and a binary body
// shorter than its header says, or a face index past the vertex list, is read out of bounds
// (reported against Assimp more than once). So every PLY file is held to the format here first:
// the header word for word, and for the binary encodings the whole body, row by row.

#include <optional>
#include <string>

#include "softplan/base/diagnostic.hpp"

namespace softplan::detail {

// nullopt when `path` is a well-formed PLY file (any of the three encodings) whose vertices have
// finite coordinates within 1e15 and whose faces have at least three vertices, each index within
// the vertex list; otherwise the first problem. Header problems are located at line:column;
// body problems of a binary file name the element, the row and the byte offset.
// The ASCII body is left to check_mesh_numbers (mesh_text_check.hpp).
std::optional<Diagnostic> check_ply(const std::string& path);

}  // namespace softplan::detail
