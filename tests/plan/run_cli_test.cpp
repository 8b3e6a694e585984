// `softplan run` end to end on scenes with a task: the exit code, report.json and trajectory.csv.
// The shipped scene is copied with a level-2 icosphere (162 nodes) to keep the run short.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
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
  // narrow_gap's straight start-goal segment is valid, so every seed follows it; the roadmaps
  // behind it differ.
  EXPECT_EQ(ra["planner_trace"], rb["planner_trace"]);
  EXPECT_EQ(ra["roadmap"]["edges"], rb["roadmap"]["edges"]);
  EXPECT_NE(ra["roadmap"]["edges"], rc["roadmap"]["edges"]);
  EXPECT_EQ(test_support::json_schema_errors(dir.string(), true), "");
  fs::remove_all(dir);
}

TEST(RunCliTest, NoPathSceneExitsWithRoadmapBudget) {
  const fs::path dir = temp_dir("no_path");
  const fs::path scene = small_copy("no_path.yaml", dir);
  const fs::path out = dir / "out";
  const CommandResult r =
      run_cli("run " + shell_quote(scene.string()) + " --out " + shell_quote(out.string()));
  // Start and goal are never connected: roadmap_budget, not no_safe_path (no route was tried).
  EXPECT_EQ(r.exit_code, 7) << r.output;
  EXPECT_NE(r.output.find("roadmap_budget"), std::string::npos) << r.output;
  const nlohmann::json report = nlohmann::json::parse(read_file(out / "report.json"));
  EXPECT_EQ(report["outcome"], "roadmap_budget");
  EXPECT_EQ(report["success"], false);
  EXPECT_EQ(report["exit_code"], 7);
  EXPECT_TRUE(report.contains("failure"));
  EXPECT_EQ(report["planner_trace"]["routes_found"], 0);
  EXPECT_EQ(report["steps"], 0);
  EXPECT_EQ(test_support::json_schema_errors(dir.string(), true), "");
  fs::remove_all(dir);
}

// A planning run that would go on for minutes of wall time (a slow follower, a long time budget),
// stopped by a signal once it is under way: it ends at its next step with a complete report,
// outcome `interrupted`, and exits 128 + the signal.
struct SignalCase {
  const char* name;
  int exit_code;
};

class RunCliSignal : public testing::TestWithParam<SignalCase> {};

TEST_P(RunCliSignal, EndsTheRunWithACompleteReport) {
  const fs::path dir = temp_dir(std::string("signal_") + GetParam().name);
  fs::create_directories(dir);
  const fs::path scene = dir / "slow.yaml";
  std::ofstream(scene)
      << "softplan: 1\n"
         "world: {bounds: {min: [-1, -1, -1], max: [1, 1, 1]}, gravity: [0, 0, 0]}\n"
         "body: {mesh: {type: icosphere, level: 1, radius: 0.1}, mass: 0.2}\n"
         "task: {start: [-0.6, 0, 0], goal: [0.6, 0, 0]}\n"
         "planner: {initial_milestones: 50}\n"
         "follower: {speed: 1.0e-4, force: 1.0e-3, stall_time: 1.0e6}\n"
         "simulation: {dt: 1.0e-3, max_time: 1.0e6}\n";
  const fs::path out = dir / "out";
  // Wait until the run has opened its trajectory (trajectory.csv.partial until the run ends; its
  // handlers are installed by then), let it
  // step a little, then signal it.
  const std::string script =
      shell_quote(SOFTPLAN_CLI) + " run " + shell_quote(scene.string()) + " --out " +
      shell_quote(out.string()) + " >/dev/null 2>&1 & pid=$!; i=0; while [ ! -f " +
      shell_quote((out / "trajectory.csv.partial").string()) +
      " ] && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); done; sleep 0.3; kill -" +
      GetParam().name + " $pid; wait $pid; echo exit=$?";
  FILE* pipe = popen(("sh -c " + shell_quote(script)).c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 256> buffer{};
  std::string output;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  pclose(pipe);
  EXPECT_NE(output.find("exit=" + std::to_string(GetParam().exit_code)), std::string::npos)
      << output;
  const nlohmann::json report = nlohmann::json::parse(read_file(out / "report.json"));
  EXPECT_EQ(report["outcome"], "interrupted");
  EXPECT_EQ(report["exit_code"], GetParam().exit_code);
  EXPECT_TRUE(report.contains("failure"));
  EXPECT_GT(report["steps"].get<int>(), 0);
  // The trajectory holds one complete row per recorded state: the header, the initial state and
  // every step.
  const std::string csv = read_file(out / "trajectory.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), report["steps"].get<long>() + 2);
  EXPECT_EQ(test_support::json_schema_errors(dir.string(), true), "");
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, RunCliSignal,
                         testing::Values(SignalCase{"INT", 130}, SignalCase{"TERM", 143}),
                         [](const testing::TestParamInfo<SignalCase>& param) {
                           return std::string(param.param.name);
                         });

TEST(RunCliTest, UnknownFollowerIsBadInput) {
  const CommandResult r =
      run_cli("run " + shell_quote(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/narrow_gap.yaml") +
              " --follower magnet --out /nonexistent");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace softplan
