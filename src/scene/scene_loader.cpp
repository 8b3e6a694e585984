// The scene format, version 1 (docs/scene-format.md). Reading is strict and exhaustive: every
// section is read even after an error so that one run lists all of a file's mistakes, each with
// file, line, column and dotted key. yaml-cpp exceptions are caught here and become diagnostics.

#include "softplan/scene/scene_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/input_file.hpp"
#include "scene/scene_enums.hpp"
#include "scene/scene_reading.hpp"
#include "scene/yaml_reader.hpp"

namespace softplan {
namespace {

using scene_detail::DiagnosticSink;
using scene_detail::MapReader;
using scene_detail::SceneReading;

constexpr int kFormatVersion = 1;
constexpr std::array<std::string_view, 13> kTopKeys{
    "softplan", "name",       "world",  "obstacles",   "body",   "task",          "planner",
    "follower", "simulation", "bullet", "constraints", "render", "soft_obstacles"};

// The format version: `softplan: 1` comes first.
void read_version(SceneReading& ctx, const MapReader& top) {
  if (!top.has("softplan")) {
    ctx.sink.error(top.location(), "softplan",
                   "missing required key `softplan` (the format version): start the file with "
                   "`softplan: " +
                       std::to_string(kFormatVersion) + "`");
    return;
  }
  std::int64_t version = 0;
  if (!scene_detail::parse_integer(top.value("softplan"), version)) {
    top.error("softplan", "expected the format version, an integer (`softplan: " +
                              std::to_string(kFormatVersion) + "`), got " +
                              scene_detail::describe_node(top.value("softplan")));
    return;
  }
  if (version != kFormatVersion) {
    top.error("softplan", "unsupported format version " + std::to_string(version) +
                              "; this build reads version " + std::to_string(kFormatVersion));
  }
}

// Every section in this order: the body reads the task's start, the placement checks all.
void parse_scene(DiagnosticSink& sink, Scene& scene, const YAML::Node& root,
                 const LoadOptions& options) {
  SceneReading ctx(sink, scene, options.planners != nullptr ? *options.planners : kPlannerKinds);
  MapReader top(sink, root, "", kTopKeys);
  if (!top.is_map()) return;
  read_version(ctx, top);
  top.read_string("name", scene.name);
  scene_detail::read_world(ctx, top);
  scene_detail::read_obstacles(ctx, top);
  scene_detail::read_task(ctx, top);
  scene_detail::read_body(ctx, top);
  scene_detail::read_soft_obstacles(ctx, top);
  scene_detail::read_planner(ctx, top);
  scene_detail::read_follower(ctx, top);
  scene_detail::read_simulation(ctx, top);
  scene_detail::read_bullet(ctx, top);
  scene_detail::read_constraints(ctx, top);
  scene_detail::read_render(ctx, top);
  scene_detail::check_placement(ctx);
}

}  // namespace

namespace scene_detail {

Result<Scene> load_scene_tree(const std::string& yaml_text, const std::string& source_name,
                              const TreeEdit& edit, const LoadOptions& options) {
  std::vector<Diagnostic> diagnostics;
  DiagnosticSink sink(source_name, diagnostics);
  Scene scene;
  scene.source_path = source_name;
  scene.simulation.backend_location = SourceLocation{source_name, 0, 0};
  scene.name = std::filesystem::path(source_name).stem().string();
  try {
    Result<YAML::Node> document = load_one_document(yaml_text, source_name);
    if (!document.ok()) return Result<Scene>::failure(document.diagnostics());
    YAML::Node root = document.value();
    if (edit) {
      std::vector<Diagnostic> problems;
      edit(root, problems);
      if (!problems.empty()) return Result<Scene>::failure(std::move(problems));
    }
    if (root.IsNull()) {
      sink.error(SourceLocation{source_name, 0, 0}, "",
                 "the scene is empty; a scene file starts with `softplan: 1`");
    } else {
      parse_scene(sink, scene, root, options);
    }
  } catch (const YAML::Exception& e) {
    sink.error(sink.at(e.mark), "", "YAML syntax error: " + e.msg);
  } catch (const std::exception& e) {
    sink.error(SourceLocation{source_name, 0, 0}, "",
               std::string("cannot load scene: ") + e.what());
  }
  scene_detail::sort_in_file_order(diagnostics);
  if (has_errors(diagnostics)) return Result<Scene>::failure(std::move(diagnostics));
  return Result<Scene>(std::move(scene), std::move(diagnostics));
}

}  // namespace scene_detail

Result<Scene> load_scene_from_string(const std::string& yaml_text, const std::string& source_name,
                                     const LoadOptions& options) {
  return scene_detail::load_scene_tree(yaml_text, source_name, {}, options);
}

Result<std::string> read_scene_file(const std::string& path) {
  const SourceLocation where{path, 0, 0};
  try {
    // Before anything opens it: opening a FIFO blocks, a device never ends, a directory is no
    // file, and an oversize file is refused before it is read.
    if (const std::optional<std::string> problem = check_input_file(path, InputKind::kScene)) {
      if (*problem == "does not exist") {
        return make_error(where, "", "cannot open scene file (missing or unreadable)");
      }
      return make_error(where, "", *problem);
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(where, "", "cannot open scene file (missing or unreadable)");
    // Read in chunks up to the limit: the file may have grown since it was checked.
    const std::uint64_t limit = input_byte_limit(InputKind::kScene);
    std::string text;
    std::array<char, 1 << 16> chunk{};
    while (in) {
      in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
      text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
      if (text.size() > limit) {
        return make_error(where, "",
                          "grew past the " + std::to_string(limit) +
                              "-byte limit for a scene while being read (set "
                              "SOFTPLAN_MAX_SCENE_BYTES to raise it)");
      }
    }
    if (in.bad()) return make_error(where, "", "cannot read scene file");
    return text;
  } catch (const std::exception& e) {
    return make_error(SourceLocation{path, 0, 0}, "",
                      std::string("cannot load scene: ") + e.what());
  }
}

Result<Scene> load_scene(const std::string& path, const LoadOptions& options) {
  Result<std::string> text = read_scene_file(path);
  if (!text.ok()) return Result<Scene>::failure(text.diagnostics());
  return load_scene_from_string(text.value(), path, options);
}

}  // namespace softplan
