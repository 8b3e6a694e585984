// `softplan run SCENE [--backend native|bullet] [--planner P] [--follower F] [--seed N]
// [--return drive|restore] [--out DIR] [--frames ...]`: runs a scene through the run layer
// (softplan/run/run.hpp) — a free run for a scene without a task, the deformable-PRM loop for a
// scene with one — and writes its directory (run_outputs.hpp). Only arguments and files here.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli_support.hpp"
#include "app/interrupt_guard.hpp"
#include "app/progress_line.hpp"
#include "app/run_frames.hpp"
#include "follow/follower.hpp"
#include "plan/planner_registry.hpp"
#include "run/node_record.hpp"
#include "run/report_names.hpp"
#include "run/run_directory.hpp"
#include "run/run_outputs.hpp"
#include "scene/scene_enums.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/base/result.hpp"
#include "softplan/render/camera.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::app {
using run::kReportFileName;
using run::kTrajectoryFileName;
using run::run_into_directory;
using run::RunDirectory;
namespace {

// The names of a table of parts (planners, followers): a flag's choices.
template <class Entry>
std::vector<std::string> part_names(std::span<const Entry> entries) {
  std::vector<std::string> out;
  for (const Entry& e : entries) out.emplace_back(e.name);
  return out;
}

struct RunArgs {
  std::string scene_path;
  std::string out_dir;  // "" = runs/<scene file stem>
  run::RunOverrides overrides;
  // Planning runs only (scenes with a task); "" = the scene's value.
  std::string planner;
  std::string follower;
  std::string return_mode = "drive";
  double block_radius = -1.0;
  std::string roadmap_cache;
  bool frames = false;
  bool strict = false;
  std::string gl = "auto";
  FrameOptions frame_options;
  std::int64_t record_nodes = 0;  // --record-nodes N: every N-th step into DIR/nodes.bin; 0: none
  bool record_velocities = false;
  Verbosity verbosity;
  std::vector<std::string> given;  // the flags on the command line (for the notices below)

