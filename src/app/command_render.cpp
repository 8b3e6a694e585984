// `softplan render RUN_DIR`: draws a finished run again from its frame log (RUN_DIR/frames.bin,
// written by `softplan run --frames`), so that camera, size or overlays can change without
// simulating again. PNGs are encoded on a worker thread (FrameRecorder); --video hands them to
// ffmpeg when it is on PATH.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli_support.hpp"
#include "app/run_frames.hpp"
#include "run/output_folder.hpp"
#include "softplan/render/camera.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/render/renderer.hpp"
#include "softplan/render/video.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::app {
using run::claim_output_folder;
using run::FolderStatus;
namespace {

// The video has the name `run --frames --video` gives it (a folder an earlier version wrote lists
// its video.mp4 in its manifest, so it is still softplan's and is accepted as it is).
constexpr const char* kRenderVideoName = kRunVideoName;

struct RenderArgs {
  std::string run_dir;
  std::string out_dir;     // default RUN_DIR/frames
  std::string scene_path;  // default: the path the log records
  int width = 0;           // 0: the scene's render.width
  int height = 0;
  std::vector<double> camera;  // x,y,z
  std::vector<double> target;
  double fov_deg = 0.0;
  double fps = 0.0;  // 0: every logged frame
  bool auto_camera = false;
  bool roadmap = false;
  bool no_grid = false;
  bool no_bounds = false;
  bool video = false;
  bool no_hud = false;
  bool translucent = false;
  std::string gl = "auto";
  Verbosity verbosity;
  std::vector<std::string> given;  // the flags on the command line

