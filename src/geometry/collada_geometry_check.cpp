#include "geometry/collada_geometry_check.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace softplan::detail {
namespace {

constexpr std::size_t kNone = ~std::size_t{0};
constexpr std::uint64_t kSaturated = std::uint64_t{1} << 62;
constexpr std::uint64_t kMaxAccessorCount = std::numeric_limits<std::int32_t>::max();

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::optional<std::string_view> attribute(const XmlStartTag& tag, std::string_view name) {
  for (const XmlAttribute& a : tag.attributes) {
    if (a.name == name) return a.value;
  }
  return std::nullopt;
}

// A decimal integer without a sign (surrounding blanks allowed), saturated at kSaturated.
std::optional<std::uint64_t> parse_count(std::string_view text) {
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  std::uint64_t value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = std::min(value * 10 + static_cast<std::uint64_t>(c - '0'), kSaturated);
  }
  return value;
}

std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) {
  if (a == 0 || b == 0) return 0;
  return a > kSaturated / b ? kSaturated : a * b;
}

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

// The text of an element up to its first child or end tag.
std::string_view content_of(std::string_view text, const XmlStartTag& tag) {
  if (tag.self_closing) return {};
  const std::size_t lt = text.find('<', tag.end);
  return text.substr(tag.end, (lt == std::string_view::npos ? text.size() : lt) - tag.end);
}

// Calls visit(token, offset of the token in `text`) for each blank-separated token of
// text[begin, end), in order, until it returns a problem.
template <typename Visit>
std::optional<XmlProblem> for_each_token(std::string_view text, std::size_t begin, std::size_t end,
                                         Visit&& visit) {
  std::size_t i = begin;
  while (i < end) {
    while (i < end && is_space(text[i])) ++i;
    const std::size_t start = i;
    while (i < end && !is_space(text[i])) ++i;
    if (i > start) {
      if (auto bad = visit(text.substr(start, i - start), start)) return bad;
    }
  }
  return std::nullopt;
}

std::uint64_t count_tokens(std::string_view text, std::size_t begin, std::size_t end) {
  std::uint64_t n = 0;
  for_each_token(text, begin, end, [&](std::string_view, std::size_t) {
    ++n;
    return std::optional<XmlProblem>{};
  });
  return n;
}

// The integer attribute `name` of `tag` into `out` (left as it is when absent).
std::optional<XmlProblem> read_count(const XmlStartTag& tag, std::string_view name,
                                     std::uint64_t& out) {
  const auto value = attribute(tag, name);
  if (!value) return std::nullopt;
  const auto parsed = parse_count(*value);
  if (!parsed) {
    return XmlProblem{tag.offset, "<" + std::string(tag.name) + "> " + std::string(name) + "=\"" +
                                      std::string(*value) + "\" is not a non-negative integer"};
  }
  out = *parsed;
  return std::nullopt;
}

bool is_primitive_element(std::string_view name) {
  return name == "triangles" || name == "polylist" || name == "polygons" || name == "trifans" ||
         name == "tristrips" || name == "lines" || name == "linestrips";
}

bool ends_with(std::string_view text, std::string_view end) {
  return text.size() >= end.size() && text.substr(text.size() - end.size()) == end;
}

std::string_view id_of(std::string_view url) {
  return !url.empty() && url.front() == '#' ? url.substr(1) : std::string_view{};
}

// What a <p> of `kind` must hold, or nullopt when `n` indices fit it.
std::optional<std::string> length_problem(const ColladaPrimitives& p, std::uint64_t slots,
                                          std::uint64_t n) {
  const std::string per = " index slot" + std::string(slots == 1 ? "" : "s") + " per vertex";
  const std::string head =
      "<p> of <" + std::string(p.kind) + "> holds " + std::to_string(n) + " indices";
  auto exactly = [&](std::uint64_t vertices, const std::string& why) -> std::optional<std::string> {
    const std::uint64_t need = saturating_mul(vertices, slots);
    if (n == need) return std::nullopt;
    return head + "; it needs " + std::to_string(need) + " (" + why + " × " +
           std::to_string(slots) + per + ")";
  };
  if (p.kind == "triangles") {
    return exactly(saturating_mul(p.count, 3), "count " + std::to_string(p.count) + " × 3");
  }
  if (p.kind == "polylist") {
    return exactly(p.vcount_sum, "the sum " + std::to_string(p.vcount_sum) + " of <vcount>");
  }
  if (p.kind == "lines") return std::nullopt;  // Assimp takes the count from the list
  if (n % slots != 0) {
    return head + ", not a multiple of its " + std::to_string(slots) + per;
  }
  const std::uint64_t least = p.kind == "linestrips" ? 2 : 3;
  if (n / slots < least) {
    return head + ": " + std::to_string(n / slots) + " vertices, fewer than the " +
           std::to_string(least) + " one needs";
  }
  return std::nullopt;
}

}  // namespace

