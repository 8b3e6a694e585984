// `softplan run` end to end on scenes with a task: the exit code, report.json and trajectory.csv.
// The shipped scene is copied with a level-2 icosphere (162 nodes) to keep the run short.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/cli.hpp"
#include "support/json_schema.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;

using test_support::CommandResult;
using test_support::run_cli;
using test_support::shell_quote;

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The shipped scene with `level: 3` replaced by `level: 2`, written next to the output.
fs::path small_copy(const std::string& scene, const fs::path& dir) {
  std::string text = read_file(fs::path(SOFTPLAN_SOURCE_DIR) / "scenes" / scene);
  const std::size_t at = text.find("level: 3");
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) text.replace(at, 8, "level: 2");
  fs::create_directories(dir);
  const fs::path out = dir / scene;
  std::ofstream(out) << text;
  return out;
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("softplan_run_cli_test_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(RunCliTest, NarrowGapReachesTheGoalAndReportsIt) {
  const fs::path dir = temp_dir("narrow_gap");
  const fs::path scene = small_copy("narrow_gap.yaml", dir);
  const fs::path out = dir / "out";
  const CommandResult r = run_cli("run " + shell_quote(scene.string()) + " --out " +
                                  shell_quote(out.string()) + " --seed 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json report = nlohmann::json::parse(read_file(out / "report.json"));
  EXPECT_EQ(report["outcome"], "success");
  EXPECT_EQ(report["success"], true);
  EXPECT_EQ(report["exit_code"], 0);
  EXPECT_EQ(report["backend"], "native");
  EXPECT_EQ(report["planner"], "prm");
  EXPECT_EQ(report["follower"], "hybrid");
  EXPECT_EQ(report["seed"], 1);
  EXPECT_EQ(report["nodes"], 162);
  EXPECT_LE(report["distance_to_goal"].get<double>(), report["goal_tolerance"].get<double>());
  EXPECT_LE(report["max_spring_strain"].get<double>(), 0.5);
  EXPECT_GE(report["min_volume_ratio"].get<double>(), 0.5);
  EXPECT_EQ(report["replans"], 0);
  EXPECT_TRUE(report["removed_edges"].empty());
  const nlohmann::json& path = report["path"];
  ASSERT_GE(path.size(), 2U);
  EXPECT_EQ(path.front()["position"], nlohmann::json({-1.2, 0.0, 0.0}));
  EXPECT_EQ(path.back()["position"], nlohmann::json({1.2, 0.0, 0.0}));
  // Final centroid vs the reported distance.
  const nlohmann::json& c = report["final_centroid"];
  const double dx = c[0].get<double>() - 1.2;
  const double dy = c[1].get<double>();
  const double dz = c[2].get<double>();
  EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), report["distance_to_goal"].get<double>(),
              1e-12);
  // The body crossed the slab at x = 0: the trajectory has a row per step plus the initial one.
  const std::string csv = read_file(out / "trajectory.csv");
  std::size_t rows = 0;
  for (const char ch : csv) rows += ch == '\n' ? 1 : 0;
  EXPECT_EQ(rows, 1 + 1 + report["steps"].get<std::size_t>());  // header, t = 0, every step
  EXPECT_NE(csv.find("segment_from,segment_to,returning"), std::string::npos);
  EXPECT_EQ(test_support::json_schema_errors(dir.string(), true), "");
  fs::remove_all(dir);
}

// Same scene + seed = the same run, across two processes: the roadmap, the path and every
// recorded step (trajectory.csv byte for byte); a different seed plans a different roadmap.
TEST(RunCliTest, SameSeedGivesABitIdenticalRunAcrossProcesses) {
  const fs::path dir = temp_dir("determinism");
  const fs::path scene = small_copy("narrow_gap.yaml", dir);
  auto run_seed = [&](const std::string& name, int seed) {
    const fs::path out = dir / name;
    const CommandResult r = run_cli("run " + shell_quote(scene.string()) + " --out " +
                                    shell_quote(out.string()) + " --seed " + std::to_string(seed));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return out;
  };
  const fs::path a = run_seed("a", 3);
  const fs::path b = run_seed("b", 3);
  const fs::path c = run_seed("c", 4);
  EXPECT_EQ(read_file(a / "trajectory.csv"), read_file(b / "trajectory.csv"));
  const nlohmann::json ra = nlohmann::json::parse(read_file(a / "report.json"));
  const nlohmann::json rb = nlohmann::json::parse(read_file(b / "report.json"));
  const nlohmann::json rc = nlohmann::json::parse(read_file(c / "report.json"));
  EXPECT_EQ(ra["path"], rb["path"]);
  EXPECT_EQ(ra["final_centroid"], rb["final_centroid"]);
  EXPECT_EQ(ra["steps"], rb["steps"]);
  EXPECT_NE(ra["path"], rc["path"]);
  EXPECT_EQ(test_support::json_schema_errors(dir.string(), true), "");
  fs::remove_all(dir);
}

TEST(RunCliTest, NoPathSceneExitsWithNoSafePath) {
  const fs::path dir = temp_dir("no_path");
  const fs::path scene = small_copy("no_path.yaml", dir);
  const fs::path out = dir / "out";
  const CommandResult r =
      run_cli("run " + shell_quote(scene.string()) + " --out " + shell_quote(out.string()));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no_safe_path"), std::string::npos) << r.output;
  const nlohmann::json report = nlohmann::json::parse(read_file(out / "report.json"));
  EXPECT_EQ(report["outcome"], "no_safe_path");
  EXPECT_EQ(report["success"], false);
  EXPECT_EQ(report["exit_code"], 3);
  EXPECT_EQ(report["steps"], 0);
  EXPECT_EQ(test_support::json_schema_errors(dir.string(), true), "");
  fs::remove_all(dir);
}

TEST(RunCliTest, UnknownFollowerIsBadInput) {
  const CommandResult r =
      run_cli("run " + shell_quote(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/narrow_gap.yaml") +
              " --follower magnet --out /nonexistent");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace softplan
