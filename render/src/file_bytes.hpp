#pragma once
// Whole-file reading with stdio (istreambuf_iterator trips GCC 12's -Wnull-dereference).

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace softplan::render::detail {

inline std::optional<std::vector<std::uint8_t>> read_file_bytes(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return std::nullopt;
  std::vector<std::uint8_t> bytes;
  std::uint8_t chunk[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(chunk, 1, sizeof chunk, file)) > 0)
    bytes.insert(bytes.end(), chunk, chunk + n);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) return std::nullopt;
  return bytes;
}

}  // namespace softplan::render::detail
