#include "geometry/gltf_check.hpp"

// GCC 12 reports a null dereference inside nlohmann/json when its iterators' operator* is
// inlined here (a -Wnull-dereference false positive: every dereferenced iterator was compared
// with end() first). The diagnostic is located in the header, so it is turned off before it.
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "geometry/glb_check.hpp"
#include "geometry/gltf_buffers.hpp"
#include "geometry/gltf_primitives.hpp"
#include "geometry/json_depth_check.hpp"

namespace softplan::detail {
namespace {

using nlohmann::json;

std::optional<std::string> read_range(const std::string& path, std::uint64_t offset,
                                      std::uint64_t length) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text(static_cast<std::size_t>(length), '\0');
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(text.data(), static_cast<std::streamsize>(length));
  if (static_cast<std::uint64_t>(in.gcount()) != length) return std::nullopt;
  return text;
}

// Only where the DOM parse failed: the byte at which it did, and why, without exceptions.
class ParseErrorSpot : public nlohmann::json_sax<json> {
 public:
  bool null() override { return true; }
  bool boolean(bool /*val*/) override { return true; }
  bool number_integer(number_integer_t /*val*/) override { return true; }
  bool number_unsigned(number_unsigned_t /*val*/) override { return true; }
  bool number_float(number_float_t /*val*/, const string_t& /*s*/) override { return true; }
  bool string(string_t& /*val*/) override { return true; }
  bool binary(binary_t& /*val*/) override { return true; }
  bool start_object(std::size_t /*elements*/) override { return true; }
  bool key(string_t& /*val*/) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t /*elements*/) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string& /*last_token*/,
                   const nlohmann::detail::exception& ex) override {
    byte = position;
    why = ex.what();
    return false;
  }
  std::size_t byte = 0;
  std::string why;
};

// "line 3, column 7" of the JSON: the file's position for a .gltf, the chunk's for a .glb.
Diagnostic json_error(const std::string& path, bool binary, std::string_view text,
                      std::size_t offset, const std::string& message) {
  const TextPosition at = position_of(text, offset);
  if (!binary) return make_error({path, at.line, at.column}, "", message);
  return make_error({path, 0, 0}, "",
                    message + " (line " + std::to_string(at.line) + ", column " +
                        std::to_string(at.column) + " of the GLB's JSON chunk)");
}

std::optional<Diagnostic> parse(const std::string& path, bool binary, const std::string& text,
                                json& doc) {
  if (const std::optional<TextPosition> deep = find_json_too_deep(text)) {
    const std::string message =
        "glTF JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects";
    if (!binary) return make_error({path, deep->line, deep->column}, "", message);
    return make_error({path, 0, 0}, "",
                      message + " (line " + std::to_string(deep->line) + ", column " +
                          std::to_string(deep->column) + " of the GLB's JSON chunk)");
  }
  doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) {
    ParseErrorSpot spot;
    json::sax_parse(text, &spot);
    return json_error(path, binary, text, spot.byte > 0 ? spot.byte - 1 : 0,
                      "glTF JSON does not parse: " + spot.why);
  }
  if (!doc.is_object()) return make_error({path, 0, 0}, "", "glTF JSON is not an object");
  const auto asset = doc.find("asset");
  const json* version = asset != doc.end() && asset->is_object() && asset->contains("version")
                            ? &(*asset)["version"]
                            : nullptr;
  if (version == nullptr || !version->is_string() ||
      version->get_ref<const std::string&>().rfind("2.", 0) != 0) {
    return make_error({path, 0, 0}, "", "glTF asset.version is not 2.x (only glTF 2.0 is read)");
  }
  return std::nullopt;
}

bool has_scheme(const std::string& uri) {
  std::size_t i = 0;
  while (i < uri.size() && (std::isalnum(static_cast<unsigned char>(uri[i])) != 0 ||
                            uri[i] == '+' || uri[i] == '-' || uri[i] == '.')) {
    ++i;
  }
  return i > 1 && i < uri.size() && uri[i] == ':' &&
         std::isalpha(static_cast<unsigned char>(uri[0]));
}

// Buffers must exist beside the mesh; an image Assimp does not read may be missing, but a
// path outside the folder or to a FIFO is refused wherever it stands.
std::optional<Diagnostic> check_uris(const json& doc, const MeshFolder& folder,
                                     const SourceLocation& where) {
  for (const char* array : {"buffers", "images"}) {
    const auto items = doc.find(array);
    if (items == doc.end() || !items->is_array()) continue;
    for (std::size_t k = 0; k < items->size(); ++k) {
      const json& item = (*items)[k];
      const auto uri = item.is_object() ? item.find("uri") : item.end();
      if (!item.is_object() || uri == item.end() || !uri->is_string()) continue;
      const std::string& text = uri->get_ref<const std::string&>();
      if (is_data_uri(text)) continue;
      const std::string name =
          "glTF " + std::string(array) + "[" + std::to_string(k) + "] uri '" + text + "' ";
      if (has_scheme(text)) return make_error(where, "", name + "is not a file beside the mesh");
      std::optional<std::string> why = folder.reference_refusal(text);
      if (why && !(*why == "does not exist" && std::string(array) == "images")) {
        return make_error(where, "", name + *why);
      }
    }
  }
  return std::nullopt;
}

