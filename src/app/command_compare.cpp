// `softplan compare SCENE [--backends native,bullet] [--out DIR]`: runs one scene on each backend
// and prints a side-by-side table (outcome, simulated and wall time, steps per second, final and
// minimum V/V0, max spring strain, max penetration; path length and replans for a planning
// scene), and writes the same to DIR/compare.json. A scene without a task is a free run per
// backend (free_run.hpp), whose report and trajectory land in DIR/<backend>/. A backend that goes
// unstable is a column that says so, not a crash; bad input exits 2 with the located error.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_support.hpp"
#include "app/free_run.hpp"
#include "app/planning_run.hpp"
#include "app/run_report.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/material_monitor.hpp"
#include "softplan/sim/simulator.hpp"
#include "softplan/sim/soft_body_model.hpp"

namespace softplan::app {
namespace {

struct CompareArgs {
  std::string scene_path;
  std::string backends = "native,bullet";
  std::string out_dir = "out/compare";
};

// One column of the table.
struct BackendColumn {
  std::string backend;
  std::string outcome;  // planning outcome name, or "completed" / "unstable" for a free run
  std::string message;  // why it ended (the unstable status's sentence, the planner's reason)
  double sim_seconds = 0.0;
  double wall_seconds = 0.0;
  std::int64_t steps = 0;
  double final_volume_ratio = 1.0;
  double min_volume_ratio = 1.0;
  double max_strain = 0.0;
  double max_penetration = 0.0;
  bool planning = false;
  double path_length = 0.0;  // m, the last planned path's polyline
  int replans = 0;

