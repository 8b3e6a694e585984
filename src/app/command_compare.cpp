// `softplan compare SCENE [--backends native,bullet] [--seed N] [--planner P] [--frames]
// [--out DIR]`: runs one scene on each backend
// through the run layer and prints a side-by-side table (outcome, simulated and wall time, steps
// per second, final and minimum V/V0, max spring strain, max penetration; path length and replans
// for a planning scene), and writes the same to DIR/compare.json (docs/compare.schema.json). Each
// backend's run directory (report.json, trajectory.csv; frames/ and frames.bin with --frames) is
// DIR/<backend>/, the same as `softplan run --backend B --out DIR/B` writes. A backend that goes
// unstable is a column that says so, not a crash; bad input exits 2 with the located error.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_support.hpp"
#include "app/run_frames.hpp"
#include "plan/planner_registry.hpp"
#include "run/output_folder.hpp"
#include "run/report_names.hpp"
#include "run/run_directory.hpp"
#include "run/run_outputs.hpp"
#include "scene/scene_enums.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/base/result.hpp"
#include "softplan/base/version.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::app {
using run::claim_output_folder;
using run::FolderStatus;
using run::kReportFileName;
using run::kTrajectoryFileName;
using run::run_into_directory;
using run::RunDirectory;
using run::write_text_file;
namespace {

// Bumped on any change of compare.json's keys or their meaning.
// 2: the outcome names of the failure taxonomy; 3: `tunnelled`, the swept max_penetration,
// tunnelled_nodes and warnings per backend; 4: soft_obstacles per backend.
constexpr int kCompareSchemaVersion = 4;
constexpr const char* kCompareFileName = "compare.json";

struct CompareArgs {
  std::string scene_path;
  std::string backends = "native,bullet";
  std::string out_dir;  // "" = runs/compare/<scene file stem>
  bool strict = false;
  // The same meaning as on `run`: the scene's own when not given.
  std::optional<unsigned> seed;
  std::string planner;
  bool frames = false;
  std::string gl = "auto";
  Verbosity verbosity;
};

// The comparison's folder: --out, or runs/compare/<scene file stem>.
std::string compare_folder(const CompareArgs& args) {
  if (!args.out_dir.empty()) return args.out_dir;
  return (std::filesystem::path("runs") / "compare" / std::filesystem::path(args.scene_path).stem())
      .string();
}

// One column of the table: a backend's run.
struct BackendColumn {
  std::string backend;
  run::RunResult result;

  [[nodiscard]] double steps_per_second() const {
    const run::RunStats& s = result.stats;
    return s.wall_seconds > 0.0 ? static_cast<double>(s.steps) / s.wall_seconds : 0.0;
  }
  [[nodiscard]] std::string outcome() const {
    return std::string(run::kRunOutcomes.name(result.outcome));
  }
  // Why it ended: the unstable status's sentence, the planner's reason.
  [[nodiscard]] std::string message() const {
    return result.instability ? result.instability->message : result.message;
  }
};

std::vector<std::string> split_backends(const std::string& list) {
  std::vector<std::string> names;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (!name.empty()) names.push_back(name);
  }
  return names;
}

