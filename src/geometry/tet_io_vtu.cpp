#include "geometry/tet_io_vtu.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "geometry/tet_io_text.hpp"
#include "geometry/text_position.hpp"
#include "geometry/text_scanner.hpp"

namespace softplan {
namespace {

using detail::ByteCursor;
using detail::TextCursor;

constexpr std::size_t kMaxDepth = 32;
constexpr std::int64_t kMaxCells = 4 * detail::kMaxTets;
constexpr double kVtkTetra = 10;

struct Attribute {
  std::string_view name;
  std::string_view value;
};

struct Element {
  std::string_view name;
  std::vector<Attribute> attributes;
  std::size_t offset = 0;       // of '<'
  std::size_t content = 0;      // past the start tag
  std::size_t content_end = 0;  // of the end tag's '<'
  std::string_view parent;

  [[nodiscard]] std::string_view attribute(std::string_view key) const {
    for (const Attribute& a : attributes) {
      if (a.name == key) return a.value;
    }
    return {};
  }
};

// What the scan keeps: the elements that matter, and where the appended data starts.
struct VtuFile {
  std::string path;
  std::string_view text;
  std::vector<Element> elements;                  // VTKFile, Piece, DataArrays (in file order)
  std::size_t appended = std::string_view::npos;  // past '_'
  std::string_view appended_encoding;

  [[nodiscard]] Diagnostic error(std::size_t offset, const std::string& message) const {
    const detail::TextPosition at = detail::position_of(text, offset);
    return make_error({path, at.line, at.column}, "", "VTU: " + message);
  }
};

// How a DataArray is named in messages: its Name, else its parent's ("Points").
std::string array_name(const Element& a) {
  const std::string_view name = a.attribute("Name");
  return std::string(name.empty() ? a.parent : name);
}

// Where an inline DataArray's data ends: at its end tag, or at a child element (VTK writes
// <InformationKey> children after the data).
std::size_t data_end(std::string_view text, const Element& a) {
  return std::min(a.content_end, text.find('<', a.content));
}

// An attribute's value as a whole number in [0, high].
bool attribute_count(std::string_view value, std::int64_t high, std::int64_t& out) {
  const auto [end, problem] = std::from_chars(value.data(), value.data() + value.size(), out);
  return !value.empty() && problem == std::errc() && end == value.data() + value.size() &&
         out >= 0 && out <= high;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The start tag at `lt` into `e`; past its '>' or npos when it is malformed.
std::size_t read_start_tag(std::string_view text, std::size_t lt, Element& e, bool& empty) {
  std::size_t i = lt + 1;
  while (i < text.size() && !is_space(text[i]) && text[i] != '>' && text[i] != '/') ++i;
  e.name = text.substr(lt + 1, i - lt - 1);
  e.offset = lt;
  for (;;) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i >= text.size()) return std::string_view::npos;
    if (text[i] == '>') return i + 1;
    if (text.substr(i, 2) == "/>") {
      empty = true;
      return i + 2;
    }
    const std::size_t name_start = i;
    while (i < text.size() && text[i] != '=' && !is_space(text[i]) && text[i] != '>') ++i;
    const std::string_view name = text.substr(name_start, i - name_start);
    while (i < text.size() && is_space(text[i])) ++i;
    if (i >= text.size() || text[i] != '=') return std::string_view::npos;
    ++i;
    while (i < text.size() && is_space(text[i])) ++i;
    if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) return std::string_view::npos;
    const std::size_t close = text.find(text[i], i + 1);
    if (close == std::string_view::npos) return std::string_view::npos;
    e.attributes.push_back({name, text.substr(i + 1, close - i - 1)});
    i = close + 1;
  }
}

// Past a comment, processing instruction or declaration at `lt`; `lt` for an element; npos when
// it never ends.
std::size_t skip_markup(std::string_view text, std::size_t lt) {
  const std::string_view rest = text.substr(lt);
  auto past = [&](std::string_view end) {
    const std::size_t found = text.find(end, lt + 2);
    return found == std::string_view::npos ? found : found + end.size();
  };
  if (rest.substr(0, 4) == "<!--") return past("-->");
  if (rest.substr(0, 2) == "<?") return past("?>");
  if (rest.substr(0, 2) == "<!") return past(">");
  return lt;
}

bool kept(std::string_view name) {
  return name == "VTKFile" || name == "Piece" || name == "DataArray";
}

