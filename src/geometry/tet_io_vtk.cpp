#include "geometry/tet_io_vtk.hpp"

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "geometry/tet_io_text.hpp"

namespace softplan {
namespace {

using detail::FieldInput;
using detail::TextCursor;

constexpr std::int64_t kVtkTetra = 10;
constexpr std::int64_t kMaxCells = 4 * detail::kMaxTets;
constexpr std::int64_t kMaxConnectivity = 40 * detail::kMaxTets;

// Cells as VTK 5.1 stores them: cell k's points are connectivity[offsets[k] .. offsets[k+1]).
struct Cells {
  std::vector<std::int64_t> offsets{0};
  std::vector<std::int32_t> connectivity;
};

std::optional<Diagnostic> read_header(FieldInput& in) {
  TextCursor& c = in.text();
  const std::string_view text = c.text();
  if (text.substr(0, 22) != "# vtk DataFile Version") {
    return make_error({c.path(), 1, 1}, "", "not a legacy VTK file (no '# vtk DataFile Version')");
  }
  c.skip_line();
  c.skip_line();  // the title
  std::string_view encoding;
  if (!c.next(encoding)) return c.error("VTK file ends before its ASCII or BINARY line");
  if (encoding == "BINARY") {
    in.set_binary(true, 4);
  } else if (encoding != "ASCII") {
    return c.error("VTK encoding '" + std::string(encoding.substr(0, 20)) +
                   "'; expected ASCII or BINARY");
  }
  if (auto bad = c.expect("DATASET")) return bad;
  std::string_view kind;
  if (!c.next(kind)) return c.error("VTK file ends before its dataset type");
  if (kind != "UNSTRUCTURED_GRID") {
    return c.error("VTK dataset '" + std::string(kind.substr(0, 30)) +
                   "' holds no tetrahedra; expected UNSTRUCTURED_GRID");
  }
  return std::nullopt;
}

// The next keyword, which must be `word`, past any METADATA blocks (VTK 5.1 writes one after an
// array: text lines up to a blank line, in binary files too).
std::optional<Diagnostic> expect_keyword(TextCursor& c, std::string_view word) {
  for (;;) {
    const std::size_t at = c.offset();
    std::string_view token;
    if (!c.next(token) || token != "METADATA") {
      c.seek(at);
      return c.expect(word);
    }
    const std::string_view text = c.text();
    std::size_t line = text.find('\n', c.offset());
    while (line != std::string_view::npos) {
      const std::size_t end = text.find('\n', line + 1);
      const std::string_view content =
          text.substr(line + 1, (end == std::string_view::npos ? text.size() : end) - line - 1);
      line = end;
      if (content.find_first_not_of(" \t\r") == std::string_view::npos) break;
    }
    if (line == std::string_view::npos) return c.error("VTK METADATA block never ends");
    c.seek(line + 1);
  }
}

Result<std::vector<Vec3>> read_points(FieldInput& in) {
  TextCursor& c = in.text();
  std::int64_t count = 0;
  if (auto bad = c.integer(count, "point count", 0, detail::kMaxTetVertices)) return *bad;
  std::string_view type;
  if (!c.next(type)) return c.error("VTK file ends before the POINTS type");
  if (type != "float" && type != "double") {
    return c.error("VTK POINTS type '" + std::string(type.substr(0, 20)) +
                   "'; expected float or double");
  }
  const std::size_t width = type == "float" ? 4 : 8;
  in.enter_data();
  std::vector<Vec3> points;
  points.reserve(detail::reserve_bound(count, in.remaining(), in.binary() ? 3 * width : 6));
  for (std::int64_t k = 0; k < count; ++k) {
    Vec3 p;
    if (auto bad = in.coordinate(p.x, width)) return *bad;
    if (auto bad = in.coordinate(p.y, width)) return *bad;
    if (auto bad = in.coordinate(p.z, width)) return *bad;
    points.push_back(p);
  }
  in.leave_data();
  return points;
}

// CELLS n size, then per cell: #points and its indices (int32 in binary).
std::optional<Diagnostic> read_classic_cells(FieldInput& in, std::int64_t cells, std::int64_t size,
                                             std::size_t points, Cells& out) {
  const std::size_t size_at = in.mark();
  in.enter_data();
  const auto last = static_cast<std::int64_t>(points) - 1;
  out.offsets.reserve(detail::reserve_bound(cells, in.remaining(), in.binary() ? 8 : 4));
  out.connectivity.reserve(detail::reserve_bound(size, in.remaining(), in.binary() ? 4 : 2));
  std::int64_t used = 0;
  for (std::int64_t k = 0; k < cells; ++k) {
    std::int64_t n = 0;
    if (auto bad = in.integer(n, "cell size", 4, 0, size - used - 1)) return bad;
    used += 1 + n;
    for (std::int64_t i = 0; i < n; ++i) {
      std::int64_t index = 0;
      if (auto bad = in.integer(index, "point index", 4, 0, last)) return bad;
      out.connectivity.push_back(static_cast<std::int32_t>(index));
    }
    out.offsets.push_back(static_cast<std::int64_t>(out.connectivity.size()));
  }
  if (used != size) {
    return in.error_at_mark(size_at, "VTK CELLS claims " + std::to_string(size) +
                                         " values; its cells hold " + std::to_string(used));
  }
  in.leave_data();
  return std::nullopt;
}

// One VTK 5.1 array: `KEYWORD vtktypeint64|vtktypeint32`, then `count` values in [low, high].
std::optional<Diagnostic> read_array(FieldInput& in, std::string_view keyword, std::int64_t count,
                                     std::int64_t low, std::int64_t high,
                                     std::vector<std::int64_t>& out) {
  TextCursor& c = in.text();
  if (auto bad = expect_keyword(c, keyword)) return bad;
  std::string_view type;
  if (!c.next(type)) return c.error("VTK file ends before the array type");
  if (type != "vtktypeint64" && type != "vtktypeint32") {
    return c.error("VTK array type '" + std::string(type.substr(0, 20)) +
                   "'; expected vtktypeint64 or vtktypeint32");
  }
  const std::size_t width = type == "vtktypeint64" ? 8 : 4;
  in.enter_data();
  out.reserve(detail::reserve_bound(count, in.remaining(), in.binary() ? width : 2));
  for (std::int64_t k = 0; k < count; ++k) {
    std::int64_t v = 0;
    if (auto bad = in.integer(v, "array value", width, low, high)) return bad;
    out.push_back(v);
  }
  in.leave_data();
  return std::nullopt;
}

// CELLS #offsets #connectivity, then OFFSETS and CONNECTIVITY (VTK 5.1).
std::optional<Diagnostic> read_offset_cells(FieldInput& in, std::int64_t offsets, std::int64_t size,
                                            std::size_t points, Cells& out) {
  if (offsets < 1) return in.text().error("VTK 5.1 CELLS needs at least one offset");
  std::vector<std::int64_t> off;
  if (auto bad = read_array(in, "OFFSETS", offsets, 0, size, off)) return bad;
  if (off.front() != 0 || off.back() != size) {
    return in.text().error("VTK OFFSETS run from " + std::to_string(off.front()) + " to " +
                           std::to_string(off.back()) + "; expected 0 to " + std::to_string(size));
  }
  for (std::size_t k = 1; k < off.size(); ++k) {
    if (off[k] < off[k - 1]) {
      return in.text().error("VTK OFFSETS decrease at cell " + std::to_string(k - 1));
    }
  }
  std::vector<std::int64_t> conn;
  const auto last = static_cast<std::int64_t>(points) - 1;
  if (auto bad = read_array(in, "CONNECTIVITY", size, 0, last, conn)) return bad;
  out.offsets = std::move(off);
  out.connectivity.assign(conn.begin(), conn.end());
  return std::nullopt;
}

Result<Cells> read_cells(FieldInput& in, std::size_t points) {
  TextCursor& c = in.text();
  std::int64_t first = 0;
  std::int64_t second = 0;
  if (auto bad = c.integer(first, "cell count", 0, kMaxCells)) return *bad;
  if (auto bad = c.integer(second, "cell list size", 0, kMaxConnectivity)) return *bad;
  const std::size_t at = c.offset();
  std::string_view next;
  const bool offset_form = c.next(next) && next == "OFFSETS";
  c.seek(at);
  Cells cells;
  std::optional<Diagnostic> bad = offset_form
                                      ? read_offset_cells(in, first, second, points, cells)
                                      : read_classic_cells(in, first, second, points, cells);
  if (bad) return *bad;
  return cells;
}

// CELL_TYPES n (int32 in binary): the tets among the cells.
Result<std::vector<Tet>> read_types(FieldInput& in, const Cells& cells) {
  TextCursor& c = in.text();
  const auto count = static_cast<std::int64_t>(cells.offsets.size()) - 1;
  std::int64_t n = 0;
  if (auto bad = c.integer(n, "cell type count", 0, kMaxCells)) return *bad;
  if (n != count) {
    return c.error("VTK CELL_TYPES holds " + std::to_string(n) + " types for " +
                   std::to_string(count) + " cells");
  }
  in.enter_data();
  std::vector<Tet> tets;
  for (std::int64_t k = 0; k < n; ++k) {
    std::int64_t type = 0;
    if (auto bad = in.integer(type, "cell type", 4, 0, 255)) return *bad;
    if (type != kVtkTetra) continue;
    const auto begin = static_cast<std::size_t>(cells.offsets[static_cast<std::size_t>(k)]);
    const auto end = static_cast<std::size_t>(cells.offsets[static_cast<std::size_t>(k) + 1]);
    if (end - begin != 4) {
      return in.error("VTK cell " + std::to_string(k) + " is a tetrahedron (type 10) with " +
                      std::to_string(end - begin) + " points");
    }
    if (static_cast<std::int64_t>(tets.size()) >= detail::kMaxTets) {
      return in.error("more than " + std::to_string(detail::kMaxTets) + " tetrahedra");
    }
    tets.push_back({cells.connectivity[begin], cells.connectivity[begin + 1],
                    cells.connectivity[begin + 2], cells.connectivity[begin + 3]});
  }
  in.leave_data();
  return tets;
}

}  // namespace

Result<TetMesh> read_vtk(const std::string& path) {
  const Result<std::string> bytes = detail::read_tet_bytes(path);
  if (!bytes.ok()) return bytes.diagnostics().front();
  FieldInput in(path, bytes.value());
  if (auto bad = read_header(in)) return *bad;
  TextCursor& c = in.text();
  if (auto bad = c.expect("POINTS")) return *bad;
  Result<std::vector<Vec3>> points = read_points(in);
  if (!points.ok()) return points.diagnostics().front();
  if (auto bad = expect_keyword(c, "CELLS")) return *bad;
  const Result<Cells> cells = read_cells(in, points->size());
  if (!cells.ok()) return cells.diagnostics().front();
  if (auto bad = expect_keyword(c, "CELL_TYPES")) return *bad;
  Result<std::vector<Tet>> tets = read_types(in, cells.value());
  if (!tets.ok()) return tets.diagnostics().front();
  return TetMesh{std::move(points).value(), std::move(tets).value()};
}

}  // namespace softplan