nlohmann::json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string number(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// One backend's cells of the soft-obstacle rows (four per obstacle, in `rows`): "-" for an
// obstacle the backend did not report.
template <class Row>
void add_world_cells(const std::vector<run::SoftObstacleStats>& stats, std::size_t count,
                     std::span<Row> rows) {
  for (std::size_t i = 0; i < count && 4 * i + 3 < rows.size(); ++i) {
    const bool known = i < stats.size();
    rows[4 * i].cells.push_back(known ? number(stats[i].max_spring_strain, 4) : "-");
    rows[4 * i + 1].cells.push_back(known ? number(stats[i].min_volume_ratio, 4) : "-");
    rows[4 * i + 2].cells.push_back(known ? number(stats[i].max_displacement, 4) : "-");
    rows[4 * i + 3].cells.push_back(known ? number(stats[i].energy_absorbed, 4) : "-");
  }
}

nlohmann::json soft_obstacles_json(const std::vector<run::SoftObstacleStats>& stats) {
  nlohmann::json out = nlohmann::json::array();
  for (const run::SoftObstacleStats& o : stats)
    out.push_back({{"name", o.name},
                   {"max_spring_strain", finite_or_null(o.max_spring_strain)},
                   {"min_volume_ratio", finite_or_null(o.min_volume_ratio)},
                   {"max_displacement", finite_or_null(o.max_displacement)},
                   {"energy_absorbed", finite_or_null(o.energy_absorbed)}});
  return out;
}

void print_table(const Scene& scene, const std::vector<BackendColumn>& columns) {
  struct Row {
    std::string label;
    std::vector<std::string> cells;
  };
  std::vector<Row> rows = {{"outcome", {}},           {"simulated time (s)", {}},
                           {"wall time (s)", {}},     {"steps per second", {}},
                           {"final V/V0", {}},        {"min V/V0", {}},
                           {"max spring strain", {}}, {"max penetration (m)", {}}};
  const bool planning = scene.task.has_value();
  if (planning) {
    rows.push_back({"path length (m)", {}});
    rows.push_back({"replans", {}});
  }
  // Per soft obstacle (scene order), four rows: the same for every backend's column.
  const std::size_t world_rows = rows.size();
  for (const SoftObstacle& o : scene.soft_obstacles) {
    rows.push_back({o.name + " max strain", {}});
    rows.push_back({o.name + " min V/V0", {}});
    rows.push_back({o.name + " max displacement (m)", {}});
    rows.push_back({o.name + " energy (J)", {}});
  }
  for (const BackendColumn& c : columns) {
    add_world_cells(c.result.stats.soft_obstacles, scene.soft_obstacles.size(),
                    std::span<Row>(rows).subspan(world_rows));
    std::size_t r = 0;
    const run::RunStats& s = c.result.stats;
    rows[r++].cells.push_back(c.outcome());
    rows[r++].cells.push_back(number(s.sim_seconds, 3));
    rows[r++].cells.push_back(number(s.wall_seconds, 3));
    rows[r++].cells.push_back(number(c.steps_per_second(), 0));
    rows[r++].cells.push_back(number(s.final_volume_ratio, 4));
    rows[r++].cells.push_back(number(s.min_volume_ratio, 4));
    rows[r++].cells.push_back(number(s.max_spring_strain, 4));
    rows[r++].cells.push_back(number(s.max_penetration, 5));
    if (c.result.planning) {
      rows[r++].cells.push_back(number(c.result.planning->path_length(), 3));
      rows[r++].cells.push_back(std::to_string(c.result.planning->replans));
    }
  }
  std::size_t label_width = 0;
  for (const Row& row : rows) label_width = std::max(label_width, row.label.size());
  std::vector<std::size_t> widths;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    std::size_t w = columns[k].backend.size();
    for (const Row& row : rows) w = std::max(w, row.cells[k].size());
    widths.push_back(w);
  }
  std::printf("%s (%s)\n", scene.name.c_str(), planning ? "planning" : "free run");
  std::printf("%-*s", static_cast<int>(label_width), "");
  for (std::size_t k = 0; k < columns.size(); ++k) {
    std::printf("  %*s", static_cast<int>(widths[k]), columns[k].backend.c_str());
  }
  std::printf("\n");
  for (const Row& row : rows) {
    std::printf("%-*s", static_cast<int>(label_width), row.label.c_str());
    for (std::size_t k = 0; k < row.cells.size(); ++k) {
      std::printf("  %*s", static_cast<int>(widths[k]), row.cells[k].c_str());
    }
    std::printf("\n");
  }
  for (const BackendColumn& c : columns) {
    if (!c.result.success()) {
      std::printf("%s: %s\n", c.backend.c_str(), c.message().c_str());
    }
  }
}

