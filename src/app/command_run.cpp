// `softplan run SCENE [--backend native|bullet] [--planner P] [--follower F] [--seed N]
// [--return drive|restore] [--out DIR]`: simulates a scene. A scene without a task (the drop
// scenes) runs freely to simulation.max_time (free_run.hpp); a scene with a task runs the
// deformable-PRM loop (planning_run.hpp).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "app/cli_support.hpp"
#include "app/free_run.hpp"
#include "app/planning_run.hpp"
#include "app/run_frames.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::app {
namespace {

struct RunArgs {
  std::string scene_path;
  std::string backend;  // "" = the scene's simulation.backend
  std::string out_dir;  // "" = runs/<scene file stem>
  // Planning runs only (scenes with a task); "" / unset = the scene's value.
  std::string planner;
  std::string follower;
  std::optional<unsigned> seed;
  std::string return_mode = "drive";
  double block_radius = -1.0;
  bool frames = false;
  FrameOptions frame_options;
};

// The seed's picture of the planner: milestones and links, the planned path, the segment's target
// milestone, and the edges removed after a broken constraint.
render::RoadmapOverlay roadmap_overlay(const PlanningStep& step) {
  render::RoadmapOverlay overlay;
  if (step.roadmap == nullptr) return overlay;
  overlay.milestones = step.roadmap->milestones();
  for (const RoadmapEdge& e : step.roadmap->edges()) overlay.links.push_back({e.a, e.b});
  if (step.removed_edges != nullptr) {
    for (const RemovedEdge& e : *step.removed_edges) overlay.removed_links.push_back({e.a, e.b});
  }
  if (step.path != nullptr) {
    for (const MilestoneId id : *step.path) overlay.path.push_back(step.roadmap->milestone(id));
  }
  if (step.to >= 0) overlay.active = step.roadmap->milestone(step.to);
  return overlay;
}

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
  std::unique_ptr<RunFrames> frames;
  if (args.frames) {
    Result<std::unique_ptr<RunFrames>> made =
        RunFrames::create(scene.value(), options.out_dir, args.frame_options);
    print_diagnostics(made.diagnostics());
    if (!made) return to_int(ExitCode::kInternalError);
    frames = std::move(made).value();
  }
  auto on_step = [&frames](const Simulator& sim) {
    if (frames) frames->on_step(sim);
  };
  // The run's own exit code stands; a frame-writing failure after it is reported and turns a
  // success into an internal error (the requested output is missing).
  auto finish_frames = [&frames](int code) {
    if (!frames) return code;
    Result<std::string> done = frames->finish();
    if (done) {
      std::printf("frames: %s\n", done.value().c_str());
      return code;
    }
    print_diagnostics(done.diagnostics());
    return code == to_int(ExitCode::kSuccess) ? to_int(ExitCode::kInternalError) : code;
  };
  options.on_step = on_step;
  if (scene->task) {
    PlanningRunArgs planning;
    // Frame 0 is the body before planning; every later frame carries the roadmap overlay.
    planning.on_step = [&on_step](const Simulator& sim) {
      if (sim.step_count() == 0) on_step(sim);
    };
    planning.on_planning_step = [&frames](const PlanningStep& step) {
      if (frames) frames->on_step(*step.sim, [&step] { return roadmap_overlay(step); });
    };
    planning.backend = args.backend;
    planning.out_dir = options.out_dir;
    if (!args.planner.empty()) planning.planner = parse_planner_kind(args.planner);
    if (!args.follower.empty()) planning.follower = parse_follower_kind(args.follower);
    planning.seed = args.seed;
    planning.options.return_mode =
        args.return_mode == "restore" ? ReturnMode::kRestore : ReturnMode::kDrive;
    planning.options.block_radius = args.block_radius;
    planning.progress = isatty(fileno(stderr)) != 0;
    return finish_frames(planning_run(scene.value(), planning));
  }
  return finish_frames(free_run(scene.value(), options));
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
  auto names = [](std::span<const std::string_view> list) {
    std::vector<std::string> out(list.begin(), list.end());
    return out;
  };
  cmd->add_option("--planner", args->planner,
                  "Planner for scenes with a task (default: planner.type)")
      ->check(CLI::IsMember(names(planner_kind_names())));
  cmd->add_option("--follower", args->follower,
                  "Path follower for scenes with a task (default: follower.type)")
      ->check(CLI::IsMember(names(follower_kind_names())));
  cmd->add_option("--seed", args->seed, "Planner seed (default: planner.seed)");
  cmd->add_option("--return", args->return_mode,
                  "After a broken segment: drive the body back to the last valid milestone, or "
                  "restore the snapshot taken there")
      ->check(CLI::IsMember({"drive", "restore"}));
  cmd->add_option("--block-radius", args->block_radius,
                  "m, ball blocked around the place a segment broke (<0: the body's rest "
                  "radius; 0: remove only the failing edge)");
  cmd->add_flag("--frames", args->frames,
                "Render PNG frames at the scene's frame rate of simulated time to DIR/frames/ "
                "and write DIR/frames.bin for `softplan render`");
  cmd->add_option("--width", args->frame_options.width,
                  "Frame width in pixels (default: render.width)")
      ->check(CLI::Range(1, 8192));
  cmd->add_option("--height", args->frame_options.height,
                  "Frame height in pixels (default: render.height)")
      ->check(CLI::Range(1, 8192));
  cmd->add_option("--fps", args->frame_options.fps,
                  "Frames per simulated second (default: render.fps)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--roadmap", args->frame_options.roadmap,
                "With --frames: draw milestones, links, the path and removed edges (the frame log "
                "keeps them either way, for `softplan render --roadmap`)");
  cmd->add_flag("--video", args->frame_options.video,
                "With --frames: also DIR/run.mp4 (needs ffmpeg on PATH)");
  cmd->callback([args, &context] { context.exit_code = run_command(*args); });
}

}  // namespace softplan::app
