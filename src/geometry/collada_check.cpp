#include "geometry/collada_check.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "geometry/collada_geometry_check.hpp"
#include "geometry/text_position.hpp"

namespace softplan::detail {
namespace {

constexpr std::size_t kNone = ~std::size_t{0};

// A <node> or <visual_scene>, and what it places: the nodes it contains and those it
// instantiates.
struct Vertex {
  std::string id;
  std::size_t offset = 0;  // of its start tag
  bool visual_scene = false;
  std::vector<std::size_t> contained;
  std::vector<std::size_t> references;  // into Graph::references
};

// An instance_node (from a vertex) or instance_visual_scene (from none).
struct Reference {
  std::string url;
  std::size_t offset = 0;
  std::size_t from = kNone;
  std::size_t target = kNone;
};

struct Graph {
  std::vector<Vertex> vertices;
  std::vector<Reference> references;
};

struct Tag {
  XmlStartTag xml;
  std::string id;
  std::string url;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The start tag at `at` (just past '<'); its end (past '>') or kNone when it is malformed.
std::size_t read_tag(std::string_view text, std::size_t at, Tag& tag) {
  std::size_t i = at;
  while (i < text.size() && !is_space(text[i]) && text[i] != '>' && text[i] != '/') ++i;
  std::string_view name = text.substr(at, i - at);
  if (const std::size_t colon = name.rfind(':'); colon != std::string_view::npos) {
    name.remove_prefix(colon + 1);
  }
  tag.xml.name = name;
  for (;;) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i >= text.size()) return kNone;
    if (text[i] == '>') return tag.xml.end = i + 1;
    if (text.substr(i, 2) == "/>") {
      tag.xml.self_closing = true;
      return tag.xml.end = i + 2;
    }
    const std::size_t name_start = i;
    while (i < text.size() && text[i] != '=' && !is_space(text[i]) && text[i] != '>') ++i;
    const std::string_view attribute = text.substr(name_start, i - name_start);
    while (i < text.size() && is_space(text[i])) ++i;
    if (i >= text.size() || text[i] != '=') return kNone;
    ++i;
    while (i < text.size() && is_space(text[i])) ++i;
    if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) return kNone;
    const std::size_t close = text.find(text[i], i + 1);
    if (close == std::string_view::npos) return kNone;
    const std::string_view value = text.substr(i + 1, close - i - 1);
    if (attribute == "id") tag.id = value;
    if (attribute == "url") tag.url = value;
    tag.xml.attributes.push_back({attribute, value});
    i = close + 1;
  }
}

// Past the markup at `lt` that is not an element (comment, CDATA, processing instruction,
// DOCTYPE); kNone when it never ends; `lt` itself when it is an element tag.
std::size_t skip_markup(std::string_view text, std::size_t lt) {
  const std::string_view rest = text.substr(lt);
  auto past = [&](std::string_view end, std::size_t from) {
    const std::size_t found = text.find(end, lt + from);
    return found == std::string_view::npos ? kNone : found + end.size();
  };
  if (rest.substr(0, 4) == "<!--") return past("-->", 4);
  if (rest.substr(0, 9) == "<![CDATA[") return past("]]>", 9);
  if (rest.substr(0, 2) == "<?") return past("?>", 2);
  if (rest.substr(0, 2) == "<!") {
    int brackets = 0;  // a DOCTYPE's internal subset holds '>'s of its own
    for (std::size_t i = lt + 2; i < text.size(); ++i) {
      if (text[i] == '[') ++brackets;
      if (text[i] == ']') --brackets;
      if (text[i] == '>' && brackets <= 0) return i + 1;
    }
    return kNone;
  }
  return lt;
}

class Scanner {
 public:
  Scanner(const std::string& path, std::string_view text, ColladaGeometry& geometry)
      : path_(path), text_(text), geometry_(geometry) {}

  [[nodiscard]] Diagnostic error(std::size_t offset, const std::string& message) const {
    const TextPosition at = position_of(text_, offset);
    return make_error({path_, at.line, at.column}, "", "COLLADA: " + message);
  }