nlohmann::json to_json(const Scene& scene, const std::vector<BackendColumn>& columns) {
  nlohmann::json backends = nlohmann::json::array();
  for (const BackendColumn& c : columns) {
    const run::RunStats& s = c.result.stats;
    nlohmann::json b = {{"backend", c.backend},
                        {"outcome", c.outcome()},
                        {"message", c.message()},
                        {"simulated_seconds", finite_or_null(s.sim_seconds)},
                        {"wall_seconds", finite_or_null(s.wall_seconds)},
                        {"steps", s.steps},
                        {"steps_per_second", finite_or_null(c.steps_per_second())},
                        {"final_volume_ratio", finite_or_null(s.final_volume_ratio)},
                        {"min_volume_ratio", finite_or_null(s.min_volume_ratio)},
                        {"max_spring_strain", finite_or_null(s.max_spring_strain)},
                        {"max_penetration", finite_or_null(s.max_penetration)},
                        {"tunnelled_nodes", s.tunnelled_nodes},
                        {"warnings", c.result.warnings},
                        {"soft_obstacles", soft_obstacles_json(s.soft_obstacles)}};
    if (c.result.planning) {
      b["path_length"] = finite_or_null(c.result.planning->path_length());
      b["replans"] = c.result.planning->replans;
    }
    backends.push_back(std::move(b));
  }
  return {{"schema_version", kCompareSchemaVersion},
          {"softplan_version", std::string(softplan_version())},
          {"scene", scene.source_path},
          {"scene_name", scene.name},
          {"planning", scene.task.has_value()},
          {"backends", std::move(backends)}};
}

// Every backend name is checked (and the scene's runnability) before anything runs.
std::vector<Diagnostic> check_backends(const std::vector<std::string>& backends,
                                       const Scene& scene) {
  std::vector<Diagnostic> errors;
  if (backends.empty()) {
    errors.push_back(make_error({}, "--backends", "no backend given (e.g. native,bullet)"));
  }
  for (std::size_t k = 0; k < backends.size(); ++k) {
    const std::string& name = backends[k];
    if (std::optional<Diagnostic> bad = check_backend_name(name, {}, "--backends")) {
      errors.push_back(std::move(*bad));
    } else if (std::find(backends.begin(), backends.begin() + static_cast<std::ptrdiff_t>(k),
                         name) != backends.begin() + static_cast<std::ptrdiff_t>(k)) {
      // Both columns would be written to the same DIR/<backend>/.
      errors.push_back(make_error({}, "--backends", "backend `" + name + "` is listed twice"));
    }
  }
  if (errors.empty()) {
    const std::vector<Diagnostic> body = run::check_runnable(scene);
    errors.insert(errors.end(), body.begin(), body.end());
  }
  return errors;
}

// One backend's run into DIR/<backend>/; the exit code when it could not be made.
// What DIR/<backend>/ holds: what `run` writes there with the same flags.
std::vector<std::string> backend_outputs(const CompareArgs& args) {
  std::vector<std::string> names{kReportFileName, kTrajectoryFileName, run::kSoftObstaclesFileName};
  if (args.frames) names.insert(names.end(), {"frames", render::kFrameLogFileName});
  return names;
}

// A frame-writing failure: the scene's camera is bad input; anything else is the environment's.
int frames_failure(const std::vector<Diagnostic>& diagnostics) {
  print_diagnostics(diagnostics);
  const bool camera = std::any_of(diagnostics.begin(), diagnostics.end(), [](const Diagnostic& d) {
    return d.severity == Severity::kError && d.key.rfind("render.camera", 0) == 0;
  });
  return to_int(camera ? ExitCode::kBadInput : ExitCode::kInternalError);
}

run::RunOverrides backend_overrides(const CompareArgs& args, const std::string& name) {
  run::RunOverrides overrides;
  overrides.backend = name;
  overrides.seed = args.seed;
  if (!args.planner.empty()) overrides.planner = kPlannerKinds.parse(args.planner);
  return overrides;
}

std::optional<int> run_backend(const Scene& scene, const CompareArgs& args, const std::string& name,
                               const std::string& out_dir, BackendColumn& column) {
  column.backend = name;
  Result<run::RunContext> context = run::RunContext::create(scene, backend_overrides(args, name));
  print_diagnostics(context.diagnostics(), args.verbosity);
  if (!context.ok()) return to_int(ExitCode::kBadInput);
  std::string error;
  const std::string dir = (std::filesystem::path(out_dir) / name).string();
  // A folder of softplan's own inside the comparison's, with its own manifest.
  const FolderStatus sub = claim_output_folder(dir, /*chosen=*/false, backend_outputs(args), error);
  if (sub != FolderStatus::kOk) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return to_int(sub == FolderStatus::kRefused ? ExitCode::kBadInput : ExitCode::kInternalError);
  }
  std::unique_ptr<RunFrames> frames;
  std::vector<run::RunObserver*> observers;
  if (args.frames) {
    FrameOptions options;
    options.gl = *render::kGlBackends.parse(args.gl);
    Result<std::unique_ptr<RunFrames>> made = RunFrames::create(context.value(), dir, options);
    if (!made) return frames_failure(made.diagnostics());
    frames = std::move(made).value();
    observers.push_back(frames.get());
  }
  StageClock clock("compare", args.verbosity);
  if (!run_into_directory(context.value(), {}, dir, observers, column.result, error)) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  clock.stage(name + ": run");
  if (frames) {
    Result<std::string> done = frames->finish();
    if (!done) return frames_failure(done.diagnostics());
    if (!args.verbosity.quiet) std::printf("%s frames: %s\n", name.c_str(), done->c_str());
    clock.stage(name + ": finish the frames");
  }
  if (column.result.outcome == run::RunOutcome::kBadInput) {
    // The task's start or goal is not clear of the obstacles: the scene is at fault.
    std::fprintf(stderr, "%s: error: task: %s\n", scene.source_path.c_str(),
                 column.result.message.c_str());
    return to_int(ExitCode::kBadInput);
  }
  return std::nullopt;
}