std::optional<XmlProblem> ColladaGeometry::open(const XmlStartTag& tag) {
  Kind kind = Kind::kOther;
  std::optional<XmlProblem> bad;
  const std::string_view name = tag.name;
  const std::string_view id = attribute(tag, "id").value_or(std::string_view{});
  if (name == "mesh") {
    kind = Kind::kMesh;
  } else if (name == "source") {
    kind = Kind::kSource;
    source_ = sources_.size();
    sources_.push_back({id, tag.offset, kNone});
    if (!id.empty()) source_ids_[id] = source_;
  } else if (ends_with(name, "_array")) {
    bad = open_array(tag);
  } else if (name == "accessor") {
    kind = Kind::kAccessor;
    bad = open_accessor(tag);
  } else if (name == "param" && accessor_ != kNone) {
    ++accessors_[accessor_].params;
  } else if (name == "vertices" && meshes_open_ > 0) {
    kind = Kind::kVertices;
    vertices_id_ = id;
    in_vertices_ = true;
    vertices_[id];
  } else if (name == "input") {
    bad = open_input(tag);
  } else if (meshes_open_ > 0 && is_primitive_element(name)) {
    kind = Kind::kPrimitives;
    bad = open_primitives(tag);
  } else if (name == "vcount" && primitive_ != kNone) {
    bad = open_vcount(tag);
  } else if (name == "p" && primitive_ != kNone) {
    const std::string_view content = content_of(text_, tag);
    primitives_[primitive_].lists.push_back({tag.offset, tag.end, tag.end + content.size()});
  }
  if (tag.self_closing) {
    leave(kind);
  } else {
    open_.push_back(kind);
    if (kind == Kind::kMesh) ++meshes_open_;
  }
  return bad;
}

void ColladaGeometry::close() {
  if (open_.empty()) return;
  const Kind kind = open_.back();
  open_.pop_back();
  if (kind == Kind::kMesh) --meshes_open_;
  leave(kind);
}

void ColladaGeometry::leave(Kind kind) {
  if (kind == Kind::kSource) source_ = kNone;
  if (kind == Kind::kAccessor) accessor_ = kNone;
  if (kind == Kind::kVertices) in_vertices_ = false;
  if (kind == Kind::kPrimitives) primitive_ = kNone;
}