std::optional<Diagnostic> scan(VtuFile& f) {
  std::vector<std::pair<std::string_view, std::size_t>> open;  // name, index in elements or npos
  std::size_t pos = 0;
  while ((pos = f.text.find('<', pos)) != std::string_view::npos) {
    const std::size_t lt = pos;
    pos = skip_markup(f.text, lt);
    if (pos == std::string_view::npos) return f.error(lt, "this markup never ends");
    if (pos != lt) continue;
    if (f.text.substr(lt, 2) == "</") {
      const std::size_t gt = f.text.find('>', lt);
      if (gt == std::string_view::npos) return f.error(lt, "this end tag never ends");
      std::string_view name = f.text.substr(lt + 2, gt - lt - 2);
      while (!name.empty() && is_space(name.back())) name.remove_suffix(1);
      if (open.empty() || open.back().first != name) {
        return f.error(lt, "end tag </" + std::string(name.substr(0, 40)) +
                               "> does not close the open element");
      }
      if (open.back().second != std::string_view::npos) {
        f.elements[open.back().second].content_end = lt;
      }
      open.pop_back();
      pos = gt + 1;
      continue;
    }
    Element e;
    bool empty = false;
    pos = read_start_tag(f.text, lt, e, empty);
    if (pos == std::string_view::npos) return f.error(lt, "a malformed tag");
    e.content = e.content_end = pos;
    e.parent = open.empty() ? std::string_view{} : open.back().first;
    if (e.name == "AppendedData") {
      const std::size_t underscore = f.text.find('_', pos);
      if (underscore == std::string_view::npos) {
        return f.error(lt, "<AppendedData> holds no '_' before its data");
      }
      f.appended = underscore + 1;
      f.appended_encoding = e.attribute("encoding");
      return std::nullopt;  // raw data follows: the scan ends here
    }
    std::size_t index = std::string_view::npos;
    if (kept(e.name)) {
      index = f.elements.size();
      f.elements.push_back(e);
    }
    if (!empty) {
      if (open.size() >= kMaxDepth) return f.error(lt, "XML nested too deeply");
      open.emplace_back(e.name, index);
    }
  }
  if (!open.empty()) {
    return f.error(f.text.size(), "the file ends inside <" + std::string(open.back().first) + ">");
  }
  return std::nullopt;
}

struct Layout {
  bool big_endian = false;
  std::size_t header_bytes = 4;  // UInt32 or UInt64 byte counts
};

std::size_t type_width(std::string_view type) {
  if (type == "Int8" || type == "UInt8") return 1;
  if (type == "Int16" || type == "UInt16") return 2;
  if (type == "Int32" || type == "UInt32" || type == "Float32") return 4;
  if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
  return 0;
}

// `count` values of a binary array at `bytes` (the data after its byte-count header).
std::optional<Diagnostic> convert(const VtuFile& f, const Element& a, std::string_view bytes,
                                  std::size_t at, const Layout& layout, std::size_t count,
                                  std::vector<double>& out) {
  const std::string_view type = a.attribute("type");
  const std::size_t width = type_width(type);
  ByteCursor c(f.path, bytes, at, layout.big_endian);
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    double v = 0.0;
    std::optional<Diagnostic> bad;
    if (type.front() == 'F') {
      bad = c.coordinate(v, width, "coordinate");
    } else if (type.front() == 'U') {
      std::uint64_t u = 0;
      bad = c.unsigned_int(u, width, "value");
      v = static_cast<double>(u);
    } else {
      std::int64_t s = 0;
      bad = c.signed_int(s, width, "value");
      v = static_cast<double>(s);
    }
    if (bad) {
      return f.error(a.offset, "DataArray '" + array_name(a) + "': " + bad->message);
    }
    out.push_back(v);
  }
  return std::nullopt;
}

// The byte-count header at `bytes[at]`, which must announce exactly `want` bytes.
std::optional<Diagnostic> check_byte_count(const VtuFile& f, const Element& a,
                                           std::string_view bytes, std::size_t at,
                                           const Layout& layout, std::size_t want) {
  ByteCursor c(f.path, bytes, at, layout.big_endian);
  std::uint64_t n = 0;
  if (auto bad = c.unsigned_int(n, layout.header_bytes, "the byte-count header")) {
    return f.error(a.offset, bad->message);
  }
  if (n != want) {
    return f.error(a.offset, "DataArray '" + array_name(a) + "' announces " + std::to_string(n) +
                                 " bytes; its counts need " + std::to_string(want));
  }
  if (bytes.size() - c.offset() < want) {
    return f.error(a.offset, "DataArray '" + array_name(a) + "': the data ends before its " +
                                 std::to_string(want) + " bytes");
  }
  return std::nullopt;
}

