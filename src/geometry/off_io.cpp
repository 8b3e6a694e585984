#include "geometry/off_io.hpp"

#include <algorithm>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "geometry/mesh_import.hpp"
#include "geometry/polygon_triangulation.hpp"
#include "geometry/text_scanner.hpp"

namespace softplan {
namespace {

using detail::Scanner;
using detail::Token;

// The tokens of the line before a `#` comment.
std::size_t content_size(const std::vector<Token>& tokens) {
  const auto comment = std::find_if(tokens.begin(), tokens.end(),
                                    [](const Token& t) { return t.text.front() == '#'; });
  return static_cast<std::size_t>(comment - tokens.begin());
}

// The header keyword's prefixes, in the order the format writes them: ST (texture
// coordinates), C (colours), N (normals), 4 (homogeneous), n (dimension).
struct Keyword {
  bool homogeneous = false;
  bool dimension = false;
};

std::optional<Keyword> read_keyword(std::string_view word) {
  if (word.size() < 3 || word.substr(word.size() - 3) != "OFF") return std::nullopt;
  word.remove_suffix(3);
  Keyword k;
  for (const std::string_view prefix : {"ST", "C", "N", "4", "n"}) {
    if (word.substr(0, prefix.size()) != prefix) continue;
    k.homogeneous = k.homogeneous || prefix == "4";
    k.dimension = k.dimension || prefix == "n";
    word.remove_prefix(prefix.size());
  }
  if (!word.empty()) return std::nullopt;
  return k;
}

struct Counts {
  std::size_t vertices = 0;
  std::size_t faces = 0;
};

// `first`: the index of the first count among the line's tokens.
Result<Counts> read_counts(const Scanner& s, std::size_t first) {
  const auto& t = s.tokens();
  const std::size_t fields = content_size(t) - first;
  if (fields < 2 || fields > 3) {
    return s.error_at(0, "OFF counts line has " + std::to_string(fields) +
                             " fields; expected #vertices #faces [#edges]");
  }
  std::int64_t values[3] = {0, 0, 0};
  for (std::size_t k = 0; k < fields; ++k) {
    bool overflow = false;
    const std::optional<std::int64_t> v = detail::parse_index(t[first + k].text, overflow);
    if (!v || *v < 0) {
      return s.error_at(t[first + k].column,
                        "OFF count '" + std::string(t[first + k].text) + "' is not a whole number");
    }
    values[k] = *v;
  }
  if (values[0] > detail::kMaxIndex) {
    return s.error_at(t[first].column, "OFF vertex count " + std::to_string(values[0]) +
                                           " is beyond the 32-bit index range");
  }
  return Counts{static_cast<std::size_t>(values[0]), static_cast<std::size_t>(values[1])};
}

Result<Counts> read_header(Scanner& s) {
  if (!detail::next_content_line(s)) return s.error_at(0, "empty OFF file");
  std::size_t first = 0;
  const Token keyword_token = s.tokens()[0];
  if (const std::optional<Keyword> keyword = read_keyword(keyword_token.text)) {
    if (keyword->homogeneous || keyword->dimension) {
      return s.error_at(keyword_token.column,
                        "'" + std::string(keyword_token.text) +
                            "': homogeneous (4OFF) and n-dimensional (nOFF) files are not read");
    }
    first = 1;
    if (s.tokens().size() > 1 && s.tokens()[1].text == "BINARY") {
      return s.error_at(s.tokens()[1].column, "binary OFF files are not read; write it as text");
    }
    if (content_size(s.tokens()) == 1) {
      if (!detail::next_content_line(s)) return s.error_at(0, "OFF file ends before its counts");
      first = 0;
    }
  }
  return read_counts(s, first);
}

// One face line: its size, its indices in range, its polygon triangulated into `mesh`.
std::optional<Diagnostic> read_face(const Scanner& s, TriMesh& mesh) {
  const auto& t = s.tokens();
  bool overflow = false;
  const std::optional<std::int64_t> size = detail::parse_index(t[0].text, overflow);
  if (!size) {
    return s.error_at(t[0].column,
                      "face size '" + std::string(t[0].text) + "' is not a whole number");
  }
  if (*size < 3) {
    return s.error_at(t[0].column,
                      "face has " + std::string(t[0].text) + " vertices; a face needs at least 3");
  }
  const std::size_t vertices = mesh.vertices.size();
  const auto n = static_cast<std::size_t>(std::min<std::int64_t>(*size, detail::kMaxIndex));
  if (auto bad = s.numbers(1, n, "face")) return bad;
  if (auto bad = detail::check_indices(s, 1, n, vertices)) return bad;
  std::vector<std::int32_t> corners(n);
  std::vector<Vec3> positions(n);
  for (std::size_t k = 0; k < n; ++k) {
    corners[k] = static_cast<std::int32_t>(std::stoll(std::string(t[k + 1].text)));
    positions[k] = mesh.vertices[static_cast<std::size_t>(corners[k])];
  }
  const auto triangles = triangulate_polygon(positions);
  if (triangles.empty()) {
    return s.error_at(t[0].column, "a concave face of " + std::to_string(n) + " corners (at most " +
                                       std::to_string(kMaxConcavePolygonCorners) +
                                       " are triangulated); split it into smaller faces");
  }
  for (const auto& tri : triangles) {
    mesh.faces.push_back({corners[static_cast<std::size_t>(tri[0])],
                          corners[static_cast<std::size_t>(tri[1])],
                          corners[static_cast<std::size_t>(tri[2])]});
  }
  return std::nullopt;
}

}  // namespace

Result<TriMesh> read_off(const std::string& path) {
  const SourceLocation where{path, 0, 0};
  if (auto bad = detail::check_text_bytes(path)) return *bad;
  Scanner s(path);
  if (!s.open()) return make_error(where, "", "cannot open mesh file (missing or unreadable)");
  const Result<Counts> counts = read_header(s);
  if (!counts.ok()) return counts.diagnostics().front();
  TriMesh mesh;
  // Reserved no further than a file could plausibly hold: the counts are the file's claim.
  constexpr std::size_t kReserveAtMost = std::size_t{1} << 20U;
  mesh.vertices.reserve(std::min(counts.value().vertices, kReserveAtMost));
  for (std::size_t v = 0; v < counts.value().vertices; ++v) {
    if (!detail::next_content_line(s)) return s.error_at(0, "OFF file ends inside its vertex list");
    double xyz[3] = {0, 0, 0};
    if (auto bad = s.numbers(0, 3, "vertex", xyz)) return *bad;
    mesh.vertices.push_back({xyz[0], xyz[1], xyz[2]});
  }
  for (std::size_t f = 0; f < counts.value().faces; ++f) {
    if (!detail::next_content_line(s)) return s.error_at(0, "OFF file ends inside its face list");
    if (auto bad = read_face(s, mesh)) return *bad;
    if (mesh.faces.size() > kMaxMeshTriangles) {
      return s.error_at(0, "mesh file has more than " + std::to_string(kMaxMeshTriangles) +
                               " triangles (the limit of one scene)");
    }
  }
  if (mesh.faces.empty()) return make_error(where, "", "mesh file has no faces");
  return mesh;
}

}  // namespace softplan