  [[nodiscard]] bool has(const std::string& flag) const {
    return std::find(given.begin(), given.end(), flag) != given.end();
  }
};

// Flags that only matter with --frames, and flags that only matter for a scene with a task.
constexpr std::array<const char*, 8> kFrameFlags{
    "--roadmap", "--video", "--width", "--height", "--fps", "--gl", "--no-hud", "--translucent"};
constexpr std::array<const char*, 5> kPlanningFlags{"--planner", "--follower", "--return",
                                                    "--block-radius", "--roadmap-cache"};

// A flag that does nothing in this combination says so (the run goes on).
void print_ignored_flags(const RunArgs& args, const Scene& scene) {
  if (!args.frames) {
    for (const char* flag : kFrameFlags) {
      if (args.has(flag)) print_flag_notice("run", flag, "has no effect without --frames; ignored");
    }
  }
  if (!scene.task) {
    for (const char* flag : kPlanningFlags) {
      if (args.has(flag)) {
        print_flag_notice("run", flag,
                          "has no effect on a scene without a task (a free run); ignored");
      }
    }
  }
  if (args.record_nodes == 0 && args.has("--record-velocities"))
    print_flag_notice("run", "--record-velocities",
                      "has no effect without --record-nodes; ignored");
}

// The camera `--frames` will render with, checked before the first frame: a camera at its target
// or anything not finite is bad input (render.camera), never a blank frame.
std::optional<Diagnostic> check_frames_camera(const Scene& scene, const FrameOptions& options) {
  const int width = options.width > 0 ? options.width : scene.render.width;
  const int height = options.height > 0 ? options.height : scene.render.height;
  Result<render::Camera> camera =
      render::checked_scene_camera(scene, static_cast<double>(width) / height);
  if (camera.ok()) return std::nullopt;
  return camera.diagnostics().front();
}

// A renderer error about the camera is the scene's fault; any other is the environment's.
bool is_camera_error(const std::vector<Diagnostic>& diagnostics) {
  return std::any_of(diagnostics.begin(), diagnostics.end(), [](const Diagnostic& d) {
    return d.severity == Severity::kError && d.key.rfind("render.camera", 0) == 0;
  });
}

void print_summary(const run::RunResult& r, const std::string& out_dir) {
  const run::RunStats& s = r.stats;
  if (!r.planning) {
    std::printf(
        "%s: %s on %s (%s), %lld steps, %.3g s simulated in %.3g s; V/V0 final %.4f, "
        "min %.4f; max strain %.4f; report in %s\n",
        r.scene_path.c_str(),
        r.instability                              ? "unstable"
        : r.outcome == run::RunOutcome::kTunnelled ? "tunnelled"
                                                   : "ok",
        r.backend.c_str(), std::string(kIntegrators.name(r.integrator)).c_str(),
        static_cast<long long>(s.steps), s.sim_seconds, s.wall_seconds, s.final_volume_ratio,
        s.min_volume_ratio, s.max_spring_strain, out_dir.c_str());
    return;
  }
  const run::PlanningReport& p = *r.planning;
  std::printf(
      "%s: %s (%s) — %s/%s/%s seed %u, %d replans, %lld steps, %.3g s simulated in %.3g s; "
      "max strain %.4f, min V/V0 %.4f; %.3f m from the goal; report in %s\n",
      r.scene_path.c_str(), std::string(run::kRunOutcomes.name(r.outcome)).c_str(),
      r.message.c_str(), r.backend.c_str(), std::string(kPlannerKinds.name(p.planner)).c_str(),
      std::string(kFollowerKinds.name(p.follower)).c_str(), r.seed, p.replans,
      static_cast<long long>(s.steps), s.sim_seconds, s.wall_seconds, s.max_spring_strain,
      s.min_volume_ratio, p.distance_to_goal, out_dir.c_str());
}

void print_ending(const run::RunResult& r) {
  if (r.instability && !r.planning) {
    std::fprintf(stderr, "softplan: simulation unstable: %s (quantity %s)\n",
                 r.instability->message.c_str(), r.instability->quantity.c_str());
  } else if (!r.success()) {
    std::fprintf(stderr, "softplan: %s: %s\n",
                 std::string(run::kRunOutcomes.name(r.outcome)).c_str(), r.message.c_str());
  }
}

// The run's own exit code stands; a frame-writing failure after it is reported and turns a
// success into an internal error (the requested output is missing).
int finish_frames(RunFrames* frames, int code, bool quiet = false) {
  if (frames == nullptr) return code;
  Result<std::string> done = frames->finish();
  if (done) {
    if (!quiet) std::printf("frames: %s\n", done.value().c_str());
    return code;
  }
  print_diagnostics(done.diagnostics());
  return code == to_int(ExitCode::kSuccess) ? to_int(ExitCode::kInternalError) : code;
}

// --record-nodes: DIR/nodes.bin.partial made before the run; false (the error printed) when it
// cannot be.
bool open_nodes(const RunArgs& args, const run::RunContext& context, const std::string& out_dir,
                std::optional<run::NodeFile>& nodes) {
  if (args.record_nodes == 0) return true;
  nodes.emplace(args.record_nodes, args.record_velocities);
  std::string error;
  if (nodes->open(out_dir, context.model().masses, context.model().faces, error)) return true;
  std::fprintf(stderr, "softplan: %s\n", error.c_str());
  return false;
}

// With --record-nodes: DIR/nodes.bin renamed into place once complete; a write failure after the
// run is reported and turns a success into an internal error, as for the frames.
int finish_nodes(run::NodeFile* nodes, int code) {
  if (nodes == nullptr) return code;
  std::string error;
  if (nodes->close(error)) return code;
  std::fprintf(stderr, "softplan: %s\n", error.c_str());
  return code == to_int(ExitCode::kSuccess) ? to_int(ExitCode::kInternalError) : code;
}

// What this run writes into its folder (listed there as softplan's before it is written).
std::vector<std::string> run_outputs(const RunArgs& args) {
  std::vector<std::string> names{kReportFileName, kTrajectoryFileName, run::kSoftObstaclesFileName};
  if (args.frames) names.insert(names.end(), {"frames", render::kFrameLogFileName});
  if (args.frames && args.frame_options.video) names.emplace_back(kRunVideoName);
  if (args.record_nodes > 0) names.emplace_back(run::kNodesFileName);
  return names;
}

// The run's folder: --out, or runs/<scene file stem>.
std::string run_folder(const RunArgs& args) {
  return args.out_dir.empty()
             ? (std::filesystem::path("runs") / std::filesystem::path(args.scene_path).stem())
                   .string()
             : args.out_dir;
}

run::PlanningOptions planning_options(const RunArgs& args) {
  run::PlanningOptions options;
  options.return_mode = *run::kReturnModes.parse(args.return_mode);
  options.block_radius = args.block_radius;
  options.roadmap_cache_dir = args.roadmap_cache;
  return options;
}

// The warnings the run found after the first `known` (printed before it started), and what the
// roadmap cache has to say.
void print_late_warnings(const run::RunResult& result, std::size_t known) {
  for (std::size_t k = known; k < result.warnings.size(); ++k) {
    std::fprintf(stderr, "softplan: warning: %s\n", result.warnings[k].c_str());
  }
  if (result.planning && !result.planning->trace.cache_note.empty())
    std::fprintf(stderr, "softplan: roadmap cache %s: %s\n",
                 std::string(run::kRoadmapCacheStates.name(result.planning->trace.cache)).c_str(),
                 result.planning->trace.cache_note.c_str());
}

// The frame recorder of --frames into `frames`; the exit code when it cannot be made.
std::optional<int> open_frames(const RunArgs& args, run::RunContext& context,
                               const std::string& out_dir, std::unique_ptr<RunFrames>& frames) {
  if (!args.frames) return std::nullopt;
  FrameOptions frame_options = args.frame_options;
  frame_options.gl = *render::kGlBackends.parse(args.gl);
  Result<std::unique_ptr<RunFrames>> made = RunFrames::create(context, out_dir, frame_options);
  print_diagnostics(made.diagnostics());
  if (!made) {
    return to_int(is_camera_error(made.diagnostics()) ? ExitCode::kBadInput
                                                      : ExitCode::kInternalError);
  }
  frames = std::move(made).value();
  return std::nullopt;
}

int run_command(const RunArgs& args) {
  StageClock clock("run", args.verbosity);
  Result<Scene> scene = load_scene(args.scene_path);
  clock.stage("load the scene");
  print_diagnostics(scene.diagnostics(), args.verbosity);
  if (!scene.ok()) return to_int(ExitCode::kBadInput);
  if (!args.verbosity.quiet) print_ignored_flags(args, scene.value());
  run::RunOverrides overrides = args.overrides;
  if (!args.planner.empty()) overrides.planner = kPlannerKinds.parse(args.planner);
  if (!args.follower.empty()) overrides.follower = kFollowerKinds.parse(args.follower);
  Result<run::RunContext> context = run::RunContext::create(std::move(scene).value(), overrides);
  clock.stage("set up the simulator");
  print_diagnostics(context.diagnostics(), args.verbosity);
  if (!context.ok()) return to_int(ExitCode::kBadInput);
  // The warnings printed above are known before the run: strict refuses to start it.
  if (args.strict && !context->warnings().empty()) {
    return strict_exit(true, context->warnings(), to_int(ExitCode::kSuccess));
  }
  if (args.frames) {
    if (std::optional<Diagnostic> bad = check_frames_camera(context->scene(), args.frame_options)) {
      print_diagnostics({*bad});
      return to_int(ExitCode::kBadInput);
    }
  }

  const std::string out_dir = run_folder(args);
  // The folder is this run's alone from here on; an earlier run's files go to previous/, and a
  // folder holding anything softplan did not write is refused (bad input).
  RunDirectory directory;
  std::string claim_error;
  if (!directory.claim(out_dir, run_outputs(args), claim_error)) {
    std::fprintf(stderr, "softplan: %s\n", claim_error.c_str());
    return to_int(directory.refused() ? ExitCode::kBadInput : ExitCode::kInternalError);
  }
  std::vector<run::RunObserver*> observers;
  std::unique_ptr<RunFrames> frames;
  if (const std::optional<int> failed = open_frames(args, context.value(), out_dir, frames)) {
    return *failed;
  }
  if (frames) observers.push_back(frames.get());
  std::optional<run::NodeFile> nodes;
  if (!open_nodes(args, context.value(), out_dir, nodes)) return to_int(ExitCode::kInternalError);
  run::NodeFile* node_file = nodes ? &*nodes : nullptr;
  if (node_file != nullptr) observers.push_back(node_file);
  const std::optional<TaskSettings>& task = context->scene().task;
  std::optional<ProgressLine> progress;
  ProgressLog progress_log;  // not a terminal: a plain line every 5 s
  if (args.verbosity.quiet) {
    // No progress at all.
  } else if (isatty(fileno(stderr)) == 0) {
    observers.push_back(&progress_log);
  } else if (task) {
    observers.push_back(&progress.emplace(task->goal));
  }

  const run::PlanningOptions options = planning_options(args);
  run::RunResult result;
  std::string error;
  const InterruptGuard interrupt;
  context->set_interrupt(interrupt.flag());
  if (!run_into_directory(context.value(), options, out_dir, observers, result, error)) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return finish_nodes(node_file, finish_frames(frames.get(), to_int(ExitCode::kInternalError)));
  }
  clock.stage("run");
  if (!args.verbosity.quiet) print_summary(result, out_dir);
  print_ending(result);
  print_late_warnings(result, context->warnings().size());
  const int code = finish_nodes(
      node_file, finish_frames(frames.get(), result.exit_status(), args.verbosity.quiet));
  if (frames) clock.stage("finish the frames");
  return strict_exit(args.strict, result.warnings, code);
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
  cmd->add_option("--backend", args->overrides.backend,
                  "Simulator backend (" + backends + "); default: the scene's simulation.backend");
  cmd->add_option("--out", args->out_dir, "Output directory (default: runs/<scene name>)");
  auto names = [](const std::vector<std::string_view>& list) {
    return std::vector<std::string>(list.begin(), list.end());
  };
  add_planner_option(*cmd, args->planner);
  cmd->add_option("--follower", args->follower,
                  "Path follower for scenes with a task (default: follower.type)")
      ->check(CLI::IsMember(part_names(builtin_followers())));
  add_seed_option(*cmd, args->overrides.seed);
  cmd->add_option("--return", args->return_mode,
                  "After a broken segment: drive the body back to the last valid milestone, or "
                  "restore the snapshot taken there")
      ->check(CLI::IsMember(names(run::kReturnModes.names())));
  cmd->add_option("--block-radius", args->block_radius,
                  "m, ball blocked around a place where planner.passage_attempts segments "
                  "failed (<0: the body's rest radius + planner.clearance; 0: never block, "
                  "remove only failing edges)")
      ->check(finite_number());
  cmd->add_option("--max-wall", args->overrides.max_wall_seconds,
                  "s of wall-clock time for the run (default: simulation.max_wall_seconds; 0: "
                  "no limit); when it runs out the run ends with a complete report, exit 6")
      ->check(finite_number(NumberBounds::non_negative()));
  cmd->add_option("--roadmap-cache", args->roadmap_cache,
                  "Folder of grown initial roadmaps, reused by runs with the same obstacles, "
                  "bounds, clearance, planner settings and seed");
  cmd->add_flag("--frames", args->frames,
                "Render PNG frames at the scene's frame rate of simulated time to DIR/frames/ "
                "and write DIR/frames.bin for `softplan render`");
  cmd->add_option("--width", args->frame_options.width,
                  "Frame width in pixels (default: render.width)")
      ->transform(whole_number(1, 8192));
  cmd->add_option("--height", args->frame_options.height,
                  "Frame height in pixels (default: render.height)")
      ->transform(whole_number(1, 8192));
  cmd->add_option("--fps", args->frame_options.fps,
                  "Frames per simulated second (default: render.fps)")
      ->check(finite_number(NumberBounds::positive()));
  cmd->add_flag("--roadmap", args->frame_options.roadmap,
                "With --frames: draw milestones, links, the path and removed edges (the frame log "
                "keeps them either way, for `softplan render --roadmap`)");
  cmd->add_flag("--video", args->frame_options.video,
                "With --frames: also DIR/run.mp4 (needs ffmpeg on PATH)");
  cmd->add_flag("--translucent", args->frame_options.translucent,
                "With --frames: obstacles at 35 % opacity over the body");
  cmd->add_flag("!--no-hud", args->frame_options.hud,
                "With --frames: leave out the strain colour bar and the heads-up line");
  add_gl_option(*cmd, args->gl, "With --frames: ");
  cmd->add_option("--record-nodes", args->record_nodes,
                  "Write the body's node positions at step 0 and every N-th step (and the last) "
                  "to DIR/nodes.bin (float64; docs/outputs.md; softplan.read_nodes reads it)")
      ->transform(whole_number(1, std::numeric_limits<std::int32_t>::max()));
  cmd->add_flag("--record-velocities", args->record_velocities,
                "With --record-nodes: the node velocities too");
  cmd->add_flag("--strict", args->strict,
                "Exit 2 when the run would be only approximate (its warnings: a backend's capped "
                "stiffness, inflation beyond Bullet's calibration, sub-stepping); setup warnings "
                "stop it before it starts");
  add_verbosity_flags(*cmd, args->verbosity);
  on_command(*cmd, context, [args](std::vector<std::string> given) {
    args->given = std::move(given);
    return run_command(*args);
  });
}

}  // namespace softplan::app