int run_compare(const CompareArgs& args) {
  Result<Scene> loaded = load_scene(args.scene_path);
  print_diagnostics(loaded.diagnostics(), args.verbosity);
  if (!loaded.ok()) return to_int(ExitCode::kBadInput);
  const Scene& scene = loaded.value();
  if (!scene.task && !args.planner.empty()) {
    print_flag_notice("compare", "--planner",
                      "has no effect on a scene without a task (a free run); ignored");
  }
  const std::string out_dir = compare_folder(args);

  const std::vector<std::string> backends = split_backends(args.backends);
  const std::vector<Diagnostic> errors = check_backends(backends, scene);
  if (!errors.empty()) {
    print_diagnostics(errors);
    return to_int(ExitCode::kBadInput);
  }

  // The folder is this comparison's alone; an earlier run's files go to previous/, and a folder
  // holding anything softplan did not write is refused (bad input).
  RunDirectory directory;
  std::string claim_error;
  std::vector<std::string> outputs{kCompareFileName};
  outputs.insert(outputs.end(), backends.begin(), backends.end());
  if (!directory.claim(out_dir, outputs, claim_error)) {
    std::fprintf(stderr, "softplan: %s\n", claim_error.c_str());
    return to_int(directory.refused() ? ExitCode::kBadInput : ExitCode::kInternalError);
  }
  std::vector<BackendColumn> columns;
  for (const std::string& name : backends) {
    BackendColumn column;
    if (const std::optional<int> failed = run_backend(scene, args, name, out_dir, column))
      return *failed;
    columns.push_back(std::move(column));
  }

  if (!args.verbosity.quiet) print_table(scene, columns);
  std::string error;
  const std::string text =
      to_json(scene, columns).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  if (!write_text_file(out_dir, kCompareFileName, text, error)) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  if (!args.verbosity.quiet) {
    std::printf("wrote %s\n", (std::filesystem::path(out_dir) / kCompareFileName).string().c_str());
  }
  std::vector<std::string> warnings;
  for (const BackendColumn& c : columns) {
    for (const std::string& w : c.result.warnings) warnings.push_back(c.backend + ": " + w);
  }
  return strict_exit(args.strict, warnings, to_int(ExitCode::kSuccess));
}

}  // namespace

void register_compare_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Run one scene on each backend and print the results side by side");
  cmd->add_option("scene", args->scene_path, "Scene YAML file")->required();
  cmd->add_option("--backends", args->backends, "Comma-separated backends (default native,bullet)");
  cmd->add_option("--out", args->out_dir,
                  "Folder for compare.json and each backend's run folder DIR/<backend>/ "
                  "(default: runs/compare/<scene name>)");
  add_seed_option(*cmd, args->seed);
  add_planner_option(*cmd, args->planner);
  cmd->add_flag("--frames", args->frames,
                "Render each backend's run as `softplan run --frames` does: DIR/<backend>/frames/ "
                "and DIR/<backend>/frames.bin");
  add_gl_option(*cmd, args->gl, "With --frames: ");
  cmd->add_flag("--strict", args->strict,
                "Exit 2 when any backend's run had warnings (compare.json lists them)");
  add_verbosity_flags(*cmd, args->verbosity);
  cmd->callback([args, &context] { context.exit_code = run_compare(*args); });
}

}  // namespace softplan::app
