#include "geometry/mesh_text_check.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <vector>

namespace softplan::detail {
namespace {

// Coordinates beyond this (m, before the scene's scale) are taken for garbage: their squares
// would still be finite, but no planning scene spans 10^15 m.
constexpr double kMaxCoordinate = 1e15;
// Vertex indices are 32-bit signed (Face): an index beyond this would wrap.
constexpr std::int64_t kMaxIndex = std::numeric_limits<std::int32_t>::max();

struct Token {
  std::string_view text;
  int column = 0;  // 1-based
};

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

// The whole token must be a decimal number; a word, "nan", "inf" or an overflow is refused.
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

class Scanner {
 public:
  explicit Scanner(const std::string& path) : path_(path), in_(path) {}
  [[nodiscard]] bool open() const { return static_cast<bool>(in_); }
  bool next_line() {
    if (!std::getline(in_, line_)) return false;
    ++line_number_;
    tokens_ = split(line_);
    return true;
  }
  [[nodiscard]] const std::vector<Token>& tokens() const { return tokens_; }
  [[nodiscard]] int line_number() const { return line_number_; }

  Diagnostic error_at(int column, const std::string& message) const {
    return make_error({path_, line_number_, column}, "", message);
  }
  // Checks tokens [first, first + count) as numbers; fewer tokens than count is an error too.
  std::optional<Diagnostic> numbers(std::size_t first, std::size_t count, const char* what,
                                    double* out = nullptr) const {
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

 private:
  std::string path_;
  std::ifstream in_;
  std::string line_;
  std::vector<Token> tokens_;
  int line_number_ = 0;
};

// A whole token as a 64-bit integer; `overflow` is set when it is all digits but too long.
std::optional<std::int64_t> parse_index(std::string_view text, bool& overflow) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  overflow = error == std::errc::result_out_of_range && end == text.data() + text.size();
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// One OBJ face corner: v, v/vt, v//vn or v/vt/vn, each index a non-zero integer (negative =
// relative to the end of the list so far) within 32 bits and among those defined above it.
struct ObjCounts {
  std::int64_t vertices = 0;
  std::int64_t texcoords = 0;
  std::int64_t normals = 0;
};

std::optional<Diagnostic> check_face_corner(const Scanner& s, const Token& token,
                                            const ObjCounts& counts) {
  const std::string text(token.text);
  std::vector<std::string_view> parts;
  std::string_view rest = token.text;
  for (;;) {
    const std::size_t slash = rest.find('/');
    parts.push_back(rest.substr(0, slash));
    if (slash == std::string_view::npos) break;
    rest.remove_prefix(slash + 1);
  }
  if (parts.size() > 3) {
    return s.error_at(token.column, "face: '" + text + "' is not a vertex index");
  }
  static constexpr const char* kWhat[3] = {"vertex", "texture coordinate", "normal"};
  static constexpr const char* kWhatPlural[3] = {"vertices", "texture coordinates", "normals"};
  const std::int64_t defined[3] = {counts.vertices, counts.texcoords, counts.normals};
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (k == 1 && parts[k].empty() && parts.size() == 3) continue;  // v//vn
    bool overflow = false;
    const std::optional<std::int64_t> index = parse_index(parts[k], overflow);
    if (overflow || (index && (*index > kMaxIndex || *index < -kMaxIndex))) {
      return s.error_at(token.column, "face: '" + text + "' holds an index beyond the 32-bit " +
                                          "range (at most " + std::to_string(kMaxIndex) + ")");
    }
    if (!index || *index == 0) {
      return s.error_at(token.column, "face: '" + text + "' is not a vertex index");
    }
    if (*index > defined[k] || -*index > defined[k]) {
      return s.error_at(token.column, std::string("face uses ") + kWhat[k] + " " +
                                          std::to_string(*index) + " but " +
                                          std::to_string(defined[k]) + " " +
                                          (defined[k] == 1 ? std::string(kWhat[k]) + " is"
                                                           : std::string(kWhatPlural[k]) + " are") +
                                          " defined above it");
    }
  }
  return std::nullopt;
}

// Faces may use only vertices defined above them (the OBJ rule for relative indices, and what
// every exporter writes), so an index out of range is located at its face.
std::optional<Diagnostic> check_obj(Scanner& s) {
  ObjCounts counts;
  while (s.next_line()) {
    const auto& t = s.tokens();
    if (t.empty()) continue;
    if (t[0].text == "v") {
      if (auto bad = s.numbers(1, 3, "vertex")) return bad;
      ++counts.vertices;
    } else if (t[0].text == "vt") {
      ++counts.texcoords;
    } else if (t[0].text == "vn") {
      ++counts.normals;
    } else if (t[0].text == "f") {
      if (t.size() < 4) {
        return s.error_at(t[0].column, "face has " + std::to_string(t.size() - 1) +
                                           " vertices; a face needs at least 3");
      }
      for (std::size_t k = 1; k < t.size(); ++k) {
        if (auto bad = check_face_corner(s, t[k], counts)) return bad;
      }
    }
  }
  return std::nullopt;
}

// Every facet holds exactly three vertices: the parser reads the vertices as one list, so a facet
// with four would shift every triangle after it.
std::optional<Diagnostic> check_stl_ascii(Scanner& s) {
  int vertices = -1;  // of the open facet; -1 outside one
  const auto facet_size = [&s](int n, int column) {
    return s.error_at(column,
                      "facet has " + std::to_string(n) + " vertices; an STL facet needs exactly 3");
  };
  while (s.next_line()) {
    const auto& t = s.tokens();
    if (t.empty()) continue;
    if (t[0].text == "facet") {
      if (vertices >= 0 && vertices != 3) return facet_size(vertices, t[0].column);
      if (t.size() < 2 || t[1].text != "normal")
        return s.error_at(t[0].column, "expected 'facet normal'");
      if (auto bad = s.numbers(2, 3, "facet normal")) return bad;
      vertices = 0;
    } else if (t[0].text == "vertex") {
      if (auto bad = s.numbers(1, 3, "vertex")) return bad;
      if (vertices < 0) return s.error_at(t[0].column, "vertex outside a facet");
      ++vertices;
    } else if (t[0].text == "endfacet") {
      if (vertices != 3) return facet_size(std::max(vertices, 0), t[0].column);
      vertices = -1;
    }
  }
  if (vertices >= 0 && vertices != 3) return facet_size(vertices, 0);
  return std::nullopt;
}

// Reads the next line that is neither empty nor a comment.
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

// Tokens [first, first + count), already checked as numbers, as vertex indices: integers in
// [0, vertices) (OFF and PLY count from 0).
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

std::optional<Diagnostic> check_off(Scanner& s) {
  if (!next_content_line(s)) return s.error_at(0, "empty OFF file");
  std::size_t first = 0;
  if (s.tokens()[0].text == "OFF") {
    if (s.tokens().size() == 1 && !next_content_line(s)) {
      return s.error_at(0, "OFF file ends before its counts");
    }
    first = s.tokens()[0].text == "OFF" ? 1 : 0;
  }
  double counts[3] = {0, 0, 0};
  if (auto bad = s.numbers(first, 2, "OFF counts", counts)) return bad;
  if (counts[0] < 0 || counts[1] < 0 || counts[0] != std::floor(counts[0]) ||
      counts[1] != std::floor(counts[1])) {
    return s.error_at(0, "OFF counts must be non-negative integers");
  }
  if (counts[0] > static_cast<double>(kMaxIndex)) {
    return s.error_at(
        0, "OFF vertex count " + format_count(counts[0]) + " is beyond the 32-bit index range");
  }
  const auto vertices = static_cast<std::size_t>(counts[0]);
  const auto faces = static_cast<std::size_t>(counts[1]);
  for (std::size_t v = 0; v < vertices; ++v) {
    if (!next_content_line(s)) return s.error_at(0, "OFF file ends inside its vertex list");
    if (auto bad = s.numbers(0, 3, "vertex")) return bad;
  }
  for (std::size_t f = 0; f < faces; ++f) {
    if (!next_content_line(s)) return s.error_at(0, "OFF file ends inside its face list");
    double n = 0.0;
    if (auto bad = s.numbers(0, 1, "face size", &n)) return bad;
    if (n < 3 || n != std::floor(n)) {
      return s.error_at(s.tokens()[0].column, "face has " + std::string(s.tokens()[0].text) +
                                                  " vertices; a face needs at least 3");
    }
    if (auto bad = s.numbers(1, static_cast<std::size_t>(n), "face")) return bad;
    // The parser clamps an index out of range to the last vertex: a wrong face, silently.
    if (auto bad = check_indices(s, 1, static_cast<std::size_t>(n), vertices)) return bad;
  }
  return std::nullopt;
}

struct PlyProperty {
  bool list = false;
  std::string name;
};
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

// The vertex element must carry x, y and z (as scalars) for the file to hold positions at all.
std::optional<Diagnostic> check_ply_vertex_layout(const Scanner& s,
                                                  const std::vector<PlyElement>& elements) {
  for (const PlyElement& e : elements) {
    if (e.name != "vertex") continue;
    for (const char* axis : {"x", "y", "z"}) {
      const bool found =
          std::any_of(e.properties.begin(), e.properties.end(),
                      [&](const PlyProperty& p) { return !p.list && p.name == axis; });
      if (!found) return s.error_at(0, std::string("PLY vertex element has no property ") + axis);
    }
  }
  return std::nullopt;
}

// The header must be what the PLY format allows, word for word: a garbled line (a property the
// parser skips) would leave Assimp reading the body with the wrong layout.
std::optional<Diagnostic> read_ply_header(Scanner& s, std::vector<PlyElement>& elements) {
  while (s.next_line()) {
    const auto& t = s.tokens();
    if (t.empty()) continue;
    const std::string_view word = t[0].text;
    if (word == "end_header") return check_ply_vertex_layout(s, elements);
    if (word == "ply" || word == "format" || word == "comment" || word == "obj_info") continue;
    if (word == "element" && t.size() == 3) {
      double count = 0.0;
      if (auto bad = s.numbers(2, 1, "element count", &count)) return bad;
      if (count < 0 || count != std::floor(count)) {
        return s.error_at(t[2].column, "bad element count");
      }
      elements.push_back({std::string(t[1].text), static_cast<std::size_t>(count), {}});
    } else if (word == "property" && !elements.empty() &&
               (t.size() == 3 || (t.size() == 5 && t[1].text == "list"))) {
      elements.back().properties.push_back({t.size() == 5, std::string(t.back().text)});
    } else {
      return s.error_at(t[0].column, "unexpected PLY header line '" + std::string(word) + "...'");
    }
  }
  return s.error_at(0, "PLY header has no end_header");
}

// `vertices`: the vertex element's count, the range of a face's vertex indices.
std::optional<Diagnostic> check_ply_row(const Scanner& s, const PlyElement& element,
                                        std::size_t vertices) {
  const auto& t = s.tokens();
  std::size_t k = 0;
  for (const PlyProperty& p : element.properties) {
    double value = 0.0;
    if (auto bad = s.numbers(k, 1, element.name.c_str(), &value)) return bad;
    if (!p.list) {
      ++k;
      continue;
    }
    if (element.name == "face" && value < 3) {
      return s.error_at(
          t[k].column, "face has " + std::string(t[k].text) + " vertices; a face needs at least 3");
    }
    if (value < 0 || value != std::floor(value)) return s.error_at(t[k].column, "bad list size");
    const auto n = static_cast<std::size_t>(value);
    if (auto bad = s.numbers(k + 1, n, element.name.c_str())) return bad;
    // Assimp reads an index as an unsigned integer: -1 or 4294967298 wraps, 3.5 truncates.
    if (element.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) {
      if (auto bad = check_indices(s, k + 1, n, vertices)) return bad;
    }
    k += n + 1;
  }
  if (t.size() != k) {
    return s.error_at(t[k < t.size() ? k : 0].column,
                      element.name + " row has " + std::to_string(t.size()) +
                          " numbers; the header describes " + std::to_string(k));
  }
  return std::nullopt;
}

std::optional<Diagnostic> check_ply_ascii(Scanner& s) {
  std::vector<PlyElement> elements;
  if (auto bad = read_ply_header(s, elements)) return bad;
  std::size_t vertices = 0;
  for (const PlyElement& element : elements) {
    if (element.name == "vertex") vertices = element.count;
  }
  for (const PlyElement& element : elements) {
    for (std::size_t row = 0; row < element.count; ++row) {
      if (!next_content_line(s)) {
        return s.error_at(0, "PLY file ends inside element '" + element.name + "'");
      }
      if (auto bad = check_ply_row(s, element, vertices)) return bad;
    }
  }
  return std::nullopt;
}

std::string first_bytes(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string text(n, '\0');
  in.read(text.data(), static_cast<std::streamsize>(n));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

}  // namespace

std::optional<Diagnostic> check_mesh_numbers(const std::string& path, TextMeshFormat format) {
  Scanner scanner(path);
  if (!scanner.open()) return make_error({path, 0, 0}, "", "cannot open mesh file");
  switch (format) {
    case TextMeshFormat::kObj:
      return check_obj(scanner);
    case TextMeshFormat::kStlAscii:
      return check_stl_ascii(scanner);
    case TextMeshFormat::kOff:
      return check_off(scanner);
    case TextMeshFormat::kPlyAscii:
      return check_ply_ascii(scanner);
  }
  return std::nullopt;
}

bool is_ascii_stl(const std::string& path) {
  const std::string head = first_bytes(path, 84);
  // Assimp skips leading blanks before `solid`; so does this test.
  const std::size_t start = head.find_first_not_of(" \t\r\n");
  if (start == std::string::npos || head.compare(start, 5, "solid") != 0) return false;
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error || head.size() < 84) return true;
  std::uint32_t count = 0;
  for (int k = 3; k >= 0; --k) {
    count = (count << 8U) | static_cast<unsigned char>(head[80 + static_cast<std::size_t>(k)]);
  }
  return size != 84 + 50 * static_cast<std::uintmax_t>(count);
}

bool is_ascii_ply(const std::string& path) {
  // The `format` line of the header, however it is spaced (a header is short; 64 KiB is plenty).
  std::istringstream header(first_bytes(path, 1 << 16));
  for (std::string line; std::getline(header, line);) {
    const std::vector<Token> t = split(line);
    if (t.empty()) continue;
    if (t[0].text == "end_header") break;
    if (t[0].text == "format") return t.size() >= 2 && t[1].text == "ascii";
  }
  return false;
}

}  // namespace softplan::detail
