#include "geometry/stl_check.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace softplan::detail {

std::optional<Diagnostic> check_binary_stl(const std::string& path) {
  constexpr std::uint64_t kHeader = 84;
  constexpr std::uint64_t kTriangle = 50;
  const SourceLocation where{path, 0, 0};
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) return make_error(where, "", "cannot open mesh file (missing or unreadable)");
  std::array<unsigned char, kHeader> header{};
  in.read(reinterpret_cast<char*>(header.data()), static_cast<std::streamsize>(kHeader));
  if (size < kHeader || static_cast<std::uint64_t>(in.gcount()) != kHeader) {
    return make_error(where, "",
                      "binary STL is " + std::to_string(size) +
                          " bytes, shorter than its 84-byte header (80 bytes, then the count)");
  }
  const std::uint64_t count = static_cast<std::uint64_t>(header[80]) |
                              (static_cast<std::uint64_t>(header[81]) << 8U) |
                              (static_cast<std::uint64_t>(header[82]) << 16U) |
                              (static_cast<std::uint64_t>(header[83]) << 24U);
  const std::uint64_t expected = kHeader + kTriangle * count;
  if (size == expected) return std::nullopt;
  const std::string claim = "binary STL header counts " + std::to_string(count) +
                            " triangles, so the file should be 84 + 50·" + std::to_string(count) +
                            " = " + std::to_string(expected) + " bytes; it is " +
                            std::to_string(size);
  if (size < expected) {
    return make_error(where, "",
                      claim + " (" + std::to_string(expected - size) + " bytes short: truncated?)");
  }
  return make_error(where, "", claim + " (" + std::to_string(size - expected) + " bytes too many)");
}

}  // namespace softplan::detail
