// Scene overrides (scene_loader.hpp): edit the YAML tree, then load the edited text as a file.

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "scene/yaml_reader.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// A list index ("0", "12"), or -1.
long index_of(const std::string& part) {
  if (part.empty() || part.size() > 9) return -1;
  for (const char c : part)
    if (c < '0' || c > '9') return -1;
  return std::strtol(part.c_str(), nullptr, 10);
}

// Sets the node at the dotted `key` of the tree `root` is a handle to (yaml-cpp nodes are
// shared handles: edits through a copy change the tree) to `value`; "" or why it cannot.
std::string set_at(const YAML::Node& root, const std::string& key, const YAML::Node& value) {
  const std::vector<std::string> parts = split_key(key);
  YAML::Node node = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (part.empty()) return "empty part in the key";
    const bool last = i + 1 == parts.size();
    if (node.IsSequence()) {
      const long index = index_of(part);
      if (index < 0 || static_cast<std::size_t>(index) >= node.size())
        return "`" + part + "` is not an index of the list (it has " + std::to_string(node.size()) +
               " entries)";
      if (last) {
        node[static_cast<std::size_t>(index)] = value;
        return "";
      }
      node.reset(node[static_cast<std::size_t>(index)]);
      continue;
    }
    if (!node.IsMap() && node.IsDefined() && !node.IsNull())
      return "`" + part + "` is below a value that is not a map";
    if (last) {
      node[part] = value;
      return "";
    }
    YAML::Node child = node[part];
    if (!child.IsDefined() || child.IsNull()) node[part] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[part]);
  }
  return "";
}

// A diagnostic's key spells list entries "obstacles[1].name"; an override's "obstacles.1.name".
std::string dotted(const std::string& key) {
  std::string out;
  out.reserve(key.size());
  for (const char c : key) {
    if (c == '[') {
      out += '.';
    } else if (c != ']') {
      out += c;
    }
  }
  return out;
}

bool starts_with_key(const std::string& diagnostic_key, const std::string& prefix) {
  const std::string key = dotted(diagnostic_key);
  return key == prefix || (key.size() > prefix.size() &&
                           key.compare(0, prefix.size(), prefix) == 0 && key[prefix.size()] == '.');
}

}  // namespace

Result<Scene> load_scene_with_overrides(const std::string& yaml_text,
                                        const std::string& source_name,
                                        std::span<const SceneOverride> overrides) {
  if (overrides.empty()) return load_scene_from_string(yaml_text, source_name);
  // The edited tree is read directly (not emitted as text and parsed again, which would turn a
  // quoted "5" into the number 5 and move every location): the file's values keep their
  // locations, the overridden ones are located at the override below.
  const auto edit = [&overrides](YAML::Node& root, std::vector<Diagnostic>& problems) {
    for (const SceneOverride& o : overrides) {
      const SourceLocation where{"<override " + o.key + ">", 0, 0};
      // Through the one hardened parser: a value is user text like a scene file.
      const Result<YAML::Node> parsed = scene_detail::load_one_document(o.yaml_value, where.file);
      if (!parsed.ok()) {
        const std::string why = parsed.diagnostics().front().message;
        const std::string syntax = "YAML syntax error: ";
        problems.push_back(make_error(where, o.key,
                                      why.rfind(syntax, 0) == 0
                                          ? "the value is not YAML: " + why.substr(syntax.size())
                                          : "the value is not one YAML document: " + why));
        continue;
      }
      const YAML::Node& value = parsed.value();
      try {
        const std::string problem = set_at(root, o.key, value);
        if (!problem.empty()) problems.push_back(make_error(where, o.key, problem));
      } catch (const YAML::Exception& e) {
        problems.push_back(make_error(where, o.key, "cannot apply the override: " + e.msg));
      }
    }
  };
  Result<Scene> scene = scene_detail::load_scene_tree(yaml_text, source_name, edit);
  // Locations in an override's value text mean nothing to the caller: locate at the override.
  for (Diagnostic& d : scene.diagnostics()) {
    for (const SceneOverride& o : overrides) {
      if (starts_with_key(d.key, o.key)) d.where = SourceLocation{"<override " + o.key + ">", 0, 0};
    }
  }
  // The backend name is judged after loading (run::check_runnable), at the location kept here.
  if (scene.ok()) {
    for (const SceneOverride& o : overrides) {
      if (starts_with_key("simulation.backend", o.key)) {
        scene->simulation.backend_location = SourceLocation{"<override " + o.key + ">", 0, 0};
      }
    }
  }
  return scene;
}

}  // namespace softplan
