// `softplan run SCENE [--backend native|bullet] [--out DIR]`: simulates a scene. A scene without
// a task (the drop scenes) runs freely to simulation.max_time (free_run.hpp).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/cli_support.hpp"
#include "app/free_run.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::app {
namespace {

struct RunArgs {
  std::string scene_path;
  std::string backend;  // "" = the scene's simulation.backend
  std::string out_dir;  // "" = runs/<scene file stem>
};

int run_command(const RunArgs& args) {
  Result<Scene> scene = load_scene(args.scene_path);
  print_diagnostics(scene.diagnostics());
  if (!scene.ok()) return to_int(ExitCode::kBadInput);
  FreeRunOptions options;
  options.backend = args.backend;
  options.out_dir =
      args.out_dir.empty()
          ? (std::filesystem::path("runs") / std::filesystem::path(args.scene_path).stem()).string()
          : args.out_dir;
  if (scene->task) {
    std::fprintf(stderr, "softplan: %s has a task: planning runs are not available yet\n",
                 args.scene_path.c_str());
    return to_int(ExitCode::kInternalError);
  }
  return free_run(scene.value(), options);
}

}  // namespace

void register_run_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd =
      app.add_subcommand("run", "Simulate a scene; writes DIR/report.json and DIR/trajectory.csv");
  cmd->add_option("scene", args->scene_path, "Scene YAML file")->required();
  std::string backends;
  for (const std::string_view name : simulator_backend_names()) {
    if (!backends.empty()) backends += "|";
    backends += name;
  }
  cmd->add_option("--backend", args->backend,
                  "Simulator backend (" + backends + "); default: the scene's simulation.backend");
  cmd->add_option("--out", args->out_dir, "Output directory (default: runs/<scene name>)");
  cmd->callback([args, &context] { context.exit_code = run_command(*args); });
}

}  // namespace softplan::app
