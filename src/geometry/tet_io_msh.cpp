#include "geometry/tet_io_msh.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "geometry/tet_io_text.hpp"

namespace softplan {
namespace {

using detail::ByteCursor;
using detail::FieldInput;
using detail::TextCursor;

constexpr std::int64_t kMaxTag = std::int64_t{1} << 62U;
constexpr std::size_t kIntBytes = 4;

// Nodes per element of the MSH element types 1 to 31 (Gmsh's numbering; 0: not a type).
constexpr std::array<int, 32> kNodesPerType{0,  2,  3,  4,  4, 8, 6,  5,  3,  6, 9,
                                            10, 27, 18, 14, 1, 8, 20, 15, 13, 9, 10,
                                            12, 15, 15, 21, 4, 5, 6,  20, 35, 56};
constexpr int kTet4 = 4;

std::optional<Diagnostic> read_format(FieldInput& in) {
  TextCursor& c = in.text();
  if (auto bad = c.expect("$MeshFormat")) return c.error("not a Gmsh .msh file (no $MeshFormat)");
  std::string_view version;
  if (!c.next(version)) return c.error("the file ends inside $MeshFormat");
  if (version != "4.1") {
    return c.error("MSH version '" + std::string(version.substr(0, 20)) +
                   "' is not read; write version 4.1 (gmsh -format msh4)");
  }
  std::int64_t file_type = 0;
  std::int64_t data_size = 0;
  if (auto bad = c.integer(file_type, "MSH file type", 0, 1)) return bad;
  if (auto bad = c.integer(data_size, "MSH data size", 4, 8)) return bad;
  if (data_size != 4 && data_size != 8) return c.error("MSH data size must be 4 or 8");
  if (file_type == 1) {
    c.skip_line();
    ByteCursor marker(c.path(), c.text(), c.offset(), false);
    std::uint64_t one = 0;
    if (auto bad = marker.unsigned_int(one, kIntBytes, "the endianness marker")) return bad;
    if (one != 1 && one != 0x01000000U) {
      return marker.error_at(c.offset(),
                             "MSH endianness marker is " + std::to_string(one) + ", not the int 1");
    }
    in.set_binary(one != 1, static_cast<std::size_t>(data_size));
    c.seek(marker.offset());
  }
  return c.expect("$EndMeshFormat");
}

struct Nodes {
  std::vector<Vec3> vertices;
  std::unordered_map<std::int64_t, std::int32_t> index_of_tag;
};

// One entity block of $Nodes: its tags, then its coordinates (and parametric ones, skipped).
std::optional<Diagnostic> read_node_block(FieldInput& in, std::int64_t total, Nodes& nodes) {
  const std::size_t st = in.size_t_bytes();
  std::int64_t dim = 0;
  std::int64_t entity = 0;
  std::int64_t parametric = 0;
  std::int64_t count = 0;
  if (auto bad = in.integer(dim, "entity dimension", kIntBytes, 0, 3)) return bad;
  if (auto bad = in.integer(entity, "entity tag", kIntBytes, -kMaxTag, kMaxTag)) return bad;
  if (auto bad = in.integer(parametric, "parametric flag", kIntBytes, 0, 1)) return bad;
  const auto left = total - static_cast<std::int64_t>(nodes.vertices.size());
  if (auto bad = in.integer(count, "nodes in the block", st, 0, left)) return bad;
  const std::size_t first = nodes.vertices.size();
  for (std::int64_t k = 0; k < count; ++k) {
    std::int64_t tag = 0;
    if (auto bad = in.integer(tag, "node tag", st, 1, kMaxTag)) return bad;
    const auto index = static_cast<std::int32_t>(nodes.vertices.size());
    if (!nodes.index_of_tag.emplace(tag, index).second) {
      return in.error("node tag " + std::to_string(tag) + " appears twice");
    }
    nodes.vertices.emplace_back();
  }
  const std::int64_t extra = parametric != 0 ? dim : 0;
  for (std::int64_t k = 0; k < count; ++k) {
    Vec3& v = nodes.vertices[first + static_cast<std::size_t>(k)];
    if (auto bad = in.coordinate(v.x, 8)) return bad;
    if (auto bad = in.coordinate(v.y, 8)) return bad;
    if (auto bad = in.coordinate(v.z, 8)) return bad;
    double ignored = 0.0;
    for (std::int64_t p = 0; p < extra; ++p) {
      if (auto bad = in.coordinate(ignored, 8)) return bad;
    }
  }
  return std::nullopt;
}

std::optional<Diagnostic> read_nodes(FieldInput& in, Nodes& nodes) {
  in.enter_data();
  const std::size_t st = in.size_t_bytes();
  std::int64_t blocks = 0;
  std::int64_t total = 0;
  std::int64_t min_tag = 0;
  std::int64_t max_tag = 0;
  if (auto bad = in.integer(blocks, "node block count", st, 0, detail::kMaxTetVertices)) return bad;
  if (auto bad = in.integer(total, "node count", st, 0, detail::kMaxTetVertices)) return bad;
  const std::size_t total_at = in.mark();
  if (auto bad = in.integer(min_tag, "smallest node tag", st, 0, kMaxTag)) return bad;
  if (auto bad = in.integer(max_tag, "largest node tag", st, 0, kMaxTag)) return bad;
  // A node takes at least a tag and three coordinates: 8 text bytes, 3·8 + 4 binary ones.
  const std::size_t reserve = detail::reserve_bound(total, in.remaining(), in.binary() ? 28 : 8);
  nodes.vertices.reserve(reserve);
  nodes.index_of_tag.reserve(reserve);
  for (std::int64_t b = 0; b < blocks; ++b) {
    if (auto bad = read_node_block(in, total, nodes)) return bad;
  }
  if (static_cast<std::int64_t>(nodes.vertices.size()) != total) {
    return in.error_at_mark(total_at, "$Nodes claims " + std::to_string(total) +
                                          " nodes; its blocks hold " +
                                          std::to_string(nodes.vertices.size()));
  }
  in.leave_data();
  return in.text().expect("$EndNodes");
}

// One entity block of $Elements; tets (type 4) go to `tets`, other types are read and dropped.
std::optional<Diagnostic> read_element_block(FieldInput& in, std::int64_t left, const Nodes& nodes,
                                             std::vector<Tet>& tets, std::int64_t& read) {
  const std::size_t st = in.size_t_bytes();
  std::int64_t dim = 0;
  std::int64_t entity = 0;
  std::int64_t type = 0;
  std::int64_t count = 0;
  if (auto bad = in.integer(dim, "entity dimension", kIntBytes, 0, 3)) return bad;
  if (auto bad = in.integer(entity, "entity tag", kIntBytes, -kMaxTag, kMaxTag)) return bad;
  if (auto bad = in.integer(type, "element type", kIntBytes, 1, 1000)) return bad;
  if (type >= static_cast<std::int64_t>(kNodesPerType.size())) {
    return in.error("MSH element type " + std::to_string(type) + " is not known to this reader");
  }
  if (auto bad = in.integer(count, "elements in the block", st, 0, left)) return bad;
  const auto per = static_cast<std::size_t>(kNodesPerType[static_cast<std::size_t>(type)]);
  if (in.binary() && static_cast<std::size_t>(count) > in.remaining() / ((per + 1) * st)) {
    return in.error("MSH element block claims " + std::to_string(count) +
                    " elements; the file ends before them");
  }
  for (std::int64_t k = 0; k < count; ++k) {
    std::int64_t tag = 0;
    if (auto bad = in.integer(tag, "element tag", st, 1, kMaxTag)) return bad;
    Tet tet{};
    for (std::size_t n = 0; n < per; ++n) {
      std::int64_t node = 0;
      if (auto bad = in.integer(node, "element node tag", st, 1, kMaxTag)) return bad;
      if (type != kTet4) continue;
      const auto found = nodes.index_of_tag.find(node);
      if (found == nodes.index_of_tag.end()) {
        return in.error("element " + std::to_string(tag) + " names node tag " +
                        std::to_string(node) + ", which $Nodes does not hold");
      }
      tet[n] = found->second;
    }
    if (type == kTet4) {
      if (static_cast<std::int64_t>(tets.size()) >= detail::kMaxTets) {
        return in.error("more than " + std::to_string(detail::kMaxTets) + " tetrahedra");
      }
      tets.push_back(tet);
    }
  }
  read += count;
  return std::nullopt;
}

std::optional<Diagnostic> read_elements(FieldInput& in, const Nodes& nodes,
                                        std::vector<Tet>& tets) {
  in.enter_data();
  const std::size_t st = in.size_t_bytes();
  std::int64_t blocks = 0;
  std::int64_t total = 0;
  std::int64_t min_tag = 0;
  std::int64_t max_tag = 0;
  const std::int64_t cap = 4 * detail::kMaxTets;
  if (auto bad = in.integer(blocks, "element block count", st, 0, cap)) return bad;
  if (auto bad = in.integer(total, "element count", st, 0, cap)) return bad;
  const std::size_t total_at = in.mark();
  if (auto bad = in.integer(min_tag, "smallest element tag", st, 0, kMaxTag)) return bad;
  if (auto bad = in.integer(max_tag, "largest element tag", st, 0, kMaxTag)) return bad;
  tets.reserve(detail::reserve_bound(total, in.remaining(), in.binary() ? 5 * st : 10));
  std::int64_t read = 0;
  for (std::int64_t b = 0; b < blocks; ++b) {
    if (auto bad = read_element_block(in, total - read, nodes, tets, read)) return bad;
  }
  if (read != total) {
    return in.error_at_mark(total_at, "$Elements claims " + std::to_string(total) +
                                          " elements; its blocks hold " + std::to_string(read));
  }
  in.leave_data();
  return in.text().expect("$EndElements");
}

// Past the $End line of the section `name` ("$Entities"); binary sections are skipped by
// searching for that line (its 13-odd bytes are not a plausible run of binary values).
std::optional<Diagnostic> skip_section(TextCursor& c, std::string_view name) {
  const std::string end = "\n$End" + std::string(name.substr(1));
  const std::size_t found = c.text().find(end, c.offset());
  if (found == std::string_view::npos) {
    return c.error("section " + std::string(name) + " has no " + end.substr(1) + " line");
  }
  c.seek(found + end.size());
  return std::nullopt;
}

}  // namespace

Result<TetMesh> read_msh(const std::string& path) {
  const Result<std::string> bytes = detail::read_tet_bytes(path);
  if (!bytes.ok()) return bytes.diagnostics().front();
  FieldInput in(path, bytes.value());
  if (auto bad = read_format(in)) return *bad;
  Nodes nodes;
  std::vector<Tet> tets;
  bool have_nodes = false;
  bool have_elements = false;
  TextCursor& c = in.text();
  std::string_view section;
  while (c.next(section)) {
    if (section.front() != '$') {
      return c.error("expected a $Section line, found '" + std::string(section.substr(0, 40)) +
                     "'");
    }
    std::optional<Diagnostic> bad;
    if (section == "$Nodes") {
      if (have_nodes) return c.error("a second $Nodes section");
      bad = read_nodes(in, nodes);
      have_nodes = true;
    } else if (section == "$Elements") {
      if (!have_nodes) return c.error("$Elements before $Nodes");
      if (have_elements) return c.error("a second $Elements section");
      bad = read_elements(in, nodes, tets);
      have_elements = true;
    } else {
      bad = skip_section(c, section);
    }
    if (bad) return *bad;
  }
  if (!have_nodes || !have_elements) {
    return make_error({path, 0, 0}, "", "Gmsh file has no $Nodes or no $Elements section");
  }
  return TetMesh{std::move(nodes.vertices), std::move(tets)};
}

}  // namespace softplan
