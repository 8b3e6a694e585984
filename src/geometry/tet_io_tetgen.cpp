#include "geometry/tet_io_tetgen.hpp"

#include <vector>

#include "geometry/tet_io_text.hpp"
#include "geometry/text_scanner.hpp"

namespace softplan {
namespace {

using detail::TextCursor;
using Tokens = std::vector<std::string_view>;

struct Header {
  std::int64_t count = 0;
  std::int64_t per_row = 0;  // .node: dimension; .ele: nodes per tet
  std::int64_t attributes = 0;
  std::int64_t markers = 0;
};

Result<Header> read_header(TextCursor& c, bool node_file) {
  Tokens t;
  if (!c.next_line(t)) return c.error("empty TetGen file");
  const std::size_t expected = node_file ? 4 : 3;
  if (t.size() != expected) {
    return c.error_at(t[0], node_file ? "a TetGen .node header is '#points 3 #attributes #markers'"
                                      : "a TetGen .ele header is '#tets 4|10 #attributes'");
  }
  Header h;
  const std::int64_t cap = node_file ? detail::kMaxTetVertices : detail::kMaxTets;
  if (auto bad = c.integer_in(t[0], h.count, node_file ? "point count" : "tet count", 0, cap)) {
    return *bad;
  }
  if (auto bad = c.integer_in(t[1], h.per_row, node_file ? "dimension" : "nodes per tet", 3, 10)) {
    return *bad;
  }
  if (node_file ? h.per_row != 3 : (h.per_row != 4 && h.per_row != 10)) {
    return c.error_at(t[1], node_file ? "TetGen .node dimension must be 3"
                                      : "TetGen .ele nodes per tet must be 4 or 10");
  }
  if (auto bad = c.integer_in(t[2], h.attributes, "attribute count", 0, 1000)) return *bad;
  if (node_file) {
    if (auto bad = c.integer_in(t[3], h.markers, "boundary marker count", 0, 1)) return *bad;
  }
  // The smallest row is "i x y z\n" (8 bytes) or "i a b c d\n" (10).
  const std::size_t min_row = node_file ? 8 : 10;
  if (static_cast<std::size_t>(h.count) > c.text().size() / min_row + 1) {
    return c.error_at(t[0], "TetGen header claims " + std::to_string(h.count) +
                                " rows; the file is too small to hold them");
  }
  return h;
}

// A row's leading index: the first row sets the base (0 or 1), later rows follow in sequence.
std::optional<Diagnostic> row_index(const TextCursor& c, std::string_view token, std::int64_t row,
                                    std::int64_t& base) {
  std::int64_t index = 0;
  if (auto bad = c.integer_in(token, index, "row index", 0, detail::kMaxIndex)) return bad;
  if (row == 0) {
    if (index != 0 && index != 1) {
      return c.error_at(
          token, "TetGen rows are numbered from 0 or 1; the first row is " + std::to_string(index));
    }
    base = index;
  } else if (index != base + row) {
    return c.error_at(token, "TetGen row " + std::to_string(index) + " out of sequence (expected " +
                                 std::to_string(base + row) + ")");
  }
  return std::nullopt;
}

// The next row of a list, which must have `fields` tokens.
std::optional<Diagnostic> next_row(TextCursor& c, Tokens& t, std::size_t fields, const char* list) {
  if (!c.next_line(t)) return c.error(std::string("TetGen file ends inside its ") + list);
  if (t.size() != fields) {
    return c.error_at(t[0], "TetGen row has " + std::to_string(t.size()) + " fields; expected " +
                                std::to_string(fields));
  }
  return std::nullopt;
}

Result<std::vector<Vec3>> read_nodes(TextCursor& c, std::int64_t& base) {
  const Result<Header> h = read_header(c, true);
  if (!h.ok()) return h.diagnostics().front();
  std::vector<Vec3> vertices;
  vertices.reserve(static_cast<std::size_t>(h->count));
  Tokens t;
  const auto fields = static_cast<std::size_t>(4 + h->attributes + h->markers);
  for (std::int64_t row = 0; row < h->count; ++row) {
    if (auto bad = next_row(c, t, fields, "point list")) return *bad;
    if (auto bad = row_index(c, t[0], row, base)) return *bad;
    double xyz[3] = {0, 0, 0};
    for (std::size_t k = 0; k < 3; ++k) {
      if (auto bad = c.coordinate_in(t[k + 1], xyz[k], "coordinate")) return *bad;
    }
    vertices.push_back({xyz[0], xyz[1], xyz[2]});
  }
  return vertices;
}

Result<std::vector<Tet>> read_elements(TextCursor& c, std::int64_t base, std::size_t vertices) {
  const Result<Header> h = read_header(c, false);
  if (!h.ok()) return h.diagnostics().front();
  std::vector<Tet> tets;
  tets.reserve(static_cast<std::size_t>(h->count));
  Tokens t;
  const auto fields = static_cast<std::size_t>(1 + h->per_row + h->attributes);
  const std::int64_t last = base + static_cast<std::int64_t>(vertices) - 1;
  std::int64_t ele_base = 0;
  for (std::int64_t row = 0; row < h->count; ++row) {
    if (auto bad = next_row(c, t, fields, "tet list")) return *bad;
    if (auto bad = row_index(c, t[0], row, ele_base)) return *bad;
    Tet tet{};
    for (std::size_t k = 0; k < 4; ++k) {
      std::int64_t index = 0;
      if (auto bad = c.integer_in(t[k + 1], index, "tet corner", base, last)) return *bad;
      tet[k] = static_cast<std::int32_t>(index - base);
    }
    tets.push_back(tet);
  }
  return tets;
}

std::string with_extension(const std::string& path, const char* extension) {
  const std::size_t dot = path.rfind('.');
  return path.substr(0, dot) + extension;
}

}  // namespace

Result<TetMesh> read_tetgen(const std::string& path) {
  const std::string node_path = with_extension(path, ".node");
  const std::string ele_path = with_extension(path, ".ele");
  const Result<std::string> node_bytes = detail::read_tet_bytes(node_path);
  if (!node_bytes.ok()) return node_bytes.diagnostics().front();
  const Result<std::string> ele_bytes = detail::read_tet_bytes(ele_path);
  if (!ele_bytes.ok()) return ele_bytes.diagnostics().front();
  TextCursor nodes(node_path, node_bytes.value(), true);
  std::int64_t base = 0;
  Result<std::vector<Vec3>> vertices = read_nodes(nodes, base);
  if (!vertices.ok()) return vertices.diagnostics().front();
  TextCursor elements(ele_path, ele_bytes.value(), true);
  Result<std::vector<Tet>> tets = read_elements(elements, base, vertices->size());
  if (!tets.ok()) return tets.diagnostics().front();
  return TetMesh{std::move(vertices).value(), std::move(tets).value()};
}

}  // namespace softplan
