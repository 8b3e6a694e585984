// `softplan export RUN_DIR --format vtk [--output DIR]`: the run's frame log as files other tools
// open (docs/export.md). For now one format, a ParaView time series (vtk_export.hpp) in
// RUN_DIR/vtk/: run.pvd, body_NNNNN.vtp per frame, obstacles.vtp, and per soft obstacle K
// soft_obstacle_K.pvd with soft_obstacle_K_NNNNN.vtp per frame.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "app/cli_support.hpp"
#include "base/output_file.hpp"
#include "run/output_folder.hpp"
#include "run/run_directory.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/vtk_export.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::app {
using run::FolderStatus;
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormats = "vtk";

struct ExportArgs {
  std::string run_dir;
  std::string format;
  std::string out_dir;     // default RUN_DIR/vtk
  std::string scene_path;  // default: the path the log records
  Verbosity verbosity;
};

int fail(ExitCode code, const std::vector<Diagnostic>& diagnostics) {
  print_diagnostics(diagnostics);
  return to_int(code);
}

int fail(ExitCode code, const std::string& message) {
  std::fprintf(stderr, "softplan export: %s\n", message.c_str());
  return to_int(code);
}

std::string body_file(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "body_%05zu.vtp", index);
  return name;
}

// A file name this command writes per frame (body_ or soft_obstacle_K_, five or more digits,
// .vtp).
bool is_body_file(const std::string& name) {
  std::string prefix = "body_";
  const std::string obstacle = "soft_obstacle_";
  if (name.compare(0, obstacle.size(), obstacle) == 0) {
    const std::size_t bar = name.find('_', obstacle.size());
    if (bar == std::string::npos || bar == obstacle.size()) return false;
    const std::string k = name.substr(obstacle.size(), bar - obstacle.size());
    if (k.find_first_not_of("0123456789") != std::string::npos) return false;
    prefix = name.substr(0, bar + 1);
  }
  const std::string suffix = ".vtp";
  if (name.size() < prefix.size() + 5 + suffix.size()) return false;
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - 4);
  return digits.find_first_not_of("0123456789") == std::string::npos;
}

// What the first pass learns: the frame count, and where moving obstacles are at the first frame.
struct LogSummary {
  std::size_t frames = 0;
  double first_world_time = 0.0;
  std::string scene_path;                          // as the log records it
  std::vector<render::LoggedBody> soft_obstacles;  // as the log records them
};

Result<LogSummary> summarize_log(const std::string& path) {
  Result<render::FrameLogReader> log = render::FrameLogReader::open(path);
  if (!log.ok()) return Result<LogSummary>::failure(log.diagnostics());
  LogSummary summary;
  summary.scene_path = log->header().scene_path;
  summary.soft_obstacles = log->header().soft_obstacles;
  render::LoggedFrame frame;
  for (;;) {
    Result<bool> next = log->next(frame);
    if (!next.ok()) return Result<LogSummary>::failure(next.diagnostics());
    if (!next.value()) {
      std::vector<Diagnostic> notices;
      if (log->truncated()) {
        notices.push_back(make_notice({path, 0, 0}, "",
                                      "ends in a partial record (the run was cut short); "
                                      "exported the complete frames"));
      }
      return Result<LogSummary>(std::move(summary), std::move(notices));
    }
    std::vector<Diagnostic> bad = render::check_exportable(frame, path);
    if (!bad.empty()) return Result<LogSummary>::failure(std::move(bad));
    if (summary.frames++ == 0) {
      // The simulator's clock where the log has it (moving obstacles follow it), else the run's.
      const bool has_world = frame.status && frame.status->world_time >= 0.0;
      summary.first_world_time = has_world ? frame.status->world_time : frame.time;
    }
  }
}

// RUN_DIR must be a folder holding a frame log; the message says how to make one.
std::optional<std::string> check_run_dir(const std::string& run_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec))
    return run_dir + " is not a folder (expected the --out folder of `softplan run --frames`)";
  const fs::path log = fs::path(run_dir) / render::kFrameLogFileName;
  if (!fs::exists(fs::symlink_status(log, ec)))
    return run_dir + " has no " + render::kFrameLogFileName +
           ": make the run with --frames (softplan run SCENE --out " + run_dir +
           " --frames), which logs every frame for render, view and export";
  return std::nullopt;
}

// The collections' entries: the body's and each soft obstacle's.
struct ExportedSeries {
  std::vector<render::VtkDataSet> body;
  std::vector<std::vector<render::VtkDataSet>> soft_obstacles;
};

// One body's file of one frame, its velocity from the frames on either side (null at the ends).
std::optional<Diagnostic> write_frame_file(const std::string& log_path, std::span<const Face> faces,
                                           const render::LoggedFrame* before,
                                           const render::LoggedFrame& at,
                                           const render::LoggedFrame* after, const fs::path& file,
                                           std::string& error) {
  Result<std::vector<Vec3>> v = render::frame_velocities(before, at, after);
  if (!v.ok()) {
    Diagnostic d = v.diagnostics().front();
    d.where = SourceLocation{log_path, 0, 0};
    return d;
  }
  // Made again at will from the log: no sync per frame (as for PNG frames).
  if (!write_file_atomically(file.string(), render::body_polydata(faces, at, v.value()), error,
                             Durability::kProcess)) {
    return make_error(SourceLocation{file.string(), 0, 0}, "", error);
  }
  return std::nullopt;
}