  [[nodiscard]] bool has(const std::string& flag) const {
    return std::find(given.begin(), given.end(), flag) != given.end();
  }
};

Vec3 to_vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

int fail(ExitCode code, const std::vector<Diagnostic>& diagnostics) {
  print_diagnostics(diagnostics);
  return to_int(code);
}

// A renderer error about the camera is bad input (render.camera); any other is the environment's.
ExitCode renderer_failure_code(const std::vector<Diagnostic>& diagnostics) {
  for (const Diagnostic& d : diagnostics) {
    if (d.key.rfind("render.camera", 0) == 0) return ExitCode::kBadInput;
  }
  return ExitCode::kInternalError;
}

// RUN_DIR must be a folder (the frame log inside it is checked by FrameLogReader::open): a file or
// a device given in its place is named as such.
std::optional<Diagnostic> check_run_dir(const std::string& run_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(run_dir, ec);
  if (ec || !fs::exists(status) || fs::is_directory(status)) return std::nullopt;
  const char* what = fs::is_regular_file(status)     ? "a file"
                     : fs::is_character_file(status) ? "a character device"
                     : fs::is_block_file(status)     ? "a block device"
                     : fs::is_fifo(status)           ? "a FIFO"
                     : fs::is_socket(status)         ? "a socket"
                                                     : "not a folder";
  return make_error(SourceLocation{run_dir, 0, 0}, "",
                    std::string("is ") + what +
                        ", not a run folder (expected the --out folder of `softplan run "
                        "--frames`, which holds frames.bin)");
}

// --camera, --target, --fov and --auto-camera over the scene's camera.
void apply_camera_flags(const RenderArgs& args, CameraSettings& camera) {
  if (!args.camera.empty()) {
    camera.position = to_vec3(args.camera);
    camera.automatic = false;
  }
  if (!args.target.empty()) {
    camera.target = to_vec3(args.target);
    camera.automatic = false;
  }
  if (args.fov_deg > 0.0) camera.fov_deg = args.fov_deg;
  if (args.auto_camera) {
    camera.automatic = true;
    for (const char* flag : {"--camera", "--target"}) {
      if (args.has(flag)) {
        print_flag_notice("render", flag,
                          "with --auto-camera only the direction from the target to the camera "
                          "is used; the world bounds are framed automatically");
      }
    }
  }
}

// The camera is checked before the first frame: one at its target or anything not finite is
// bad input, not a blank picture. Empty when it can show the scene.
std::vector<Diagnostic> camera_errors(const RenderArgs& args, const Scene& scene) {
  Result<render::Camera> checked = render::checked_scene_camera(
      scene, static_cast<double>(scene.render.width) / scene.render.height);
  if (checked.ok()) return {};
  std::vector<Diagnostic> errors = checked.diagnostics();
  if (args.has("--camera") || args.has("--target")) {
    for (Diagnostic& d : errors) d.message += " (from --camera/--target)";
  }
  return errors;
}

render::RenderOptions render_options(const RenderArgs& args) {
  render::RenderOptions options;
  options.draw_overlay = args.roadmap;
  options.draw_grid = !args.no_grid;
  options.translucent_obstacles = args.translucent;
  options.draw_bounds = !args.no_bounds;
  return options;
}

// A lower frame rate than the log's takes the first logged frame at or after each k / fps; a
// higher one cannot invent frames and is capped.
double output_fps(const RenderArgs& args, double log_fps) {
  double fps = log_fps;
  if (args.fps > 0.0 && args.fps < log_fps) fps = args.fps;
  if (args.fps > log_fps) {
    std::fprintf(stderr,
                 "softplan render: notice: --fps %g is above the log's %g frames/s; using %g\n",
                 args.fps, log_fps, log_fps);
  }
  return fps;
}

// Every logged frame into the recorder, until the log ends or the recorder's worker fails
// (finish() says why); the diagnostics of a malformed record.
std::vector<Diagnostic> replay(render::FrameLogReader& log, render::FrameRecorder& recorder) {
  render::LoggedFrame frame;
  std::vector<render::BodyState> obstacles;
  while (true) {
    Result<bool> next = log.next(frame);
    if (!next.ok()) return next.diagnostics();
    if (!next.value()) return {};
    obstacles.clear();
    for (const render::LoggedBodyState& b : frame.soft_obstacles)
      obstacles.push_back({b.positions, b.node_strain});
    if (!recorder.record(frame.time, frame.positions, frame.node_strain, frame.overlay.get(),
                         frame.status ? &*frame.status : nullptr, obstacles)) {
      return {};
    }
  }
}

void print_render_notices(const render::RecordingSummary& summary, bool truncated,
                          const std::string& log_path) {
  if (!summary.note.empty())
    std::fprintf(stderr, "softplan render: notice: %s\n", summary.note.c_str());
  if (truncated) {
    std::fprintf(stderr,
                 "softplan render: notice: %s ends in a partial record (the run was cut "
                 "short); rendered the complete frames\n",
                 log_path.c_str());
  }
}

// --video: OUT/run.mp4 from the PNGs just written.
int write_video(const RenderArgs& args, const std::string& out_dir, double fps) {
  StageClock clock("render", args.verbosity);
  const std::string mp4 = (std::filesystem::path(out_dir) / kRenderVideoName).string();
  Result<std::string> video = render::encode_video(out_dir, fps, mp4);
  if (!video.ok()) return fail(ExitCode::kInternalError, video.diagnostics());
  clock.stage("encode the video");
  if (!args.verbosity.quiet) std::printf("wrote %s\n", video->c_str());
  return to_int(ExitCode::kSuccess);
}

// Colours follow the limit the run was made with, even if the scene file changed since: the
// spring strain limit, or a volumetric body's principal strain limit.
void apply_logged_limit(const render::FrameLogHeader& header, Scene& scene) {
  if (header.strain_measure == render::StrainMeasure::kPrincipal) {
    scene.constraints.max_principal_strain = header.strain_limit;
  } else {
    scene.constraints.max_spring_strain = header.strain_limit;
  }
}

int run_render(const RenderArgs& args) {
  namespace fs = std::filesystem;
  if (std::optional<Diagnostic> bad = check_run_dir(args.run_dir)) {
    return fail(ExitCode::kBadInput, {*bad});
  }
  const std::string log_path = (fs::path(args.run_dir) / render::kFrameLogFileName).string();
  Result<render::FrameLogReader> log = render::FrameLogReader::open(log_path);
  if (!log.ok()) return fail(ExitCode::kBadInput, log.diagnostics());
  const render::FrameLogHeader& header = log->header();

  std::optional<Scene> loaded = load_logged_scene(header.scene_path, args.scene_path, "render");
  if (!loaded) return to_int(ExitCode::kBadInput);
  Scene& scene = *loaded;
  apply_logged_limit(header, scene);
  if (args.width > 0) scene.render.width = args.width;
  if (args.height > 0) scene.render.height = args.height;
  apply_camera_flags(args, scene.render.camera);
  if (std::vector<Diagnostic> errors = camera_errors(args, scene); !errors.empty()) {
    return fail(ExitCode::kBadInput, errors);
  }

  Result<std::unique_ptr<render::GlContext>> gl = render::create_offscreen_context(
      scene.render.width, scene.render.height, *render::kGlBackends.parse(args.gl));
  if (!gl.ok()) return fail(ExitCode::kInternalError, gl.diagnostics());
  Result<render::Renderer> renderer =
      render::Renderer::create(*gl.value(), scene, render_options(args));
  if (!renderer.ok()) {
    return fail(renderer_failure_code(renderer.diagnostics()), renderer.diagnostics());
  }

  const std::string out_dir =
      args.out_dir.empty() ? (fs::path(args.run_dir) / "frames").string() : args.out_dir;
  // OUT must be softplan's: empty, new, or holding only what a render or run wrote there (its
  // manifest lists each frame before it is written); anything else there is refused, untouched.
  std::string folder_error;
  const FolderStatus folder = claim_output_folder(
      out_dir, /*chosen=*/!args.out_dir.empty(),
      args.video ? std::vector<std::string>{kRenderVideoName} : std::vector<std::string>{},
      folder_error);
  if (folder != FolderStatus::kOk) {
    std::fprintf(stderr, "softplan render: %s\n", folder_error.c_str());
    return to_int(folder == FolderStatus::kRefused ? ExitCode::kBadInput
                                                   : ExitCode::kInternalError);
  }
  const double fps = output_fps(args, header.fps);
  render::RecorderOptions recorder_options;
  recorder_options.output_dir = out_dir;
  recorder_options.png_subdir = "";
  recorder_options.write_log = false;
  recorder_options.fps = fps;
  recorder_options.annotate = !args.no_hud;
  recorder_options.soft_obstacles = header.soft_obstacles;
  Result<std::unique_ptr<render::FrameRecorder>> recorder = render::FrameRecorder::create(
      scene, header.faces, header.node_count, &renderer.value(), recorder_options);
  if (!recorder.ok()) return fail(ExitCode::kInternalError, recorder.diagnostics());

  const auto start = std::chrono::steady_clock::now();
  if (std::vector<Diagnostic> bad = replay(log.value(), *recorder.value()); !bad.empty()) {
    return fail(ExitCode::kBadInput, bad);
  }
  Result<render::RecordingSummary> summary = recorder.value()->finish();
  if (!summary.ok()) return fail(ExitCode::kInternalError, summary.diagnostics());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (args.verbosity.verbose) {
    std::fprintf(stderr, "softplan render: draw and write the frames: %.3f s\n", seconds);
  }
  if (!args.verbosity.quiet) {
    print_render_notices(summary.value(), log->truncated(), log_path);
    std::printf("rendered %zu frames (%dx%d) to %s in %.2f s (%.1f frames/s)\n", summary->png_files,
                scene.render.width, scene.render.height, out_dir.c_str(), seconds,
                seconds > 0.0 ? static_cast<double>(summary->png_files) / seconds : 0.0);
  }

  if (args.video) return write_video(args, out_dir, fps);
  return to_int(ExitCode::kSuccess);
}

}  // namespace