  std::optional<Diagnostic> scan(Graph& graph) {
    std::size_t pos = 0;
    while ((pos = text_.find('<', pos)) != std::string_view::npos) {
      const std::size_t lt = pos;
      pos = skip_markup(text_, lt);
      if (pos == kNone) return error(lt, "this markup never ends");
      if (pos != lt) continue;
      if (text_.substr(lt, 2) == "</") {
        pos = text_.find('>', lt);
        if (pos == std::string_view::npos) return error(lt, "this end tag never ends");
        if (open_.empty()) return error(lt, "an end tag without a start tag");
        close();
        geometry_.close();
        continue;
      }
      Tag tag;
      tag.xml.offset = lt;
      pos = read_tag(text_, lt + 1, tag);
      if (pos == kNone) return error(lt, "a malformed tag");
      if (auto bad = open(graph, tag, lt)) return bad;
      if (auto bad = geometry_.open(tag.xml)) return error(bad->offset, bad->message);
    }
    return std::nullopt;
  }

 private:
  std::optional<Diagnostic> open(Graph& graph, const Tag& tag, std::size_t offset) {
    const std::size_t owner = vertices_.empty() ? kNone : vertices_.back();
    std::size_t vertex = kNone;
    const std::string_view name = tag.xml.name;
    if (name == "node" || name == "visual_scene") {
      vertex = graph.vertices.size();
      graph.vertices.push_back({tag.id, offset, name == "visual_scene", {}, {}});
      if (owner != kNone && name == "node") graph.vertices[owner].contained.push_back(vertex);
    } else if (name == "instance_node" || name == "instance_visual_scene") {
      const bool scene = name == "instance_visual_scene";
      if (!scene && owner != kNone) {
        graph.vertices[owner].references.push_back(graph.references.size());
      }
      graph.references.push_back({tag.url, offset, scene ? kNone : owner, kNone});
    }
    if (tag.xml.self_closing) return std::nullopt;
    if (open_.size() >= kMaxXmlDepth) {
      return error(offset, "elements nest deeper than " + std::to_string(kMaxXmlDepth));
    }
    open_.push_back(vertex);
    if (vertex != kNone) vertices_.push_back(vertex);
    return std::nullopt;
  }

  void close() {
    if (open_.back() != kNone) vertices_.pop_back();
    open_.pop_back();
  }

  const std::string& path_;
  std::string_view text_;
  ColladaGeometry& geometry_;
  std::vector<std::size_t> open_;      // per open element: its vertex, or kNone
  std::vector<std::size_t> vertices_;  // the open vertices, innermost last
};

std::string name_of(const Vertex& v) {
  return (v.visual_scene ? "visual_scene '" : "node '") + (v.id.empty() ? "(no id)" : v.id) + "'";
}

class GraphChecker {
 public:
  GraphChecker(const std::string& path, std::string_view text, Graph& graph)
      : path_(path), text_(text), graph_(graph) {}

  std::optional<Diagnostic> check() {
    if (auto bad = resolve()) return bad;
    std::vector<std::size_t> order;  // post-order: every vertex after all it places
    if (auto bad = find_cycle(order)) return bad;
    return count_placements(order);
  }

 private:
  [[nodiscard]] Diagnostic error(std::size_t offset, const std::string& message) const {
    const TextPosition at = position_of(text_, offset);
    return make_error({path_, at.line, at.column}, "", "COLLADA: " + message);
  }

  std::optional<Diagnostic> resolve() {
    std::unordered_map<std::string_view, std::size_t> ids;
    for (std::size_t v = 0; v < graph_.vertices.size(); ++v) {
      if (!graph_.vertices[v].id.empty()) ids.emplace(graph_.vertices[v].id, v);
    }
    for (Reference& r : graph_.references) {
      const bool scene = r.from == kNone;
      const std::string element = scene ? "instance_visual_scene" : "instance_node";
      if (r.url.empty() || r.url[0] != '#') {
        return error(r.offset, element + " url '" + r.url +
                                   "' is not '#id' of this file (external references are "
                                   "not read)");
      }
      const auto found = ids.find(std::string_view(r.url).substr(1));
      if (found == ids.end() || graph_.vertices[found->second].visual_scene != scene) {
        return error(r.offset, element + " url '" + r.url + "' names no " +
                                   (scene ? "visual_scene" : "node") + " of this file");
      }
      r.target = found->second;
    }
    return std::nullopt;
  }