// Base64 from `from` (inline content or appended data) holding header + `count` values.
std::optional<Diagnostic> read_base64(const VtuFile& f, const Element& a, std::string_view text,
                                      std::size_t from, const Layout& layout, std::size_t count,
                                      std::vector<double>& out) {
  const std::size_t want = count * type_width(a.attribute("type"));
  if (want > text.size()) {
    return f.error(a.offset, "DataArray '" + array_name(a) + "' needs " + std::to_string(want) +
                                 " bytes; the file is smaller");
  }
  std::vector<std::uint8_t> bytes;
  std::size_t pos = from;
  if (auto bad = detail::decode_base64(text, pos, layout.header_bytes, bytes)) {
    return f.error(*bad, "a character that is not base64");
  }
  const std::string_view header(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (bytes.size() < layout.header_bytes) return f.error(a.offset, "base64 data ends early");
  ByteCursor c(f.path, header, 0, layout.big_endian);
  std::uint64_t n = 0;
  (void)c.unsigned_int(n, layout.header_bytes, "the byte-count header");
  if (n != want) {
    return f.error(a.offset, "DataArray '" + array_name(a) + "' announces " + std::to_string(n) +
                                 " bytes; its counts need " + std::to_string(want));
  }
  if (auto bad = detail::decode_base64(text, pos, layout.header_bytes + want, bytes)) {
    return f.error(*bad, "a character that is not base64");
  }
  if (bytes.size() < layout.header_bytes + want) {
    return f.error(a.offset, "DataArray '" + array_name(a) + "': the base64 data ends before its " +
                                 std::to_string(want) + " bytes");
  }
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return convert(f, a, all, layout.header_bytes, layout, count, out);
}

std::optional<Diagnostic> read_ascii(const VtuFile& f, const Element& a, std::size_t count,
                                     std::vector<double>& out) {
  const std::string_view content = f.text.substr(0, data_end(f.text, a));
  TextCursor c(f.path, content, false);
  c.seek(a.content);
  out.reserve(std::min(count, (content.size() - a.content) / 2 + 1));
  for (std::size_t k = 0; k < count; ++k) {
    double v = 0.0;
    if (auto bad = c.coordinate(v, "DataArray '" + array_name(a) + "' value")) {
      return bad;
    }
    out.push_back(v);
  }
  std::string_view extra;
  if (c.next(extra)) {
    return c.error("DataArray '" + array_name(a) + "' holds more than " + std::to_string(count) +
                   " values");
  }
  return std::nullopt;
}

std::optional<Diagnostic> read_appended(const VtuFile& f, const Element& a, const Layout& layout,
                                        std::size_t count, std::vector<double>& out) {
  if (f.appended == std::string_view::npos) {
    return f.error(a.offset, "format=\"appended\" but the file has no <AppendedData>");
  }
  std::int64_t offset = 0;
  if (!attribute_count(a.attribute("offset"), static_cast<std::int64_t>(f.text.size() - f.appended),
                       offset)) {
    return f.error(a.offset, "DataArray '" + array_name(a) + "' has no usable offset attribute");
  }
  const std::size_t at = f.appended + static_cast<std::size_t>(offset);
  if (f.appended_encoding == "base64") return read_base64(f, a, f.text, at, layout, count, out);
  if (f.appended_encoding != "raw") {
    return f.error(a.offset, "AppendedData encoding '" + std::string(f.appended_encoding) +
                                 "'; expected raw or base64");
  }
  const std::size_t want = count * type_width(a.attribute("type"));
  if (auto bad = check_byte_count(f, a, f.text, at, layout, want)) return bad;
  return convert(f, a, f.text, at + layout.header_bytes, layout, count, out);
}

// The `count` values of a DataArray, as doubles (the integers of a mesh are far below 2^53).
std::optional<Diagnostic> read_values(const VtuFile& f, const Element& a, const Layout& layout,
                                      std::size_t count, std::vector<double>& out) {
  const std::string_view type = a.attribute("type");
  if (type_width(type) == 0) {
    return f.error(a.offset, "DataArray type '" + std::string(type.substr(0, 20)) +
                                 "' is not read (Int8..UInt64, Float32, Float64)");
  }
  const std::string_view format = a.attribute("format");
  if (format == "ascii") return read_ascii(f, a, count, out);
  if (format == "binary")
    return read_base64(f, a, f.text.substr(0, data_end(f.text, a)), a.content, layout, count, out);
  if (format == "appended") return read_appended(f, a, layout, count, out);
  return f.error(a.offset, "DataArray format '" + std::string(format.substr(0, 20)) +
                               "'; expected ascii, binary or appended");
}

}  // namespace

