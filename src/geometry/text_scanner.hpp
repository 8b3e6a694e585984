#pragma once
// A line scanner for the line-based mesh formats (OBJ, ASCII STL, OFF, ASCII PLY): lines split
// into blank-separated tokens with their columns, and strict number fields. Every message it
// makes is located at path:line:column (1-based; column 0 when a whole line is at fault).

#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "softplan/base/diagnostic.hpp"

namespace softplan::detail {

// Coordinates beyond this (m, before the scene's scale) are taken for garbage: their squares
// would still be finite, but no planning scene spans 10^15 m.
inline constexpr double kMaxCoordinate = 1e15;
// Vertex indices are 32-bit signed (Face): an index beyond this would wrap.
inline constexpr std::int64_t kMaxIndex = std::numeric_limits<std::int32_t>::max();

struct Token {
  std::string_view text;
  int column = 0;  // 1-based
};

// The tokens of one line, separated by spaces, tabs and carriage returns.
std::vector<Token> split(std::string_view line);

// Why the whole token is not a usable coordinate (a word, "nan", "inf", an overflow, beyond
// kMaxCoordinate); nullopt when it is one, with its value in `value`.
std::optional<std::string> bad_number(std::string_view text, double& value);

// A whole token as a 64-bit integer; `overflow` is set when it is all digits but too long.
std::optional<std::int64_t> parse_index(std::string_view text, bool& overflow);

// The first byte that no text mesh holds: a control character other than tab, line feed and
// carriage return (a NUL ends a line for Assimp's and tinyobjloader's readers, a form feed is a
// line end to Assimp), located by line and column; nullopt for a clean file.
std::optional<Diagnostic> check_text_bytes(const std::string& path);

class Scanner {
 public:
  explicit Scanner(const std::string& path);
  [[nodiscard]] bool open() const { return static_cast<bool>(in_); }
  bool next_line();
  [[nodiscard]] const std::vector<Token>& tokens() const { return tokens_; }
  [[nodiscard]] int line_number() const { return line_number_; }

  [[nodiscard]] Diagnostic error_at(int column, const std::string& message) const;
  // Checks tokens [first, first + count) as numbers; fewer tokens than count is an error too.
  std::optional<Diagnostic> numbers(std::size_t first, std::size_t count, const char* what,
                                    double* out = nullptr) const;

 private:
  std::string path_;
  std::ifstream in_;
  std::string line_;
  std::vector<Token> tokens_;
  int line_number_ = 0;
};

// Reads the next line that is neither empty nor a comment (`#`).
bool next_content_line(Scanner& s);

// A whole number for a message, without a decimal point.
std::string format_count(double v);

// Tokens [first, first + count), already checked as numbers, as vertex indices: integers in
// [0, vertices) (OFF and PLY count from 0).
std::optional<Diagnostic> check_indices(const Scanner& s, std::size_t first, std::size_t count,
                                        std::size_t vertices);

}  // namespace softplan::detail
