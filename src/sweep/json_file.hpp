#pragma once
// A JSON file read whole with stdio and parsed without exceptions (parsing from an ifstream
// trips GCC 12's -Wnull-dereference inside nlohmann/json). A missing file, a read error or text
// that is not JSON gives a discarded value.

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace softplan::sweep::detail {

inline nlohmann::json read_json_file(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return nlohmann::json(nlohmann::json::value_t::discarded);
  std::string text;
  char chunk[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(chunk, 1, sizeof chunk, file)) > 0) text.append(chunk, n);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) return nlohmann::json(nlohmann::json::value_t::discarded);
  return nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
}

}  // namespace softplan::sweep::detail
