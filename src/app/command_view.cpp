// `softplan view RUN_DIR [--scene S] [--width W --height H]`: the run's interactive replay page,
// RUN_DIR/view/index.html (view_page.hpp), from its frame log.

// GCC 12 reports a null std::function inside CLI11's Validator (moved into a vector by
// Option::transform) when this file's calls are inlined: a -Wnull-dereference false positive (a
// validator is never empty; the same calls build warning-free in the other commands). The
// diagnostic is located in the headers, so it is turned off before they are included.
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_support.hpp"
#include "app/view_page.hpp"
#include "run/output_folder.hpp"
#include "run/run_directory.hpp"
#include "run/run_outputs.hpp"
#include "softplan/render/camera.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/gltf_export.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::app {
using run::claim_output_folder;
using run::FolderStatus;
using run::RunDirectory;
namespace {

namespace fs = std::filesystem;

struct ViewArgs {
  std::string run_dir;
  std::string scene_path;  // default: the path the log records
  int width = 0;           // the camera's aspect; 0: the scene's render size
  int height = 0;
  Verbosity verbosity;
};

int fail(ExitCode code, const std::vector<Diagnostic>& diagnostics) {
  print_diagnostics(diagnostics);
  return to_int(code);
}

// Every frame of the log and its last overlay; sampled down to kMaxGltfFrames.
struct LoadedLog {
  render::FrameLogHeader header;
  std::vector<render::LoggedFrame> frames;
  std::shared_ptr<const render::RoadmapOverlay> overlay;
};

// The number of complete frames in the log at `path`.
Result<std::size_t> count_frames(const std::string& path) {
  Result<render::FrameLogReader> log = render::FrameLogReader::open(path);
  if (!log.ok()) return Result<std::size_t>::failure(log.diagnostics());
  std::size_t total = 0;
  render::LoggedFrame frame;
  for (;;) {
    Result<bool> next = log->next(frame);
    if (!next.ok()) return Result<std::size_t>::failure(next.diagnostics());
    if (!next.value()) return total;
    ++total;
  }
}

// Two passes: the first counts the frames, the second keeps only the sampled ones (a long run's
// frames would not fit in memory at once: 20 kB each for a 642-node body, in doubles).
Result<LoadedLog> read_log(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / render::kFrameLogFileName).string();
  Result<std::size_t> total = count_frames(path);
  if (!total.ok()) return Result<LoadedLog>::failure(total.diagnostics());
  const std::vector<std::size_t> keep =
      render::sample_frames(total.value(), render::kMaxGltfFrames);
  render::LoggedFrame frame;
  Result<render::FrameLogReader> log = render::FrameLogReader::open(path);
  if (!log.ok()) return Result<LoadedLog>::failure(log.diagnostics());
  LoadedLog out;
  out.header = log->header();
  std::size_t index = 0;
  std::size_t wanted = 0;
  while (wanted < keep.size()) {
    Result<bool> next = log->next(frame);
    if (!next.ok()) return Result<LoadedLog>::failure(next.diagnostics());
    if (!next.value()) break;
    if (frame.overlay) out.overlay = frame.overlay;
    if (index++ == keep[wanted]) {
      out.frames.push_back(frame);
      ++wanted;
    }
  }
  // The overlay of the whole run: the last one the log holds.
  for (;;) {
    Result<bool> next = log->next(frame);
    if (!next.ok() || !next.value()) break;
    if (frame.overlay) out.overlay = frame.overlay;
  }
  return out;
}

// The libjs-three files, read and written into view/ like any output (a link planted at
// view/three.min.js is replaced, its target never written).
bool copy_three(const fs::path& view, std::string& error) {
  const fs::path dir = three_js_dir();
  for (const ThreeFile& f : kThreeFiles) {
    std::ifstream in(dir / f.source, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in.is_open()) {
      error = "cannot copy " + (dir / f.source).string() + ": " + std::strerror(errno) +
              " (Debian: apt-get install libjs-three, or set SOFTPLAN_THREE_DIR)";
      return false;
    }
    if (!write_file_atomically((view / f.name).string(), bytes.str(), error)) return false;
  }
  return true;
}

// The names `view` writes into RUN_DIR/view/.
std::vector<std::string> view_outputs() {
  std::vector<std::string> names{"run.glb", "run_glb.js", "index.html"};
  for (const ThreeFile& f : kThreeFiles) names.emplace_back(f.name);
  return names;
}

