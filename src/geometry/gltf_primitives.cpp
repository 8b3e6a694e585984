#include "geometry/gltf_primitives.hpp"

// GCC 12 reports a null dereference inside nlohmann/json when its iterators' operator* is
// inlined here (a -Wnull-dereference false positive: every dereferenced iterator was compared
// with end() first). The diagnostic is located in the header, so it is turned off before it.
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace softplan::detail {
namespace {

using nlohmann::json;

// Far beyond any real file, small enough that offset + stride · count cannot overflow 64 bits.
constexpr std::uint64_t kMaxNumber = std::uint64_t{1} << 40U;
constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 32U;
constexpr std::uint64_t kChunkElements = 1 << 16;  // indices read at a time

// A whole number member in [0, limit]; `fallback` when absent; nullopt (and `problem`) otherwise.
std::optional<std::uint64_t> number(const json& object, const char* key, std::string& problem,
                                    std::optional<std::uint64_t> fallback = std::nullopt,
                                    std::uint64_t limit = kMaxNumber) {
  const auto found = object.find(key);
  if (found == object.end()) {
    if (!fallback) problem = std::string("has no ") + key;
    return fallback;
  }
  if (!found->is_number_unsigned() || found->get<std::uint64_t>() > limit) {
    problem = std::string(key) + " is not a whole number up to " + std::to_string(limit);
    return std::nullopt;
  }
  return found->get<std::uint64_t>();
}

const json* element(const json& doc, const char* array, std::uint64_t index) {
  const auto found = doc.find(array);
  if (found == doc.end() || !found->is_array() || index >= found->size()) return nullptr;
  const json& e = (*found)[index];
  return e.is_object() ? &e : nullptr;
}

std::uint64_t component_bytes(std::uint64_t type) {
  switch (type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    case 5125:
    case 5126:
      return 4;
    default:
      return 0;
  }
}

std::uint64_t components(const json& accessor) {
  const auto type = accessor.find("type");
  if (type == accessor.end() || !type->is_string()) return 0;
  const std::string& t = type->get_ref<const std::string&>();
  if (t == "SCALAR") return 1;
  if (t == "VEC2") return 2;
  if (t == "VEC3") return 3;
  if (t == "VEC4" || t == "MAT2") return 4;
  if (t == "MAT3") return 9;
  if (t == "MAT4") return 16;
  return 0;
}

// Where an accessor's (or a sparse block's) elements lie: `count` elements of `element` bytes,
// `stride` apart, from byte `offset` of buffer `buffer`; none (all zero) without a buffer view.
struct Layout {
  bool zeros = true;
  std::uint64_t buffer = 0;
  std::uint64_t offset = 0;
  std::uint64_t stride = 0;
  std::uint64_t element = 0;
  std::uint64_t count = 0;
};

// The layout of `count` elements of `element` bytes at `offset` in buffer view `view`, checked to
// fit the view and the view its buffer; the problem otherwise.
std::optional<std::string> place(const json& doc, GltfBuffers& buffers, std::uint64_t view,
                                 std::uint64_t offset, Layout& layout) {
  const std::string name = "bufferViews[" + std::to_string(view) + "]";
  const json* v = element(doc, "bufferViews", view);
  if (v == nullptr) return name + " does not exist";
  std::string problem;
  const auto buffer = number(*v, "buffer", problem);
  const auto view_offset = number(*v, "byteOffset", problem, 0);
  const auto view_length = number(*v, "byteLength", problem);
  const auto stride = number(*v, "byteStride", problem, layout.element, 255);
  if (!buffer || !view_offset || !view_length || !stride) return name + " " + problem;
  std::uint64_t buffer_length = 0;
  if (std::optional<std::string> bad = buffers.byte_length(*buffer, buffer_length)) return bad;
  if (*view_offset + *view_length > buffer_length) {
    return name + " (bytes " + std::to_string(*view_offset) + ".." +
           std::to_string(*view_offset + *view_length) + ") runs past buffer " +
           std::to_string(*buffer) + " (" + std::to_string(buffer_length) + " bytes)";
  }
  layout.zeros = false;
  layout.buffer = *buffer;
  layout.offset = *view_offset + offset;
  layout.stride = std::max(*stride, layout.element);
  const std::uint64_t needed =
      layout.count == 0 ? 0 : offset + layout.stride * (layout.count - 1) + layout.element;
  if (needed > *view_length) {
    return std::to_string(layout.count) + " elements of " + std::to_string(layout.element) +
           " bytes from byte " + std::to_string(offset) + " need " + std::to_string(needed) +
           " bytes; " + name + " has " + std::to_string(*view_length);
  }
  return std::nullopt;
}

// The first element of `layout` (read as unsigned integers) that is not below `limit`:
// its position and value.
struct Found {
  std::uint64_t position = 0;
  std::uint64_t value = 0;
};

std::optional<std::string> first_at_or_above(GltfBuffers& buffers, const Layout& layout,
                                             std::uint64_t limit, std::optional<Found>& found) {
  found.reset();
  if (layout.zeros) {
    if (layout.count > 0 && limit == 0) found = Found{0, 0};
    return std::nullopt;
  }
  std::vector<unsigned char> bytes;
  for (std::uint64_t first = 0; first < layout.count; first += kChunkElements) {
    const std::uint64_t n = std::min(kChunkElements, layout.count - first);
    const std::uint64_t span = layout.stride * (n - 1) + layout.element;
    if (std::optional<std::string> bad =
            buffers.read(layout.buffer, layout.offset + layout.stride * first, span, bytes)) {
      return bad;
    }
    for (std::uint64_t k = 0; k < n; ++k) {
      std::uint64_t value = 0;
      for (std::uint64_t b = layout.element; b-- > 0;) {
        value = (value << 8U) | bytes[static_cast<std::size_t>(k * layout.stride + b)];
      }
      if (value >= limit) {
        found = Found{first + k, value};
        return std::nullopt;
      }
    }
  }
  return std::nullopt;
}

struct Accessor {
  std::uint64_t index = 0;
  std::uint64_t count = 0;
  std::uint64_t component_type = 0;
  std::uint64_t components = 0;
  Layout data;
  std::optional<Layout> sparse_indices;  // positions the sparse values replace
  std::optional<Layout> sparse_values;
};

std::optional<std::string> read_sparse(const json& doc, GltfBuffers& buffers, const json& sparse,
                                       Accessor& out) {
  std::string problem;
  const auto count = number(sparse, "count", problem, std::nullopt, kMaxCount);
  const auto indices = sparse.find("indices");
  const auto values = sparse.find("values");
  if (!count || indices == sparse.end() || values == sparse.end() || !indices->is_object() ||
      !values->is_object()) {
    return "sparse needs count, indices and values";
  }
  const auto index_type = number(*indices, "componentType", problem);
  const auto index_view = number(*indices, "bufferView", problem);
  const auto index_offset = number(*indices, "byteOffset", problem, 0);
  const auto value_view = number(*values, "bufferView", problem);
  const auto value_offset = number(*values, "byteOffset", problem, 0);
  if (!index_type || !index_view || !index_offset || !value_view || !value_offset) {
    return "sparse " + problem;
  }
  Layout positions;
  positions.element = component_bytes(*index_type);
  positions.count = *count;
  if (positions.element == 0 || *index_type == 5120 || *index_type == 5122) {
    return "sparse indices need an unsigned integer componentType";
  }
  if (auto bad = place(doc, buffers, *index_view, *index_offset, positions)) return bad;
  Layout replaced = out.data;
  replaced.count = *count;
  replaced.stride = replaced.element;
  if (auto bad = place(doc, buffers, *value_view, *value_offset, replaced)) return bad;
  out.sparse_indices = positions;
  out.sparse_values = replaced;
  return std::nullopt;
}

// Accessor `index`, its layout checked against its view and buffer.
std::optional<std::string> read_accessor(const json& doc, GltfBuffers& buffers, std::uint64_t index,
                                         Accessor& out) {
  const std::string name = "accessors[" + std::to_string(index) + "]";
  const json* a = element(doc, "accessors", index);
  if (a == nullptr) return name + " does not exist";
  std::string problem;
  const auto type = number(*a, "componentType", problem);
  const auto count = number(*a, "count", problem, std::nullopt, kMaxCount);
  const auto offset = number(*a, "byteOffset", problem, 0);
  if (!type || !count || !offset) return name + " " + problem;
  out.index = index;
  out.count = *count;
  out.component_type = *type;
  out.components = components(*a);
  out.data.element = component_bytes(*type) * components(*a);
  out.data.count = *count;
  if (out.data.element == 0) return name + " has an unknown componentType or type";
  const auto view = a->find("bufferView");
  if (view != a->end()) {
    const auto v = number(*a, "bufferView", problem);
    if (!v) return name + " " + problem;
    if (auto bad = place(doc, buffers, *v, *offset, out.data)) return name + ": " + *bad;
  }
  const auto sparse = a->find("sparse");
  if (sparse != a->end()) {
    if (!sparse->is_object()) return name + " sparse is not an object";
    if (auto bad = read_sparse(doc, buffers, *sparse, out)) return name + ": " + *bad;
  }
  return std::nullopt;
}

// "glTF mesh 0 ('cube') primitive 1"
std::string name_of(const json& mesh, std::uint64_t m, std::uint64_t p) {
  std::string text = "glTF mesh " + std::to_string(m);
  const auto name = mesh.find("name");
  if (name != mesh.end() && name->is_string()) {
    text += " ('" + name->get<std::string>() + "')";
  }
  return text + " primitive " + std::to_string(p);
}

// Every sparse position within the accessor, then every index (data and sparse values) below
// the vertex count.
std::optional<std::string> check_indices(GltfBuffers& buffers, const Accessor& indices,
                                         std::uint64_t vertices) {
  std::optional<Found> found;
  if (indices.sparse_indices) {
    if (auto bad = first_at_or_above(buffers, *indices.sparse_indices, indices.count, found)) {
      return bad;
    }
    if (found) {
      return "sparse index " + std::to_string(found->position) + " of accessors[" +
             std::to_string(indices.index) + "] replaces element " + std::to_string(found->value) +
             " of its " + std::to_string(indices.count);
    }
    if (auto bad = first_at_or_above(buffers, *indices.sparse_values, vertices, found)) return bad;
    if (found) {
      return "sparse value " + std::to_string(found->position) + " of accessors[" +
             std::to_string(indices.index) + "] is vertex " + std::to_string(found->value) +
             " of a primitive with " + std::to_string(vertices) + " vertices";
    }
  }
  if (auto bad = first_at_or_above(buffers, indices.data, vertices, found)) return bad;
  if (found) {
    return "index " + std::to_string(found->position) + " (of " + std::to_string(indices.count) +
           " in accessors[" + std::to_string(indices.index) + "]) is vertex " +
           std::to_string(found->value) + " of a primitive with " + std::to_string(vertices) +
           " vertices";
  }
  return std::nullopt;
}

std::optional<std::string> check_primitive(const json& doc, GltfBuffers& buffers,
                                           const json& primitive) {
  if (!primitive.is_object()) return std::string("is not an object");
  const auto attributes = primitive.find("attributes");
  if (attributes == primitive.end() || !attributes->is_object() ||
      !attributes->contains("POSITION")) {
    return std::string("has no POSITION attribute");
  }
  std::string problem;
  const auto position_index = number(*attributes, "POSITION", problem);
  const auto mode = number(primitive, "mode", problem, 4, 6);
  if (!position_index || !mode) return problem;
  Accessor positions;
  if (auto bad = read_accessor(doc, buffers, *position_index, positions)) return bad;
  if (positions.sparse_indices) {
    std::optional<Found> found;
    if (auto bad = first_at_or_above(buffers, *positions.sparse_indices, positions.count, found)) {
      return bad;
    }
    if (found) return "a sparse POSITION index is past the accessor's count";
  }
  std::uint64_t drawn = positions.count;
  if (primitive.contains("indices")) {
    const auto indices_index = number(primitive, "indices", problem);
    if (!indices_index) return problem;
    Accessor indices;
    if (auto bad = read_accessor(doc, buffers, *indices_index, indices)) return bad;
    const std::uint64_t t = indices.component_type;
    if (indices.components != 1 || (t != 5121 && t != 5123 && t != 5125)) {
      return "indices accessor is not a SCALAR of unsigned integers";
    }
    if (auto bad = check_indices(buffers, indices, positions.count)) return bad;
    drawn = indices.count;
  }
  if (*mode == 4 && drawn % 3 != 0) {
    return "draws " + std::to_string(drawn) +
           " vertices as TRIANGLES, which is not a multiple of 3";
  }
  return std::nullopt;
}

}  // namespace

std::optional<Diagnostic> check_gltf_primitives(const json& doc, GltfBuffers& buffers,
                                                const SourceLocation& where) {
  const auto meshes = doc.find("meshes");
  if (meshes == doc.end()) return std::nullopt;
  if (!meshes->is_array()) return make_error(where, "", "glTF meshes is not an array");
  for (std::uint64_t m = 0; m < meshes->size(); ++m) {
    const json& mesh = (*meshes)[m];
    const auto primitives = mesh.is_object() ? mesh.find("primitives") : mesh.end();
    if (!mesh.is_object() || primitives == mesh.end() || !primitives->is_array()) {
      return make_error(where, "", "glTF mesh " + std::to_string(m) + " has no primitives");
    }
    for (std::uint64_t p = 0; p < primitives->size(); ++p) {
      if (auto bad = check_primitive(doc, buffers, (*primitives)[p])) {
        return make_error(where, "", name_of(mesh, m, p) + ": " + *bad);
      }
    }
  }
  return std::nullopt;
}

}  // namespace softplan::detail
