#pragma once
// Strict numbers for the line-based mesh formats. The parsers behind import_mesh are lenient in
// ways that make a broken file load as a wrong mesh: Assimp reads a word where a coordinate
// should be as 0 and tinyobjloader skips a face with two indices. This scanner reads the numeric
// fields itself, before the parser runs, and names the first bad one by line and column.

#include <optional>
#include <string>

#include "softplan/base/diagnostic.hpp"

namespace softplan::detail {

enum class TextMeshFormat { kObj, kStlAscii, kPlyAscii };

// nullopt when the file holds no control bytes (check_text_bytes), every checked field is a finite
// number in range and every face has at least three vertices; otherwise the first problem, located
// at path:line:column. (OFF files are read by read_off, which checks as it reads.)
// Checked: OBJ `v` coordinates and `f` index fields (vertex, texture and normal indices non-zero
// integers within 32 bits, among those defined above); ASCII STL `facet normal` and `vertex`
// triples, exactly three vertices a facet; ASCII PLY vertex coordinates,
// face sizes and vertex indices (which the parser would wrap or truncate).
std::optional<Diagnostic> check_mesh_numbers(const std::string& path, TextMeshFormat format);

// True when the file starts with `solid` (after blanks, as Assimp reads it) and its size is not
// that of a binary STL with the count in its header (binary files may start with `solid` too).
bool is_ascii_stl(const std::string& path);

// True when the file is a PLY whose header's `format` line says `ascii` (however spaced).
bool is_ascii_ply(const std::string& path);

}  // namespace softplan::detail