int view_command(const ViewArgs& args) {
  StageClock clock("view", args.verbosity);
  Result<LoadedLog> log = read_log(args.run_dir);
  if (!log.ok()) return fail(ExitCode::kBadInput, log.diagnostics());
  std::optional<Scene> scene = load_logged_scene(log->header.scene_path, args.scene_path, "view");
  if (!scene) return to_int(ExitCode::kBadInput);
  if (log->frames.empty()) {
    std::fprintf(stderr, "softplan view: %s has no frames (was the run made with --frames?)\n",
                 args.run_dir.c_str());
    return to_int(ExitCode::kBadInput);
  }
  const int width = args.width > 0 ? args.width : scene->render.width;
  const int height = args.height > 0 ? args.height : scene->render.height;
  const double aspect = static_cast<double>(width) / height;
  Result<render::Camera> camera = render::checked_scene_camera(*scene, aspect);
  if (!camera.ok()) return fail(ExitCode::kBadInput, camera.diagnostics());
  Result<std::vector<std::uint8_t>> glb = render::export_run_glb(
      *scene, log->header, log->frames, log->overlay.get(), camera.value(), aspect);
  if (!glb.ok())
    return fail(ExitCode::kBadInput, glb.diagnostics());  // the log holds what glTF cannot
  clock.stage("read the frame log and build run.glb");
  // What was left out of it (non-finite overlay points): about the log, not the scene.
  for (Diagnostic& d : glb.diagnostics())
    d.where = SourceLocation{(fs::path(args.run_dir) / render::kFrameLogFileName).string(), 0, 0};
  print_diagnostics(glb.diagnostics());

  const fs::path view = fs::path(args.run_dir) / "view";
  std::string error;
  // RUN_DIR's lock (a run still writing there is not disturbed), then view/, which must be
  // softplan's: anything else in it, or a link in its place, is refused and left alone.
  RunDirectory run_lock;
  if (!run_lock.lock(args.run_dir, error)) {
    std::fprintf(stderr, "softplan view: %s\n", error.c_str());
    return to_int(run_lock.refused() ? ExitCode::kBadInput : ExitCode::kInternalError);
  }
  const FolderStatus folder =
      claim_output_folder(view.string(), /*chosen=*/false, view_outputs(), error);
  if (folder != FolderStatus::kOk) {
    std::fprintf(stderr, "softplan view: %s\n", error.c_str());
    return to_int(folder == FolderStatus::kRefused ? ExitCode::kBadInput
                                                   : ExitCode::kInternalError);
  }
  const std::string glb_text(glb->begin(), glb->end());
  const bool written =
      write_file_atomically((view / "run.glb").string(), glb_text, error) &&
      write_file_atomically((view / "run_glb.js").string(),
                            "window.SOFTPLAN_GLB = \"" + base64(glb.value()) + "\";\n", error) &&
      write_file_atomically((view / "index.html").string(), kViewPageHtml, error) &&
      copy_three(view, error);
  if (!written) {
    std::fprintf(stderr, "softplan view: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  clock.stage("write view/");
  if (args.verbosity.quiet) return to_int(ExitCode::kSuccess);
  std::printf(
      "view: %s (%zu frames, run.glb %.1f MB; open it in a browser, or run.glb in "
      "Blender)\n",
      (view / "index.html").string().c_str(), log->frames.size(),
      static_cast<double>(glb->size()) / 1e6);
  return to_int(ExitCode::kSuccess);
}

}  // namespace

void register_view_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write RUN_DIR/view/index.html: an interactive replay (body, obstacles, roadmap, "
      "time slider, orbit) that opens from file://, and RUN_DIR/view/run.glb");
  cmd->add_option("run_dir", args->run_dir, "A run folder made with `softplan run --frames`")
      ->required();
  cmd->add_option("--scene", args->scene_path,
                  "The run's scene (default: the path its log records)");
  cmd->add_option("--width", args->width,
                  "Aspect of the initial view: width (default: render.width)")
      ->transform(whole_number(1, 16384));
  cmd->add_option("--height", args->height, "Aspect of the initial view: height")
      ->transform(whole_number(1, 16384));
  add_verbosity_flags(*cmd, args->verbosity);
  cmd->callback([args, &context] { context.exit_code = view_command(*args); });
}

}  // namespace softplan::app
