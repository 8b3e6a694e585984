// A planning run driven through the run API alone (no files) gives the same trajectory as
// `softplan run` on the same scene and seed, bit for bit, and the same report apart from the
// wall-clock timings.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run/report_names.hpp"
#include "run/run_test_support.hpp"
#include "softplan/run/report_json.hpp"
#include "support/cli.hpp"
#include "support/json_schema.hpp"

namespace softplan::run {
namespace {

namespace fs = std::filesystem;
using test_support::run_cli;
using test_support::shell_quote;

// The trajectory.csv row a record becomes, as numbers.
std::vector<double> row_of(const StepRecord& r) {
  return {r.time,
          r.centroid.x,
          r.centroid.y,
          r.centroid.z,
          r.volume_ratio,
          r.max_spring_strain,
          static_cast<double>(r.contacts),
          r.kinetic_energy,
          static_cast<double>(r.tunnelled_nodes),
          static_cast<double>(r.segment_from),
          static_cast<double>(r.segment_to),
          r.returning ? 1.0 : 0.0};
}

std::vector<std::vector<double>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');)
      row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json without_timings(nlohmann::json report) {
  report.erase("wall_seconds");
  report["roadmap"].erase("plan_seconds");
  report.erase("scene");  // the CLI's path spelling
  return report;
}

void expect_api_matches_cli(const std::string& scene_name, ReturnMode mode) {
  const std::string path = std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + scene_name;
  Result<Scene> scene = load_scene(path);
  ASSERT_TRUE(scene.ok());
  RunContext context = test::make_context(scene.value());
  std::vector<std::vector<double>> api_rows;
  StepCallback collect([&](const StepRecord& r) { api_rows.push_back(row_of(r)); });
  RunObserver* observers[] = {&collect};
  PlanningOptions options;
  options.return_mode = mode;
  const RunResult result = run_planning(context, options, observers);

  // Per process and mode: ctest runs the cases of this file (and other checkouts) side by side.
  const fs::path out = fs::temp_directory_path() /
                       ("softplan_api_cli_" + scene_name + "_" +
                        std::string(kReturnModes.name(mode)) + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const test_support::CommandResult cli =
      run_cli("run " + shell_quote(path) + " --return " + std::string(kReturnModes.name(mode)) +
              " --out " + shell_quote(out.string()));
  ASSERT_EQ(cli.exit_code, static_cast<int>(exit_code(result.outcome))) << cli.output;

  const std::vector<std::vector<double>> cli_rows = read_csv(out / "trajectory.csv");
  ASSERT_EQ(cli_rows.size(), api_rows.size());
  for (std::size_t i = 0; i < api_rows.size(); ++i) {
    ASSERT_EQ(cli_rows[i], api_rows[i]) << "row " << i;  // exact: the CSV round-trips doubles
  }
  std::ifstream report_file(out / "report.json");
  const nlohmann::json cli_report = nlohmann::json::parse(report_file);
  EXPECT_EQ(without_timings(cli_report),
            without_timings(nlohmann::json::parse(report_json(result))));
  EXPECT_EQ(test_support::json_schema_errors(out.string(), true), "");
  fs::remove_all(out);
}

TEST(RunApiMatchesCli, NarrowGap) { expect_api_matches_cli("narrow_gap.yaml", ReturnMode::kDrive); }

TEST(RunApiMatchesCli, DetourWithSnapshotRestore) {
  expect_api_matches_cli("detour.yaml", ReturnMode::kRestore);
}

}  // namespace
}  // namespace softplan::run
