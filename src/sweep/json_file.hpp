#pragma once
// A JSON file read whole with stdio and parsed without exceptions (parsing from an ifstream
// trips GCC 12's -Wnull-dereference inside nlohmann/json). A missing file, a read error, a file
// over `max_bytes` or text that is not JSON gives a discarded value, and `problem` (when given)
// says which.

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace softplan::sweep::detail {

// Every file a sweep reads back is one it wrote: a report or a plan far larger than this is not.
inline constexpr std::uint64_t kMaxJsonFileBytes = std::uint64_t{256} << 20;

inline nlohmann::json read_json_file(const std::string& path, std::string* problem = nullptr,
                                     std::uint64_t max_bytes = kMaxJsonFileBytes) {
  const auto fail = [problem](const char* why) {
    if (problem != nullptr) *problem = why;
    return nlohmann::json(nlohmann::json::value_t::discarded);
  };
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return fail("is missing or unreadable");
  std::string text;
  char chunk[1 << 16];
  std::size_t n = 0;
  bool too_large = false;
  while ((n = std::fread(chunk, 1, sizeof chunk, file)) > 0) {
    text.append(chunk, n);
    if (text.size() > max_bytes) {
      too_large = true;
      break;
    }
  }
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (too_large) return fail("is larger than any file softplan writes there");
  if (failed) return fail("cannot be read");
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return fail("is not JSON (truncated or damaged)");
  return j;
}

}  // namespace softplan::sweep::detail