void register_render_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw a finished run again from RUN_DIR/frames.bin (PNG sequence, optional MP4)");
  cmd->add_option("run_dir", args->run_dir, "Output folder of `softplan run --frames`")->required();
  cmd->add_option("--out", args->out_dir,
                  "Folder for frame_00000.png ... (default RUN_DIR/frames)");
  cmd->add_option("--scene", args->scene_path, "Scene file (default: the one the run used)");
  cmd->add_option("--width", args->width, "Image width in pixels (default: the scene's)")
      ->transform(whole_number(1, 16384));
  cmd->add_option("--height", args->height, "Image height in pixels (default: the scene's)")
      ->transform(whole_number(1, 16384));
  cmd->add_option("--camera", args->camera, "Camera position X,Y,Z in m")
      ->expected(3)
      ->delimiter(',')
      ->check(finite_number());
  cmd->add_option("--target", args->target, "Point looked at X,Y,Z in m")
      ->expected(3)
      ->delimiter(',')
      ->check(finite_number());
  cmd->add_option("--fov", args->fov_deg, "Vertical field of view in degrees")
      ->check(finite_number(NumberBounds::closed(1.0, 179.0)));
  cmd->add_option("--fps", args->fps, "Frames per simulated second, at most the log's (default)")
      ->check(finite_number(NumberBounds::positive()));
  cmd->add_flag("--auto-camera", args->auto_camera, "Frame the world bounds automatically");
  cmd->add_flag("--roadmap", args->roadmap,
                "Draw the roadmap, planned path, active milestone and removed edges");
  cmd->add_flag("--no-grid", args->no_grid, "Leave out the ground grid");
  cmd->add_flag("--no-bounds", args->no_bounds, "Leave out the world bounds box");
  cmd->add_flag("--video", args->video, "Also write OUT/run.mp4 with ffmpeg (when on PATH)");
  cmd->add_flag("--translucent", args->translucent,
                "Draw obstacles at 35 % opacity over the body (a wall in front of it hides "
                "nothing)");
  cmd->add_flag("--no-hud", args->no_hud,
                "Leave out the strain colour bar and the heads-up line (time, V/V0, strain, "
                "replans, segment)");
  add_gl_option(*cmd, args->gl);
  add_verbosity_flags(*cmd, args->verbosity);
  on_command(*cmd, context, [args](std::vector<std::string> given) {
    args->given = std::move(given);
    return run_render(*args);
  });
}

}  // namespace softplan::app
