#pragma once
// The geometry data of a COLLADA file, checked before Assimp 5.2 reads it. Assimp trusts the
// counts of the file: it reserves memory for `count` primitives or array values before it reads
// any (a huge count ends in std::bad_alloc after minutes), reads accessor data at
// offset + index * stride without a bound (a huge stride is a segmentation fault), and reads
// <p> indices as 32-bit signed integers that wrap (an index beyond 2^31 silently becomes another
// vertex). So the arrays, accessors and index lists of every <mesh> are gathered while the XML
// scanner of collada_check.cpp reads the file, and checked against each other once it ends.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace softplan::detail {

// The most values one <float_array> may hold.
inline constexpr std::uint64_t kMaxColladaArrayValues = 100'000'000;
// The most index slots (max <input> offset + 1) of one primitive element.
inline constexpr std::uint64_t kMaxColladaInputOffsets = 64;

struct XmlAttribute {
  std::string_view name;
  std::string_view value;
};

// A start tag as the scanner read it: `offset` is its '<', `end` is just past its '>'.
struct XmlStartTag {
  std::string_view name;  // without a namespace prefix
  std::vector<XmlAttribute> attributes;
  std::size_t offset = 0;
  std::size_t end = 0;
  bool self_closing = false;
};

// What is wrong, and the byte of the file it is about.
struct XmlProblem {
  std::size_t offset = 0;
  std::string message;
};

struct ColladaInput {
  std::string_view semantic;
  std::string_view source;  // the url, with its '#'
  std::uint64_t index_offset = 0;
  std::size_t offset = 0;
};

struct ColladaArray {
  std::uint64_t count = 0;
  bool floats = false;
};

struct ColladaAccessor {
  std::string_view array;  // the url, with its '#'
  std::uint64_t count = 0;
  std::uint64_t stride = 1;
  std::uint64_t start = 0;
  std::uint64_t params = 0;
  std::size_t offset = 0;
};

struct ColladaSource {
  std::string_view id;
  std::size_t offset = 0;
  std::size_t accessor = ~std::size_t{0};  // the first of its technique_common
};

// A <p>: its start tag, and its text [begin, end).
struct ColladaIndexList {
  std::size_t offset = 0;
  std::size_t begin = 0;
  std::size_t end = 0;
};

struct ColladaPrimitives {
  std::string_view kind;  // triangles, polylist, ...
  std::uint64_t count = 0;
  std::size_t offset = 0;
  std::vector<ColladaInput> inputs;
  bool has_vcount = false;
  std::uint64_t vcount_sum = 0;
  std::vector<ColladaIndexList> lists;
};

// The bound on the indices of one slot of a <p>: the smallest accessor count of the sources
// that slot indexes.
struct ColladaIndexLimit {
  std::uint64_t count = ~std::uint64_t{0};
  std::string_view source;    // its id
  std::string_view semantic;  // of the input that reads it
};

// Gathers the geometry data while the scanner reads the file (open/close per element, in
// document order), then checks it.
class ColladaGeometry {
 public:
  explicit ColladaGeometry(std::string_view text) : text_(text) {}

  // A start tag; a problem found in it alone (a malformed count, a float_array whose count is
  // not the number of its values).
  std::optional<XmlProblem> open(const XmlStartTag& tag);
  void close();

  // The first problem of the data gathered: an accessor past its array, an index list whose
  // length or indices do not fit its inputs.
  [[nodiscard]] std::optional<XmlProblem> check() const;

 private:
  enum class Kind : unsigned char { kOther, kMesh, kSource, kAccessor, kVertices, kPrimitives };

  std::optional<XmlProblem> open_array(const XmlStartTag& tag);
  std::optional<XmlProblem> open_accessor(const XmlStartTag& tag);
  std::optional<XmlProblem> open_input(const XmlStartTag& tag);
  std::optional<XmlProblem> open_primitives(const XmlStartTag& tag);
  std::optional<XmlProblem> open_vcount(const XmlStartTag& tag);
  [[nodiscard]] std::optional<XmlProblem> check_accessor(const ColladaAccessor& a) const;
  [[nodiscard]] std::optional<XmlProblem> check_position_sources() const;
  using VertexLimits = std::unordered_map<std::string_view, ColladaIndexLimit>;
  [[nodiscard]] std::optional<XmlProblem> check_primitives(const ColladaPrimitives& p,
                                                           VertexLimits& vertex_limits) const;
  [[nodiscard]] std::optional<XmlProblem> slot_limits(const ColladaPrimitives& p,
                                                      VertexLimits& vertex_limits,
                                                      std::vector<ColladaIndexLimit>& limits) const;
  [[nodiscard]] std::optional<XmlProblem> channel_limit(const std::vector<ColladaInput>& channels,
                                                        ColladaIndexLimit& limit) const;
  [[nodiscard]] std::optional<XmlProblem> check_indices(
      const ColladaIndexList& list, const std::vector<ColladaIndexLimit>& limits) const;
  [[nodiscard]] const ColladaAccessor* accessor_of(std::string_view source_url) const;
  void leave(Kind kind);

  std::string_view text_;
  std::vector<Kind> open_;
  std::size_t meshes_open_ = 0;
  std::unordered_map<std::string_view, ColladaArray> arrays_;
  std::vector<ColladaAccessor> accessors_;
  std::vector<ColladaSource> sources_;
  std::unordered_map<std::string_view, std::size_t> source_ids_;
  std::unordered_map<std::string_view, std::vector<ColladaInput>> vertices_;
  std::vector<ColladaInput> position_inputs_;
  std::vector<ColladaPrimitives> primitives_;
  std::size_t source_ = ~std::size_t{0};    // the open <source>
  std::size_t accessor_ = ~std::size_t{0};  // the open <accessor>
  std::string_view vertices_id_;            // the open <vertices>
  bool in_vertices_ = false;
  std::size_t primitive_ = ~std::size_t{0};  // the open primitive element
};

}  // namespace softplan::detail