std::optional<XmlProblem> ColladaGeometry::open_array(const XmlStartTag& tag) {
  std::uint64_t count = 0;
  if (auto bad = read_count(tag, "count", count)) return bad;
  const std::string_view content = content_of(text_, tag);
  const std::uint64_t values = count_tokens(text_, tag.end, tag.end + content.size());
  const std::string what = "<" + std::string(tag.name) + "> " +
                           quoted(attribute(tag, "id").value_or(std::string_view{}));
  if (count > kMaxColladaArrayValues) {
    return XmlProblem{tag.offset, what + " count " + std::to_string(count) +
                                      " is above the limit of " +
                                      std::to_string(kMaxColladaArrayValues) + " values"};
  }
  if (values != count) {
    return XmlProblem{tag.offset, what + " says count=\"" + std::to_string(count) +
                                      "\" but holds " + std::to_string(values) + " values"};
  }
  const auto id = attribute(tag, "id");
  if (id && !id->empty()) arrays_[*id] = {count, tag.name == "float_array"};
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::open_accessor(const XmlStartTag& tag) {
  ColladaAccessor a;
  a.array = attribute(tag, "source").value_or(std::string_view{});
  a.offset = tag.offset;
  if (auto bad = read_count(tag, "count", a.count)) return bad;
  if (auto bad = read_count(tag, "stride", a.stride)) return bad;
  if (auto bad = read_count(tag, "offset", a.start)) return bad;
  accessor_ = accessors_.size();
  // Assimp keeps the first accessor of a source's technique_common.
  if (source_ != kNone && sources_[source_].accessor == kNone) {
    sources_[source_].accessor = accessor_;
  }
  accessors_.push_back(a);
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::open_input(const XmlStartTag& tag) {
  ColladaInput input;
  input.semantic = attribute(tag, "semantic").value_or(std::string_view{});
  input.source = attribute(tag, "source").value_or(std::string_view{});
  input.offset = tag.offset;
  if (in_vertices_) {
    vertices_[vertices_id_].push_back(input);
  } else if (primitive_ != kNone) {
    if (auto bad = read_count(tag, "offset", input.index_offset)) return bad;
    if (input.index_offset >= kMaxColladaInputOffsets) {
      return XmlProblem{tag.offset, "<input> offset " + std::to_string(input.index_offset) +
                                        " is not below " + std::to_string(kMaxColladaInputOffsets)};
    }
    primitives_[primitive_].inputs.push_back(input);
  } else {
    return std::nullopt;
  }
  if (input.semantic == "POSITION") position_inputs_.push_back(input);
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::open_primitives(const XmlStartTag& tag) {
  ColladaPrimitives p;
  p.kind = tag.name;
  p.offset = tag.offset;
  if (auto bad = read_count(tag, "count", p.count)) return bad;
  primitive_ = primitives_.size();
  primitives_.push_back(std::move(p));
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::open_vcount(const XmlStartTag& tag) {
  ColladaPrimitives& p = primitives_[primitive_];
  if (p.kind != "polylist" || p.count == 0) return std::nullopt;  // Assimp reads it only there
  p.has_vcount = true;
  std::uint64_t values = 0;
  const std::string_view content = content_of(text_, tag);
  auto visit = [&](std::string_view token, std::size_t at) -> std::optional<XmlProblem> {
    const auto v = parse_count(token);
    ++values;
    if (v && *v >= 3) {
      p.vcount_sum = std::min(p.vcount_sum + *v, kSaturated);
      return std::nullopt;
    }
    const std::string where = " at position " + std::to_string(values - 1);
    if (!v) {
      return XmlProblem{
          at, "<vcount> value " + quoted(token) + where + " is not a non-negative integer"};
    }
    return XmlProblem{at, "<vcount> value " + std::to_string(*v) + where +
                              ": a polygon needs at least 3 vertices"};
  };
  if (auto bad = for_each_token(text_, tag.end, tag.end + content.size(), visit)) return bad;
  if (values != p.count) {
    return XmlProblem{tag.offset, "<vcount> holds " + std::to_string(values) +
                                      " values but its <polylist> has count=\"" +
                                      std::to_string(p.count) + "\""};
  }
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::check() const {
  for (const ColladaAccessor& a : accessors_) {
    if (auto bad = check_accessor(a)) return bad;
  }
  if (auto bad = check_position_sources()) return bad;
  VertexLimits vertex_limits;  // each <vertices> is read by many primitive elements
  for (const ColladaPrimitives& p : primitives_) {
    if (auto bad = check_primitives(p, vertex_limits)) return bad;
  }
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::check_accessor(const ColladaAccessor& a) const {
  const auto found = arrays_.find(id_of(a.array));
  if (found == arrays_.end()) {
    return XmlProblem{a.offset,
                      "<accessor> source " + quoted(a.array) + " names no array of this file"};
  }
  if (a.stride < 1 || a.stride < a.params) {
    return XmlProblem{
        a.offset,
        "<accessor> stride " + std::to_string(a.stride) + " is less than " +
            (a.stride < 1 ? std::string("1") : "its " + std::to_string(a.params) + " <param>s")};
  }
  if (a.count > kMaxAccessorCount) {
    return XmlProblem{a.offset,
                      "<accessor> count " + std::to_string(a.count) + " is beyond 2^31 - 1"};
  }
  const std::uint64_t need = std::min(a.start + saturating_mul(a.count, a.stride), kSaturated);
  if (need > found->second.count) {
    return XmlProblem{
        a.offset, "<accessor> count " + std::to_string(a.count) + " × stride " +
                      std::to_string(a.stride) +
                      (a.start > 0 ? " from offset " + std::to_string(a.start) : std::string()) +
                      " needs " + std::to_string(need) + " values, but " + quoted(id_of(a.array)) +
                      " holds " + std::to_string(found->second.count)};
  }
  return std::nullopt;
}

const ColladaAccessor* ColladaGeometry::accessor_of(std::string_view source_url) const {
  const auto found = source_ids_.find(id_of(source_url));
  if (found == source_ids_.end()) return nullptr;
  const std::size_t accessor = sources_[found->second].accessor;
  return accessor == kNone ? nullptr : &accessors_[accessor];
}

std::optional<XmlProblem> ColladaGeometry::check_position_sources() const {
  for (const ColladaInput& input : position_inputs_) {
    const auto found = source_ids_.find(id_of(input.source));
    if (found == source_ids_.end()) {
      return XmlProblem{input.offset, "POSITION <input> source " + quoted(input.source) +
                                          " names no <source> of this file"};
    }
    const ColladaSource& source = sources_[found->second];
    if (source.accessor == kNone) {
      return XmlProblem{source.offset, "<source> " + quoted(source.id) +
                                           " holds POSITION data but has no <accessor>"};
    }
  }
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::check_primitives(const ColladaPrimitives& p,
                                                            VertexLimits& vertex_limits) const {
  if (p.count == 0) return std::nullopt;  // Assimp reads no index of it
  const std::string element = "<" + std::string(p.kind) + ">";
  std::uint64_t slots = 1;
  const ColladaInput* vertex = nullptr;
  for (const ColladaInput& input : p.inputs) {
    slots = std::max(slots, input.index_offset + 1);
    if (input.semantic == "VERTEX") vertex = &input;
  }
  if (vertex == nullptr) return XmlProblem{p.offset, element + " has no VERTEX <input>"};
  if (vertices_.find(id_of(vertex->source)) == vertices_.end()) {
    return XmlProblem{vertex->offset, "VERTEX <input> source " + quoted(vertex->source) +
                                          " names no <vertices> of a <mesh> of this file"};
  }
  if (p.kind == "polylist" && !p.has_vcount) {
    return XmlProblem{p.offset, element + " has no <vcount>"};
  }
  std::vector<ColladaIndexLimit> limits(slots);
  if (auto bad = slot_limits(p, vertex_limits, limits)) return bad;
  for (const ColladaIndexList& list : p.lists) {
    const std::uint64_t n = count_tokens(text_, list.begin, list.end);
    if (auto why = length_problem(p, slots, n)) return XmlProblem{list.offset, *why};
    if (auto bad = check_indices(list, limits)) return bad;
  }
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::channel_limit(const std::vector<ColladaInput>& channels,
                                                         ColladaIndexLimit& limit) const {
  for (const ColladaInput& channel : channels) {
    const ColladaAccessor* accessor = accessor_of(channel.source);
    if (accessor == nullptr) continue;  // Assimp refuses an unresolved input itself
    const auto array = arrays_.find(id_of(accessor->array));
    if (array != arrays_.end() && !array->second.floats) {
      return XmlProblem{channel.offset, "<input> source " + quoted(channel.source) + " reads " +
                                            quoted(id_of(accessor->array)) +
                                            ", which is not a float_array"};
    }
    if (accessor->count < limit.count) {
      limit.count = accessor->count;
      limit.source = id_of(channel.source);
    }
  }
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::slot_limits(
    const ColladaPrimitives& p, VertexLimits& vertex_limits,
    std::vector<ColladaIndexLimit>& limits) const {
  for (const ColladaInput& input : p.inputs) {
    ColladaIndexLimit limit;
    limit.semantic = input.semantic;
    if (input.semantic == "VERTEX") {
      const auto cached = vertex_limits.find(id_of(input.source));
      if (cached != vertex_limits.end()) {
        limit = cached->second;
      } else {
        const auto found = vertices_.find(id_of(input.source));
        if (found == vertices_.end()) continue;  // Assimp refuses it itself
        if (auto bad = channel_limit(found->second, limit)) return bad;
        vertex_limits.emplace(id_of(input.source), limit);
      }
    } else if (auto bad = channel_limit({input}, limit)) {
      return bad;
    }
    ColladaIndexLimit& slot = limits[input.index_offset];
    if (limit.count < slot.count) slot = limit;
  }
  return std::nullopt;
}

std::optional<XmlProblem> ColladaGeometry::check_indices(
    const ColladaIndexList& list, const std::vector<ColladaIndexLimit>& limits) const {
  std::uint64_t position = 0;
  auto visit = [&](std::string_view token, std::size_t at) -> std::optional<XmlProblem> {
    const auto index = parse_count(token);
    const ColladaIndexLimit& limit = limits[position % limits.size()];
    ++position;
    if (index && *index < limit.count) return std::nullopt;
    const std::string where = " at position " + std::to_string(position - 1);
    if (!index) {
      return XmlProblem{at,
                        "<p> value " + quoted(token) + where + " is not a non-negative integer"};
    }
    const bool vertex = limit.semantic == "VERTEX";
    return XmlProblem{at, "<p> index " + std::string(token) + where + " is beyond the " +
                              std::to_string(limit.count) + (vertex ? " vertices" : " values") +
                              " of source " + quoted(limit.source) +
                              (vertex ? "" : " (" + std::string(limit.semantic) + " input)")};
  };
  return for_each_token(text_, list.begin, list.end, visit);
}

}  // namespace softplan::detail