namespace {

const Element* find_array(const VtuFile& f, std::string_view parent_kind, std::string_view name) {
  for (const Element& e : f.elements) {
    if (e.name != "DataArray") continue;
    if (parent_kind == "Points" && e.parent == "Points") return &e;
    if (e.parent == parent_kind && e.attribute("Name") == name) return &e;
  }
  return nullptr;
}

Result<Layout> read_file_attributes(const VtuFile& f) {
  if (f.elements.empty() || f.elements.front().name != "VTKFile") {
    return f.error(0, "not a VTK XML file (no <VTKFile>)");
  }
  const Element& root = f.elements.front();
  if (root.attribute("type") != "UnstructuredGrid") {
    return f.error(root.offset, "VTKFile type '" + std::string(root.attribute("type")) +
                                    "'; expected UnstructuredGrid");
  }
  if (!root.attribute("compressor").empty()) {
    return f.error(root.offset, "compressed VTU (compressor=\"" +
                                    std::string(root.attribute("compressor")) +
                                    "\") is not read; write it without compression (meshio: "
                                    "compression=None)");
  }
  Layout layout;
  const std::string_view order = root.attribute("byte_order");
  if (order == "BigEndian") {
    layout.big_endian = true;
  } else if (!order.empty() && order != "LittleEndian") {
    return f.error(root.offset, "byte_order '" + std::string(order) + "'");
  }
  const std::string_view header = root.attribute("header_type");
  if (header == "UInt64") {
    layout.header_bytes = 8;
  } else if (!header.empty() && header != "UInt32") {
    return f.error(root.offset,
                   "header_type '" + std::string(header) + "'; expected UInt32 or UInt64");
  }
  return layout;
}

struct PieceCounts {
  std::int64_t points = 0;
  std::int64_t cells = 0;
  std::size_t offset = 0;
};

Result<PieceCounts> read_piece(const VtuFile& f) {
  const Element* piece = nullptr;
  for (const Element& e : f.elements) {
    if (e.name != "Piece") continue;
    if (piece != nullptr) return f.error(e.offset, "more than one <Piece> (not read)");
    piece = &e;
  }
  if (piece == nullptr) return f.error(0, "no <Piece> element");
  PieceCounts counts;
  counts.offset = piece->offset;
  auto count = [&](const char* key, std::int64_t high, std::int64_t& out) {
    const std::string_view v = piece->attribute(key);
    if (!attribute_count(v, high, out)) {
      return std::optional<Diagnostic>(f.error(
          piece->offset, std::string(key) + " '" + std::string(v.substr(0, 20)) +
                             "' is not a whole number in [0, " + std::to_string(high) + "]"));
    }
    return std::optional<Diagnostic>();
  };
  if (auto bad = count("NumberOfPoints", detail::kMaxTetVertices, counts.points)) return *bad;
  if (auto bad = count("NumberOfCells", kMaxCells, counts.cells)) return *bad;
  return counts;
}

Result<std::vector<Vec3>> read_points(const VtuFile& f, const Layout& layout,
                                      const PieceCounts& counts) {
  const Element* a = find_array(f, "Points", "");
  if (a == nullptr) return f.error(counts.offset, "no <Points> DataArray");
  const std::string_view components = a->attribute("NumberOfComponents");
  if (components != "3") {
    return f.error(a->offset, "Points DataArray has NumberOfComponents '" +
                                  std::string(components) + "'; expected 3");
  }
  std::vector<double> values;
  if (auto bad = read_values(f, *a, layout, 3 * static_cast<std::size_t>(counts.points), values)) {
    return *bad;
  }
  std::vector<Vec3> points(static_cast<std::size_t>(counts.points));
  for (std::size_t k = 0; k < points.size(); ++k) {
    points[k] = {values[3 * k], values[3 * k + 1], values[3 * k + 2]};
  }
  return points;
}

// A Cells array's values, each a whole number in [low, high].
Result<std::vector<double>> read_integers(const VtuFile& f, const Layout& layout, const char* name,
                                          std::size_t count, double low, double high) {
  const Element* a = find_array(f, "Cells", name);
  if (a == nullptr) return f.error(0, std::string("no <Cells> DataArray named '") + name + "'");
  std::vector<double> values;
  if (auto bad = read_values(f, *a, layout, count, values)) return *bad;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (values[k] != std::floor(values[k]) || values[k] < low || values[k] > high) {
      return f.error(a->offset, std::string("DataArray '") + name + "' value " + std::to_string(k) +
                                    " (" + std::to_string(values[k]) +
                                    ") is not a whole number in [" + detail::format_count(low) +
                                    ", " + detail::format_count(high) + "]");
    }
  }
  return values;
}