std::optional<std::uint64_t> node_index(const json& value, std::size_t nodes) {
  if (!value.is_number_unsigned() || value.get<std::uint64_t>() >= nodes) return std::nullopt;
  return value.get<std::uint64_t>();
}

// Nodes must form trees (glTF 2.0, 3.5.3): Assimp builds one aiNode per reference, so a shared
// child doubles the work per level, and a cycle never ends.
std::optional<Diagnostic> check_nodes(const json& doc, const SourceLocation& where) {
  const auto nodes = doc.find("nodes");
  if (nodes == doc.end() || !nodes->is_array()) return std::nullopt;
  const std::size_t n = nodes->size();
  constexpr std::uint64_t kNoParent = ~std::uint64_t{0};
  std::vector<std::uint64_t> parent(n, kNoParent);
  for (std::size_t k = 0; k < n; ++k) {
    const json& node = (*nodes)[k];
    const auto children = node.is_object() ? node.find("children") : node.end();
    if (!node.is_object() || children == node.end()) continue;
    if (!children->is_array()) {
      return make_error(where, "", "glTF node " + std::to_string(k) + " children is not an array");
    }
    for (const json& child : *children) {
      const std::optional<std::uint64_t> c = node_index(child, n);
      const std::string name = "glTF node " + std::to_string(k) + " ";
      if (!c) return make_error(where, "", name + "has a child that is not a node index");
      if (parent[*c] != kNoParent) {
        return make_error(where, "",
                          "glTF node " + std::to_string(*c) + " is a child of node " +
                              std::to_string(parent[*c]) + " and of node " + std::to_string(k) +
                              " (nodes must form trees)");
      }
      parent[*c] = k;
    }
  }
  // With one parent each, a node that no root reaches lies on (or under) a cycle.
  std::vector<std::uint64_t> reached;
  for (std::size_t k = 0; k < n; ++k) {
    if (parent[k] == kNoParent) reached.push_back(k);
  }
  std::vector<bool> seen(n, false);
  for (std::size_t next = 0; next < reached.size(); ++next) {
    const std::uint64_t k = reached[next];
    seen[k] = true;
    const json& node = (*nodes)[k];
    if (!node.is_object() || !node.contains("children")) continue;
    for (const json& child : node["children"]) reached.push_back(child.get<std::uint64_t>());
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!seen[k]) {
      return make_error(
          where, "",
          "glTF node " + std::to_string(k) + " is its own ancestor (its children lead back to it)");
    }
  }
  return std::nullopt;
}

std::optional<Diagnostic> check_scenes(const json& doc, const SourceLocation& where) {
  const auto scenes = doc.find("scenes");
  if (scenes == doc.end() || !scenes->is_array()) return std::nullopt;
  const auto nodes = doc.find("nodes");
  const std::size_t n = nodes != doc.end() && nodes->is_array() ? nodes->size() : 0;
  for (std::size_t s = 0; s < scenes->size(); ++s) {
    const json& scene = (*scenes)[s];
    if (!scene.is_object() || !scene.contains("nodes")) continue;
    if (!scene["nodes"].is_array()) {
      return make_error(where, "", "glTF scene " + std::to_string(s) + " nodes is not an array");
    }
    for (const json& root : scene["nodes"]) {
      if (!node_index(root, n)) {
        return make_error(where, "",
                          "glTF scene " + std::to_string(s) + " names a node that does not exist");
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Diagnostic> check_gltf(const std::string& path, bool binary,
                                     const MeshFolder& folder) {
  const SourceLocation where{path, 0, 0};
  std::optional<ByteRange> bin;
  std::optional<std::string> text;
  if (binary) {
    Result<GlbLayout> layout = read_glb_layout(path);
    if (!layout.ok()) return layout.diagnostics().front();
    bin = layout->bin;
    text = read_range(path, layout->json.offset, layout->json.length);
  } else {
    std::error_code ec;
    text = read_range(path, 0, std::filesystem::file_size(path, ec));
    if (ec) text.reset();
  }
  if (!text) return make_error(where, "", "cannot open mesh file (missing or unreadable)");
  json doc;
  if (auto bad = parse(path, binary, *text, doc)) return bad;
  text.reset();
  if (auto bad = check_uris(doc, folder, where)) return bad;
  if (auto bad = check_nodes(doc, where)) return bad;
  if (auto bad = check_scenes(doc, where)) return bad;
  GltfBuffers buffers(doc, path, folder, bin);
  return check_gltf_primitives(doc, buffers, where);
}

}  // namespace softplan::detail