// Each soft obstacle's file of frame k (soft_obstacle_J_NNNNN.vtp), added to its series.
std::optional<Diagnostic> write_obstacle_files(const std::string& log_path,
                                               const render::FrameLogHeader& header, std::size_t k,
                                               const render::LoggedFrame* before,
                                               const render::LoggedFrame& at,
                                               const render::LoggedFrame* after,
                                               const fs::path& out, ExportedSeries& series,
                                               std::string& error) {
  for (std::size_t j = 0; j < header.soft_obstacles.size(); ++j) {
    const render::LoggedFrame b =
        before ? render::soft_obstacle_frame(*before, j) : render::LoggedFrame{};
    const render::LoggedFrame a = render::soft_obstacle_frame(at, j);
    const render::LoggedFrame c =
        after ? render::soft_obstacle_frame(*after, j) : render::LoggedFrame{};
    const std::string name = render::soft_obstacle_file(j, k);
    if (std::optional<Diagnostic> bad =
            write_frame_file(log_path, header.soft_obstacles[j].faces, before ? &b : nullptr, a,
                             after ? &c : nullptr, out / name, error)) {
      return bad;
    }
    series.soft_obstacles[j].push_back({at.time, name});
  }
  return std::nullopt;
}

// Writes body_NNNNN.vtp (and each soft obstacle's file) for every frame of the log; the
// collections' entries, or the first error (`error` set for a write failure).
Result<ExportedSeries> write_body_frames(const std::string& log_path, std::size_t count,
                                         const fs::path& out, std::string& error) {
  using Frames = Result<ExportedSeries>;
  Result<render::FrameLogReader> log = render::FrameLogReader::open(log_path);
  if (!log.ok()) return Frames::failure(log.diagnostics());
  const render::FrameLogHeader& header = log->header();
  render::LoggedFrame before;
  render::LoggedFrame at;
  render::LoggedFrame after;
  ExportedSeries series;
  series.soft_obstacles.resize(header.soft_obstacles.size());
  Result<bool> next = log->next(at);
  for (std::size_t k = 0; next.ok() && next.value() && k < count; ++k) {
    next = k + 1 < count ? log->next(after) : Result<bool>(false);
    if (!next.ok()) break;
    const render::LoggedFrame* prev = k > 0 ? &before : nullptr;
    const render::LoggedFrame* following = next.value() ? &after : nullptr;
    const std::string name = body_file(k);
    if (std::optional<Diagnostic> bad =
            write_frame_file(log_path, header.faces, prev, at, following, out / name, error)) {
      return *bad;
    }
    if (std::optional<Diagnostic> bad =
            write_obstacle_files(log_path, header, k, prev, at, following, out, series, error)) {
      return *bad;
    }
    series.body.push_back({at.time, name});
    std::swap(before, at);
    std::swap(at, after);
  }
  if (!next.ok()) return Frames::failure(next.diagnostics());
  if (series.body.size() != count)
    return make_error(SourceLocation{log_path, 0, 0}, "",
                      "the log changed while it was read (" + std::to_string(series.body.size()) +
                          " frames, " + std::to_string(count) + " before)");
  return series;
}

// Each soft obstacle's collection, soft_obstacle_K.pvd, naming it.
bool write_obstacle_collections(const fs::path& out, const LogSummary& summary,
                                const ExportedSeries& series, std::string& error) {
  for (std::size_t j = 0; j < series.soft_obstacles.size(); ++j) {
    const std::string comment =
        "softplan soft obstacle " + std::to_string(j) + ": " + summary.soft_obstacles[j].name;
    if (!write_file_atomically((out / render::soft_obstacle_collection_file(j)).string(),
                               render::vtk_collection(series.soft_obstacles[j], comment), error)) {
      return false;
    }
  }
  return true;
}

// The frames a longer export left in `dir` beyond this one's: listed in its manifest, so
// softplan's to remove; the manifest then lists what is there.
bool remove_stale_frames(const fs::path& dir, const std::vector<std::string>& written,
                         std::string& error) {
  std::set<std::string> listed;
  if (run::read_output_manifest(dir.string(), listed, error) != FolderStatus::kOk) return false;
  const std::set<std::string> keep(written.begin(), written.end());
  bool removed = false;
  for (auto it = listed.begin(); it != listed.end();) {
    if (is_body_file(*it) && keep.count(*it) == 0) {
      std::error_code ec;
      fs::remove(dir / *it, ec);
      if (ec) {
        error = "cannot remove " + (dir / *it).string() + ": " + ec.message();
        return false;
      }
      it = listed.erase(it);
      removed = true;
    } else {
      ++it;
    }
  }
  return !removed || run::write_output_manifest(dir.string(), listed, error);
}