Result<std::vector<Tet>> read_cells(const VtuFile& f, const Layout& layout,
                                    const PieceCounts& counts) {
  const auto cells = static_cast<std::size_t>(counts.cells);
  const double max_connectivity = 40.0 * static_cast<double>(detail::kMaxTets);
  const Result<std::vector<double>> offsets =
      read_integers(f, layout, "offsets", cells, 0, max_connectivity);
  if (!offsets.ok()) return offsets.diagnostics().front();
  for (std::size_t k = 1; k < cells; ++k) {
    if (offsets.value()[k] < offsets.value()[k - 1]) {
      return f.error(counts.offset, "offsets decrease at cell " + std::to_string(k));
    }
  }
  const std::size_t size = cells == 0 ? 0 : static_cast<std::size_t>(offsets.value().back());
  const Result<std::vector<double>> connectivity =
      read_integers(f, layout, "connectivity", size, 0, static_cast<double>(counts.points - 1));
  if (!connectivity.ok()) return connectivity.diagnostics().front();
  const Result<std::vector<double>> types = read_integers(f, layout, "types", cells, 0, 255);
  if (!types.ok()) return types.diagnostics().front();
  std::vector<Tet> tets;
  for (std::size_t k = 0; k < cells; ++k) {
    if (types.value()[k] != kVtkTetra) continue;
    const auto begin = k == 0 ? std::size_t{0} : static_cast<std::size_t>(offsets.value()[k - 1]);
    const auto end = static_cast<std::size_t>(offsets.value()[k]);
    if (end - begin != 4) {
      return f.error(counts.offset, "cell " + std::to_string(k) +
                                        " is a tetrahedron (type 10) with " +
                                        std::to_string(end - begin) + " points");
    }
    const auto& c = connectivity.value();
    tets.push_back({static_cast<std::int32_t>(c[begin]), static_cast<std::int32_t>(c[begin + 1]),
                    static_cast<std::int32_t>(c[begin + 2]),
                    static_cast<std::int32_t>(c[begin + 3])});
  }
  if (tets.size() > static_cast<std::size_t>(detail::kMaxTets)) {
    return f.error(counts.offset, "more than " + std::to_string(detail::kMaxTets) + " tetrahedra");
  }
  return tets;
}

}  // namespace

Result<TetMesh> read_vtu(const std::string& path) {
  const Result<std::string> bytes = detail::read_tet_bytes(path);
  if (!bytes.ok()) return bytes.diagnostics().front();
  VtuFile f{path, bytes.value(), {}, std::string_view::npos, {}};
  if (auto bad = scan(f)) return *bad;
  const Result<Layout> layout = read_file_attributes(f);
  if (!layout.ok()) return layout.diagnostics().front();
  const Result<PieceCounts> counts = read_piece(f);
  if (!counts.ok()) return counts.diagnostics().front();
  Result<std::vector<Vec3>> points = read_points(f, layout.value(), counts.value());
  if (!points.ok()) return points.diagnostics().front();
  Result<std::vector<Tet>> tets = read_cells(f, layout.value(), counts.value());
  if (!tets.ok()) return tets.diagnostics().front();
  return TetMesh{std::move(points).value(), std::move(tets).value()};
}

}  // namespace softplan
