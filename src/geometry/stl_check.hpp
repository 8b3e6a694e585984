#pragma once
// Binary STL sizes checked before Assimp reads the file: Assimp takes a binary STL only when its
// size is exactly 84 + 50·n bytes for the n triangles its header counts, and otherwise says
// "Failed to determine STL storage representation", which tells the user nothing.

#include <optional>
#include <string>

#include "softplan/base/diagnostic.hpp"

namespace softplan::detail {

// nullopt when the binary STL at `path` is exactly as long as its triangle count says (never
// reading more than the header); otherwise the count and how many bytes are missing or extra.
std::optional<Diagnostic> check_binary_stl(const std::string& path);

}  // namespace softplan::detail
