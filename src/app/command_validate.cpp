// `softplan validate SCENE...`: loads each scene strictly and makes every check a run makes
// before it starts (run::check_runnable: the backend name, the body model), reporting every
// error, located. A camera that cannot render (render.camera) is a notice: the scene runs, but
// `softplan run --frames` and `softplan render` refuse it.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/cli_support.hpp"
#include "geometry/mesh_repair.hpp"
#include "scene/scene_enums.hpp"
#include "scene/soft_obstacle_placement.hpp"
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

// The loader's notice of what each mesh obstacle was repaired into: the summary line below says it
// with the triangle count, so validate prints it there once instead of twice.
bool restated_by_summary(const Diagnostic& d, const Scene& scene) {
  if (d.severity != Severity::kNotice) return false;
  for (std::size_t k = 0; k < scene.obstacles.size(); ++k) {
    const Obstacle& o = scene.obstacles[k];
    if (o.kind != ObstacleKind::kMesh) continue;
    const std::string repairs = describe_repairs(o.mesh_repairs);
    if (d.key == "obstacles[" + std::to_string(k) + "].path" &&
        d.message.size() >= repairs.size() &&
        d.message.compare(d.message.size() - repairs.size(), repairs.size(), repairs) == 0) {
      return true;
    }
  }
  return false;
}

std::vector<Diagnostic> without_restated(const Result<Scene>& scene) {
  if (!scene.ok()) return scene.diagnostics();
  std::vector<Diagnostic> kept;
  for (const Diagnostic& d : scene.diagnostics()) {
    if (!restated_by_summary(d, scene.value())) kept.push_back(d);
  }
  return kept;
}

// "  soft obstacles: 2 (curtain: sheet, 81 nodes, 9 pinned; blob: icosphere, 642 nodes)".
std::string soft_obstacles_line(const Scene& scene) {
  std::string items;
  for (const SoftObstacle& o : scene.soft_obstacles) {
    if (!items.empty()) items += "; ";
    items += o.name + ": " + std::string(kSoftObstacleMeshKinds.name(o.body.mesh_kind)) + ", " +
             std::to_string(o.body.mesh.vertices.size()) + " nodes";
    const std::vector<std::uint8_t> pinned =
        anchored_nodes(placed_rest_mesh(o).vertices, o.anchors);
    if (!o.anchors.empty())
      items += ", " + std::to_string(std::count(pinned.begin(), pinned.end(), 1)) + " pinned";
  }
  return "  soft obstacles: " + std::to_string(scene.soft_obstacles.size()) + " (" + items + ")";
}

// ", volumetric: 1296 tets, neo_hookean, E 3e+04 Pa, nu 0.45, density 1000 kg/m^3" for a
// volumetric body; nothing for a pressure body (its line is as it always was).
std::string volumetric_text(const BodySettings& body) {
  if (!body.material) return {};
  const MaterialSettings& m = *body.material;
  char buf[160];
  std::snprintf(buf, sizeof buf, ", volumetric: %zu tets, %s, E %g Pa, nu %g, density %g kg/m^3",
                body.tet_mesh.tets.size(), std::string(kElasticModels.name(m.model)).c_str(),
                m.youngs_modulus, m.poisson_ratio, m.density);
  return buf;
}

void print_summary(const std::string& path, const Scene& scene) {
  std::printf("%s: valid (%zu obstacles, %zu body nodes%s%s)\n", path.c_str(),
              scene.obstacles.size(), scene.body.mesh.vertices.size(),
              volumetric_text(scene.body).c_str(), scene.task ? ", with task" : "");
  if (!scene.soft_obstacles.empty()) std::printf("%s\n", soft_obstacles_line(scene).c_str());
  // What each mesh obstacle turned out to be, and what was repaired on the way.
  for (const Obstacle& o : scene.obstacles) {
    if (o.kind != ObstacleKind::kMesh) continue;
    std::printf("  %s (%s): %zu triangles; %s\n", o.name.c_str(), o.mesh_path.c_str(),
                o.mesh.faces.size(), describe_repairs(o.mesh_repairs).c_str());
  }
}

// One scene file: true when it is valid.
bool validate_file(const std::string& path, const Verbosity& verbosity) {
  StageClock clock("validate", verbosity);
  Result<Scene> scene = load_scene(path);
  clock.stage(path + ": load");
  print_diagnostics(without_restated(scene), verbosity);
  if (!scene.ok()) {
    std::printf("%s: INVALID\n", path.c_str());
    return false;
  }
  const std::vector<Diagnostic> problems = run::check_runnable(scene.value());
  clock.stage(path + ": runnability checks");
  print_diagnostics(problems, verbosity);
  if (has_errors(problems)) {
    std::printf("%s: INVALID\n", path.c_str());
    return false;
  }
  print_diagnostics(camera_notices(scene.value()), verbosity);
  if (!verbosity.quiet) print_summary(path, scene.value());
  return true;
}

}  // namespace

void register_validate_command(CLI::App& app, CommandContext& context) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto verbosity = std::make_shared<Verbosity>();
  CLI::App* cmd = app.add_subcommand("validate", "Check scene files; exit 2 if any is invalid");
  cmd->add_option("scenes", *files, "Scene YAML files")->required();
  add_verbosity_flags(*cmd, *verbosity);
  cmd->callback([files, verbosity, &context] {
    int invalid = 0;
    for (const std::string& path : *files) {
      if (!validate_file(path, *verbosity)) ++invalid;
    }
    if (invalid > 0) context.exit_code = to_int(ExitCode::kBadInput);
  });
}

}  // namespace softplan::app