std::uintmax_t folder_bytes(const fs::path& dir, const std::vector<std::string>& names) {
  std::uintmax_t total = 0;
  for (const std::string& name : names) {
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(dir / name, ec);
    if (!ec) total += size;
  }
  return total;
}

// The output folder claimed for `names` (the manifest rules of render and view): exit code or 0.
int claim(const ExportArgs& args, const fs::path& out, const std::vector<std::string>& names) {
  std::string error;
  const FolderStatus folder =
      run::claim_output_folder(out.string(), /*chosen=*/!args.out_dir.empty(), names, error);
  if (folder == FolderStatus::kOk) return 0;
  return fail(folder == FolderStatus::kRefused ? ExitCode::kBadInput : ExitCode::kInternalError,
              error);
}

int write_export(const ExportArgs& args, const Scene& scene, const LogSummary& summary,
                 const std::string& log_path) {
  const fs::path out =
      args.out_dir.empty() ? fs::path(args.run_dir) / "vtk" : fs::path(args.out_dir);
  std::vector<std::string> names{"run.pvd", "obstacles.vtp"};
  for (std::size_t k = 0; k < summary.frames; ++k) names.push_back(body_file(k));
  for (std::size_t j = 0; j < summary.soft_obstacles.size(); ++j) {
    names.push_back(render::soft_obstacle_collection_file(j));
    for (std::size_t k = 0; k < summary.frames; ++k)
      names.push_back(render::soft_obstacle_file(j, k));
  }
  if (const int code = claim(args, out, names); code != 0) return code;
  std::string error;
  Result<ExportedSeries> frames = write_body_frames(log_path, summary.frames, out, error);
  if (!frames.ok())
    return fail(error.empty() ? ExitCode::kBadInput : ExitCode::kInternalError,
                frames.diagnostics());
  const bool written =
      write_file_atomically((out / "obstacles.vtp").string(),
                            render::obstacles_polydata(scene, summary.first_world_time), error) &&
      write_file_atomically((out / "run.pvd").string(), render::vtk_collection(frames->body),
                            error) &&
      write_obstacle_collections(out, summary, frames.value(), error) &&
      remove_stale_frames(out, names, error);
  if (!written) return fail(ExitCode::kInternalError, error);
  if (args.verbosity.quiet) return to_int(ExitCode::kSuccess);
  std::printf(
      "export: %s (%zu frames, %.1f MB in all; open run.pvd and obstacles.vtp in ParaView)\n",
      (out / "run.pvd").string().c_str(), summary.frames,
      static_cast<double>(folder_bytes(out, names)) / 1e6);
  for (std::size_t j = 0; j < summary.soft_obstacles.size(); ++j) {
    std::printf("export: soft obstacle %s: %s\n", summary.soft_obstacles[j].name.c_str(),
                (out / render::soft_obstacle_collection_file(j)).string().c_str());
  }
  return to_int(ExitCode::kSuccess);
}

int export_command(const ExportArgs& args) {
  if (args.format != kFormats) {
    return fail(ExitCode::kBadInput,
                "--format: unknown format `" + args.format + "`; expected one of: " + kFormats);
  }
  if (std::optional<std::string> bad = check_run_dir(args.run_dir))
    return fail(ExitCode::kBadInput, *bad);
  // A run still writing RUN_DIR is not read half-way (and its lock guards RUN_DIR/vtk).
  run::RunDirectory run_lock;
  std::string error;
  if (!run_lock.lock(args.run_dir, error))
    return fail(run_lock.refused() ? ExitCode::kBadInput : ExitCode::kInternalError, error);
  const std::string log_path = (fs::path(args.run_dir) / render::kFrameLogFileName).string();
  StageClock clock("export", args.verbosity);
  Result<LogSummary> summary = summarize_log(log_path);
  if (!summary.ok()) return fail(ExitCode::kBadInput, summary.diagnostics());
  print_diagnostics(summary.diagnostics(), args.verbosity);
  clock.stage("read the frame log");
  if (summary->frames == 0)
    return fail(ExitCode::kBadInput,
                log_path + " holds no complete frame (the run ended before its first)");
  std::optional<Scene> scene = load_logged_scene(summary->scene_path, args.scene_path, "export");
  if (!scene) return to_int(ExitCode::kBadInput);
  const int code = write_export(args, *scene, summary.value(), log_path);
  clock.stage("write the export");
  return code;
}

}  // namespace

void register_export_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a finished run's frames (RUN_DIR/frames.bin) as files other tools open: --format "
      "vtk, a ParaView time series (run.pvd, one .vtp per frame, obstacles.vtp)");
  cmd->add_option("run_dir", args->run_dir, "A run folder made with `softplan run --frames`")
      ->required();
  cmd->add_option("--format", args->format, std::string("Output format: ") + kFormats)->required();
  cmd->add_option("--output", args->out_dir, "Folder for the files (default RUN_DIR/vtk)");
  cmd->add_option("--scene", args->scene_path,
                  "The run's scene, for the obstacles (default: the path its log records)");
  add_verbosity_flags(*cmd, args->verbosity);
  cmd->callback([args, &context] { context.exit_code = export_command(*args); });
}

}  // namespace softplan::app
