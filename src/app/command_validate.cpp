// `softplan validate SCENE...`: loads each scene strictly and makes every check a run makes
// before it starts (run::check_runnable: the backend name, the body model), reporting every
// error, located. A camera that cannot render (render.camera) is a notice: the scene runs, but
// `softplan run --frames` and `softplan render` refuse it.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/cli_support.hpp"
#include "geometry/mesh_repair.hpp"
#include "softplan/base/result.hpp"
#include "softplan/render/camera.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::app {
namespace {

// The camera check of `run --frames` and `render`, as notices.
std::vector<Diagnostic> camera_notices(const Scene& scene) {
  Result<render::Camera> camera = render::checked_scene_camera(
      scene, static_cast<double>(scene.render.width) / scene.render.height);
  std::vector<Diagnostic> notices;
  if (camera.ok()) return notices;
  for (Diagnostic d : camera.diagnostics()) {
    d.severity = Severity::kNotice;
    d.message += " (`softplan run --frames` and `softplan render` refuse this camera)";
    notices.push_back(std::move(d));
  }
  return notices;
}

}  // namespace

void register_validate_command(CLI::App& app, CommandContext& context) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand("validate", "Check scene files; exit 2 if any is invalid");
  cmd->add_option("scenes", *files, "Scene YAML files")->required();
  cmd->callback([files, &context] {
    int invalid = 0;
    for (const std::string& path : *files) {
      Result<Scene> scene = load_scene(path);
      print_diagnostics(scene.diagnostics());
      if (scene.ok()) {
        const std::vector<Diagnostic> problems = run::check_runnable(scene.value());
        print_diagnostics(problems);
        if (has_errors(problems)) {
          ++invalid;
          std::printf("%s: INVALID\n", path.c_str());
          continue;
        }
        print_diagnostics(camera_notices(scene.value()));
        std::printf("%s: valid (%zu obstacles, %zu body nodes%s)\n", path.c_str(),
                    scene->obstacles.size(), scene->body.mesh.vertices.size(),
                    scene->task ? ", with task" : "");
        // What each mesh obstacle turned out to be, and what was repaired on the way.
        for (const Obstacle& o : scene->obstacles) {
          if (o.kind != ObstacleKind::kMesh) continue;
          std::printf("  %s (%s): %zu triangles; %s\n", o.name.c_str(), o.mesh_path.c_str(),
                      o.mesh.faces.size(), describe_repairs(o.mesh_repairs).c_str());
        }
      } else {
        ++invalid;
        std::printf("%s: INVALID\n", path.c_str());
      }
    }
    if (invalid > 0) context.exit_code = to_int(ExitCode::kBadInput);
  });
}

}  // namespace softplan::app
