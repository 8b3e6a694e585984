#include "geometry/mesh_text_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "geometry/text_scanner.hpp"

namespace softplan::detail {
namespace {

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

// The words an ASCII STL line may start with, and how many tokens such a line has (0: any, for
// the solid's name). Assimp's reader scans tokens, not lines: it skips a word it does not know
// and reads a number-shaped word as 0, so an unknown or extra word would shift what it reads.
struct StlLine {
  std::string_view keyword;
  std::size_t tokens;
};
constexpr StlLine kStlLines[] = {{"solid", 0},   {"facet", 5},    {"outer", 2},   {"vertex", 4},
                                 {"endloop", 1}, {"endfacet", 1}, {"endsolid", 0}};

std::optional<Diagnostic> check_stl_line_shape(const Scanner& s) {
  const auto& t = s.tokens();
  for (const StlLine& line : kStlLines) {
    if (t[0].text != line.keyword) continue;
    if (line.tokens != 0 && t.size() != line.tokens) {
      return s.error_at(t[0].column, "'" + std::string(line.keyword) + "' line has " +
                                         std::to_string(t.size()) + " fields; expected " +
                                         std::to_string(line.tokens));
    }
    return std::nullopt;
  }
  return s.error_at(t[0].column, "unexpected '" + std::string(t[0].text) +
                                     "' in an ASCII STL file (expected solid, facet normal, outer "
                                     "loop, vertex, endloop, endfacet or endsolid)");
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
    if (auto bad = check_stl_line_shape(s)) return bad;
    if (t[0].text == "facet") {
      if (vertices >= 0 && vertices != 3) return facet_size(vertices, t[0].column);
      if (t[1].text != "normal") return s.error_at(t[0].column, "expected 'facet normal'");
      if (auto bad = s.numbers(2, 3, "facet normal")) return bad;
      vertices = 0;
    } else if (t[0].text == "outer" && t[1].text != "loop") {
      return s.error_at(t[0].column, "expected 'outer loop'");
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
  if (auto bad = check_text_bytes(path)) return bad;
  switch (format) {
    case TextMeshFormat::kObj:
      return check_obj(scanner);
    case TextMeshFormat::kStlAscii:
      return check_stl_ascii(scanner);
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