  [[nodiscard]] double steps_per_second() const {
    return wall_seconds > 0.0 ? static_cast<double>(steps) / wall_seconds : 0.0;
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

// Per-step extremes, from the stats every backend reports.
struct Extremes {
  double min_volume_ratio = std::numeric_limits<double>::infinity();
  double max_strain = 0.0;
  double max_penetration = 0.0;
  void add(const Simulator& sim) {
    const StepStats& stats = sim.last_stats();
    min_volume_ratio = std::min(min_volume_ratio, stats.volume_ratio);
    max_strain = std::max(max_strain, stats.max_spring_strain);
    max_penetration = std::max(max_penetration, stats.max_penetration);
  }
};

// A scene without a task: free_run on this backend into DIR/<backend>/ (report.json,
// trajectory.csv); the column is read back from its report. Returns free_run's exit code.
int run_free(const Scene& scene, const std::string& out_dir, BackendColumn& column) {
  FreeRunOptions options;
  options.backend = column.backend;
  options.out_dir = (std::filesystem::path(out_dir) / column.backend).string();
  options.quiet = true;
  const int code = free_run(scene, options);
  if (code != to_int(ExitCode::kSuccess) && code != to_int(ExitCode::kUnstable)) return code;
  std::ifstream in(std::filesystem::path(options.out_dir) / kReportFileName);
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  if (report.is_discarded() || !report.is_object()) {
    std::fprintf(stderr, "%s/%s: error: unreadable run report\n", options.out_dir.c_str(),
                 kReportFileName);
    return to_int(ExitCode::kInternalError);
  }
  const auto get = [&report](const char* key) {
    const nlohmann::json& v = report.value(key, nlohmann::json());
    return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  const bool unstable = code == to_int(ExitCode::kUnstable);
  column.outcome = unstable ? "unstable" : "completed";
  column.message = "ran for simulation.max_time";
  if (unstable && report.contains("instability") && report["instability"].is_object()) {
    column.message = report["instability"].value("message", std::string("unstable"));
  }
  column.sim_seconds = get("simulated_seconds");
  column.wall_seconds = get("wall_seconds");
  column.steps = report.value("steps", std::int64_t{0});
  column.final_volume_ratio = get("final_volume_ratio");
  column.min_volume_ratio = get("min_volume_ratio");
  column.max_strain = get("max_spring_strain");
  column.max_penetration = get("max_penetration");
  return code;
}

void run_task(const Scene& scene, Simulator& sim, BackendColumn& column) {
  Extremes extremes;
  const PlanningResult result = run_planning(
      scene, sim, PlanningOptions{},
      [&extremes](double, const Simulator& s, const MaterialReading&) { extremes.add(s); });
  column.planning = true;
  column.outcome = planning_outcome_name(result.outcome);
  column.message = result.unstable ? result.unstable->message : result.message;
  column.sim_seconds = result.sim_seconds;
  column.wall_seconds = result.wall_seconds;
  column.steps = result.steps;
  column.min_volume_ratio = result.min_volume_ratio;
  column.max_strain = result.max_strain;
  column.max_penetration = extremes.max_penetration;
  column.replans = result.replans;
  for (std::size_t i = 1; i < result.path_positions.size(); ++i) {
    column.path_length += norm(result.path_positions[i] - result.path_positions[i - 1]);
  }
}

std::string number(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void print_table(const Scene& scene, const std::vector<BackendColumn>& columns) {
  struct Row {
    const char* label;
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
  for (const BackendColumn& c : columns) {
    std::size_t r = 0;
    rows[r++].cells.push_back(c.outcome);
    rows[r++].cells.push_back(number(c.sim_seconds, 3));
    rows[r++].cells.push_back(number(c.wall_seconds, 3));
    rows[r++].cells.push_back(number(c.steps_per_second(), 0));
    rows[r++].cells.push_back(number(c.final_volume_ratio, 4));
    rows[r++].cells.push_back(number(c.min_volume_ratio, 4));
    rows[r++].cells.push_back(number(c.max_strain, 4));
    rows[r++].cells.push_back(number(c.max_penetration, 5));
    if (planning) {
      rows[r++].cells.push_back(number(c.path_length, 3));
      rows[r++].cells.push_back(std::to_string(c.replans));
    }
  }
  std::size_t label_width = 0;
  for (const Row& row : rows) label_width = std::max(label_width, std::string(row.label).size());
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
    std::printf("%-*s", static_cast<int>(label_width), row.label);
    for (std::size_t k = 0; k < row.cells.size(); ++k) {
      std::printf("  %*s", static_cast<int>(widths[k]), row.cells[k].c_str());
    }
    std::printf("\n");
  }
  for (const BackendColumn& c : columns) {
    if (c.outcome != "completed" && c.outcome != "success") {
      std::printf("%s: %s\n", c.backend.c_str(), c.message.c_str());
    }
  }
}

nlohmann::json to_json(const Scene& scene, const std::vector<BackendColumn>& columns) {
  nlohmann::json backends = nlohmann::json::array();
  for (const BackendColumn& c : columns) {
    nlohmann::json b = {{"backend", c.backend},
                        {"outcome", c.outcome},
                        {"message", c.message},
                        {"simulated_seconds", finite_or_null(c.sim_seconds)},
                        {"wall_seconds", finite_or_null(c.wall_seconds)},
                        {"steps", c.steps},
                        {"steps_per_second", finite_or_null(c.steps_per_second())},
                        {"final_volume_ratio", finite_or_null(c.final_volume_ratio)},
                        {"min_volume_ratio", finite_or_null(c.min_volume_ratio)},
                        {"max_spring_strain", finite_or_null(c.max_strain)},
                        {"max_penetration", finite_or_null(c.max_penetration)}};
    if (c.planning) {
      b["path_length"] = finite_or_null(c.path_length);
      b["replans"] = c.replans;
    }
    backends.push_back(std::move(b));
  }
  return {{"scene", scene.source_path},
          {"scene_name", scene.name},
          {"planning", scene.task.has_value()},
          {"backends", std::move(backends)}};
}

int run_compare(const CompareArgs& args) {
  Result<Scene> loaded = load_scene(args.scene_path);
  print_diagnostics(loaded.diagnostics());
  if (!loaded.ok()) return to_int(ExitCode::kBadInput);
  const Scene& scene = loaded.value();

  // Every backend name is checked before anything runs.
  const std::vector<std::string> backends = split_backends(args.backends);
  const auto known = simulator_backend_names();
  std::vector<Diagnostic> errors;
  if (backends.empty()) {
    errors.push_back(make_error({}, "--backends", "no backend given (e.g. native,bullet)"));
  }
  for (const std::string& name : backends) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      errors.push_back(
          make_error({}, "--backends", "unknown backend `" + name + "`; expected one of: " + list));
    }
  }
  Result<SoftBodyModel> model = build_soft_body_model(scene);
  if (!model.ok()) {
    errors.insert(errors.end(), model.diagnostics().begin(), model.diagnostics().end());
  }
  if (!errors.empty()) {
    print_diagnostics(errors);
    return to_int(ExitCode::kBadInput);
  }

  std::vector<BackendColumn> columns;
  for (const std::string& name : backends) {
    BackendColumn column;
    column.backend = name;
    if (!scene.task) {
      const int code = run_free(scene, args.out_dir, column);
      if (code != to_int(ExitCode::kSuccess) && code != to_int(ExitCode::kUnstable)) return code;
      columns.push_back(std::move(column));
      continue;
    }
    Result<std::unique_ptr<Simulator>> sim = make_simulator(name, scene, model.value());
    print_diagnostics(sim.diagnostics());
    if (!sim.ok()) return to_int(ExitCode::kBadInput);
    run_task(scene, *sim.value(), column);
    column.final_volume_ratio = sim.value()->last_stats().volume_ratio;
    if (column.outcome == planning_outcome_name(PlanningOutcome::kBadInput)) {
      // The task's start or goal is not clear of the obstacles: the scene is at fault.
      std::fprintf(stderr, "%s: error: task: %s\n", scene.source_path.c_str(),
                   column.message.c_str());
      return to_int(ExitCode::kBadInput);
    }
    columns.push_back(std::move(column));
  }

  print_table(scene, columns);
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  const std::filesystem::path path = std::filesystem::path(args.out_dir) / "compare.json";
  std::ofstream out(path);
  out << to_json(scene, columns).dump(2) << "\n";
  if (ec || !out.good()) {
    std::fprintf(stderr, "%s: error: cannot write the comparison\n", path.string().c_str());
    return to_int(ExitCode::kInternalError);
  }
  std::printf("wrote %s\n", path.string().c_str());
  return to_int(ExitCode::kSuccess);
}

}  // namespace

void register_compare_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Run one scene on each backend and print the results side by side");
  cmd->add_option("scene", args->scene_path, "Scene YAML file")->required();
  cmd->add_option("--backends", args->backends, "Comma-separated backends (default native,bullet)");
  cmd->add_option("--out", args->out_dir, "Folder for compare.json (default out/compare)");
  cmd->callback([args, &context] { context.exit_code = run_compare(*args); });
}

}  // namespace softplan::app