  // The vertices `v` places: (target, offset of the element that places it).
  [[nodiscard]] std::vector<std::pair<std::size_t, std::size_t>> placed_by(std::size_t v) const {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (const std::size_t c : graph_.vertices[v].contained) {
      out.emplace_back(c, graph_.vertices[c].offset);
    }
    for (const std::size_t r : graph_.vertices[v].references) {
      out.emplace_back(graph_.references[r].target, graph_.references[r].offset);
    }
    return out;
  }

  std::optional<Diagnostic> cycle_error(const std::vector<std::size_t>& path, std::size_t target,
                                        std::size_t offset) const {
    std::string chain;
    const auto start = std::find(path.begin(), path.end(), target);
    for (auto it = start; it != path.end(); ++it) chain += name_of(graph_.vertices[*it]) + " -> ";
    chain += name_of(graph_.vertices[target]);
    return error(offset, name_of(graph_.vertices[target]) + " instantiates itself: " + chain +
                             " (an endless recursion)");
  }

  // Iterative depth-first search; a placement that reaches a vertex on the current path closes
  // a cycle.
  std::optional<Diagnostic> find_cycle(std::vector<std::size_t>& order) {
    enum class Mark : unsigned char { kNew, kOnPath, kDone };
    std::vector<Mark> mark(graph_.vertices.size(), Mark::kNew);
    for (std::size_t root = 0; root < graph_.vertices.size(); ++root) {
      if (mark[root] != Mark::kNew) continue;
      std::vector<std::size_t> path{root};
      std::vector<std::vector<std::pair<std::size_t, std::size_t>>> pending{placed_by(root)};
      mark[root] = Mark::kOnPath;
      while (!path.empty()) {
        if (pending.back().empty()) {
          mark[path.back()] = Mark::kDone;
          order.push_back(path.back());
          path.pop_back();
          pending.pop_back();
          continue;
        }
        const auto [next, offset] = pending.back().back();
        pending.back().pop_back();
        if (mark[next] == Mark::kOnPath) return cycle_error(path, next, offset);
        if (mark[next] == Mark::kDone) continue;
        mark[next] = Mark::kOnPath;
        path.push_back(next);
        pending.push_back(placed_by(next));
      }
    }
    return std::nullopt;
  }

  // How many nodes each vertex expands to (itself and all it places, transitively), saturated.
  std::optional<Diagnostic> count_placements(const std::vector<std::size_t>& order) const {
    std::vector<std::size_t> expands(graph_.vertices.size(), 0);
    for (const std::size_t v : order) {
      std::size_t total = 1;
      for (const auto& [target, offset] : placed_by(v)) {
        total = std::min(total + expands[target], kMaxNodePlacements + 1);
      }
      expands[v] = total;
      if (graph_.vertices[v].visual_scene && total > kMaxNodePlacements) {
        return error(graph_.vertices[v].offset, name_of(graph_.vertices[v]) +
                                                    " expands to more than " +
                                                    std::to_string(kMaxNodePlacements) +
                                                    " nodes through its instance_node references");
      }
    }
    return std::nullopt;
  }

  const std::string& path_;
  std::string_view text_;
  Graph& graph_;
};

}  // namespace

std::optional<Diagnostic> check_collada(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in)
    return make_error({path, 0, 0}, "", "cannot open mesh file (missing or unreadable)");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  text.resize(static_cast<std::size_t>(in.gcount()));
  Graph graph;
  ColladaGeometry geometry(text);
  Scanner scanner(path, text, geometry);
  if (auto bad = scanner.scan(graph)) return bad;
  if (auto bad = GraphChecker(path, text, graph).check()) return bad;
  if (auto bad = geometry.check()) return scanner.error(bad->offset, bad->message);
  return std::nullopt;
}

}  // namespace softplan::detail
