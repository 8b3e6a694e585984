#include "geometry/text_scanner.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace softplan::detail {

std::vector<Token> split(std::string_view line) {
  std::vector<Token> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    tokens.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return tokens;
}

std::optional<std::string> bad_number(std::string_view text, double& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
  const auto [end, error] = std::from_chars(first, last, value);
  if (error == std::errc::result_out_of_range && end == last) {
    // Out of range is an overflow, or an underflow (1e-400), which is a fine coordinate: 0.
    const std::string copy(first, last);
    value = std::strtod(copy.c_str(), nullptr);
    if (std::abs(value) >= 1.0) return "overflows a double";
    return std::nullopt;
  }
  if (error != std::errc() || end != last) return "is not a number";
  if (!std::isfinite(value)) return "is not finite";
  if (std::abs(value) > kMaxCoordinate) return "exceeds 1e15 in magnitude";
  return std::nullopt;
}

std::optional<std::int64_t> parse_index(std::string_view text, bool& overflow) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  overflow = error == std::errc::result_out_of_range && end == text.data() + text.size();
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<Diagnostic> check_text_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  int line = 1;
  int column = 0;
  for (char c = 0; in.get(c);) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte == '\n') {
      ++line;
      column = 0;
      continue;
    }
    ++column;
    if (byte < 0x20 && byte != '\t' && byte != '\r') {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02X", static_cast<unsigned>(byte));
      return make_error({path, line, column}, "",
                        std::string("control byte ") + code +
                            " in a text mesh file (a binary file with a text extension?)");
    }
  }
  return std::nullopt;
}

Scanner::Scanner(const std::string& path) : path_(path), in_(path) {}

bool Scanner::next_line() {
  if (!std::getline(in_, line_)) return false;
  ++line_number_;
  tokens_ = split(line_);
  return true;
}

Diagnostic Scanner::error_at(int column, const std::string& message) const {
  return make_error({path_, line_number_, column}, "", message);
}

std::optional<Diagnostic> Scanner::numbers(std::size_t first, std::size_t count, const char* what,
                                           double* out) const {
  if (tokens_.size() < first + count) {
    return error_at(0, std::string(what) + " needs " + std::to_string(count) + " numbers, has " +
                           std::to_string(tokens_.size() > first ? tokens_.size() - first : 0));
  }
  for (std::size_t k = first; k < first + count; ++k) {
    double value = 0.0;
    if (auto why = bad_number(tokens_[k].text, value)) {
      return error_at(tokens_[k].column,
                      std::string(what) + ": '" + std::string(tokens_[k].text) + "' " + *why);
    }
    if (out != nullptr) out[k - first] = value;
  }
  return std::nullopt;
}

bool next_content_line(Scanner& s) {
  while (s.next_line()) {
    if (!s.tokens().empty() && s.tokens()[0].text[0] != '#') return true;
  }
  return false;
}

std::string format_count(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f", v);
  return buffer;
}

std::optional<Diagnostic> check_indices(const Scanner& s, std::size_t first, std::size_t count,
                                        std::size_t vertices) {
  const auto& t = s.tokens();
  for (std::size_t k = first; k < first + count && k < t.size(); ++k) {
    std::string_view text = t[k].text;
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    bool overflow = false;
    const std::optional<std::int64_t> index = parse_index(text, overflow);
    if (!index) {
      return s.error_at(t[k].column,
                        "face: '" + std::string(t[k].text) + "' is not a vertex index" +
                            (overflow ? " (beyond the 64-bit range)" : " (an integer)"));
    }
    if (*index < 0 || static_cast<std::uint64_t>(*index) >= vertices) {
      return s.error_at(t[k].column, "face uses vertex " + std::to_string(*index) + " but " +
                                         std::to_string(vertices) +
                                         " vertices are defined (indices count from 0)");
    }
  }
  return std::nullopt;
}

}  // namespace softplan::detail
