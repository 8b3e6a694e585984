// `softplan compare` end to end: exit codes, the table, compare.json, an unstable backend reported
// in its column, and a planning scene's path length and replans.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/json_schema.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;

using test_support::CommandResult;
using test_support::run_cli;
using test_support::shell_quote;

// The table row that starts with `label`, split into its cells after the label.
std::vector<std::string> table_row(const std::string& output, const std::string& label) {
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind(label, 0) != 0) continue;
    std::istringstream cells(line.substr(label.size()));
    std::vector<std::string> out;
    std::string cell;
    while (cells >> cell) out.push_back(cell);
    return out;
  }
  return {};
}

// "NAME:LINE:COL" somewhere in the text, LINE and COL positive numbers.
bool has_location(const std::string& text, const std::string& name) {
  for (std::size_t at = text.find(name + ":"); at != std::string::npos;
       at = text.find(name + ":", at + 1)) {
    std::size_t i = at + name.size() + 1;
    int numbers = 0;
    while (numbers < 2 && i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
      ++numbers;
      if (numbers < 2 && i < text.size() && text[i] == ':') ++i;
    }
    if (numbers == 2) return true;
  }
  return false;
}

class CompareCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("softplan_compare_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    EXPECT_EQ(test_support::json_schema_errors(dir_.string(), true), "");
    fs::remove_all(dir_);
  }

  // A shipped scene with some of its text replaced, written into the test's folder.
  std::string edited_scene(const std::string& name,
                           const std::vector<std::pair<std::string, std::string>>& edits) {
    std::ifstream in(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + name);
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    for (const auto& [from, to] : edits) {
      const std::size_t at = yaml.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) yaml.replace(at, from.size(), to);
    }
    const fs::path path = dir_ / name;
    std::ofstream(path) << yaml;
    return path.string();
  }

  nlohmann::json read_compare_json() const {
    std::ifstream in(dir_ / "out" / "compare.json");
    return nlohmann::json::parse(in, nullptr, false);
  }

  std::string out_arg() const { return " --out " + shell_quote((dir_ / "out").string()); }

  fs::path dir_;
};

TEST_F(CompareCli, FreeRunOnBothBackends) {
  // drop_low_pressure for 0.2 s (200 steps of 1 ms).
  const std::string scene =
      edited_scene("drop_low_pressure.yaml",
                   {{"max_time: 3.0", "max_time: 0.2"}, {"\n  dt: auto", "\n  dt: 1.0e-3"}});
  const CommandResult r = run_cli("compare " + shell_quote(scene) + out_arg());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* row : {"outcome", "simulated time (s)", "wall time (s)", "steps per second",
                          "final V/V0", "min V/V0", "max spring strain", "max penetration (m)"}) {
    EXPECT_NE(r.output.find(row), std::string::npos) << row << "\n" << r.output;
  }
  EXPECT_EQ(table_row(r.output, "outcome"), (std::vector<std::string>{"completed", "completed"}))
      << r.output;
  const nlohmann::json j = read_compare_json();
  ASSERT_TRUE(j.is_object());
  EXPECT_FALSE(j["planning"].get<bool>());
  ASSERT_EQ(j["backends"].size(), 2u);
  EXPECT_EQ(j["backends"][0]["backend"], "native");
  EXPECT_EQ(j["backends"][1]["backend"], "bullet");
  for (const nlohmann::json& b : j["backends"]) {
    EXPECT_EQ(b["outcome"], "completed");
    EXPECT_EQ(b["steps"].get<int>(), 200);
    EXPECT_NEAR(b["simulated_seconds"].get<double>(), 0.2, 1e-9);
    EXPECT_GT(b["steps_per_second"].get<double>(), 0.0);
    EXPECT_GT(b["final_volume_ratio"].get<double>(), 0.9);  // still falling: barely deformed
    EXPECT_LE(b["min_volume_ratio"].get<double>(), b["final_volume_ratio"].get<double>());
    EXPECT_FALSE(b.contains("path_length"));
  }
  // Each backend's own run report lies beside it.
  EXPECT_TRUE(fs::exists(dir_ / "out" / "native" / "report.json"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "bullet" / "report.json"));
}

TEST_F(CompareCli, OneBackendOnly) {
  const std::string scene =
      edited_scene("drop_low_pressure.yaml", {{"max_time: 3.0", "max_time: 0.05"}});
  const CommandResult r =
      run_cli("compare " + shell_quote(scene) + " --backends bullet" + out_arg());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = read_compare_json();
  ASSERT_EQ(j["backends"].size(), 1u);
  EXPECT_EQ(j["backends"][0]["backend"], "bullet");
}

TEST_F(CompareCli, UnstableBackendIsAColumnNotACrash) {
  // 1e5 J of gas at dt = 20 ms blows both bodies up in their first step.
  const std::string scene =
      edited_scene("drop_low_pressure.yaml",
                   {{"gas_amount: 5.0", "gas_amount: 100000.0"}, {"\n  dt: auto", "\n  dt: 0.02"}});
  const CommandResult r = run_cli("compare " + shell_quote(scene) + out_arg());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(table_row(r.output, "outcome"), (std::vector<std::string>{"unstable", "unstable"}))
      << r.output;
  EXPECT_NE(r.output.find("bullet: step 1"), std::string::npos) << r.output;
  const nlohmann::json j = read_compare_json();
  ASSERT_TRUE(j.is_object());
  for (const nlohmann::json& b : j["backends"]) {
    EXPECT_EQ(b["outcome"], "unstable");
    EXPECT_NE(b["message"].get<std::string>().find("exceeds simulation.max_speed"),
              std::string::npos);
  }
}

TEST_F(CompareCli, BadInputExitsTwoWithTheLocatedError) {
  const CommandResult missing = run_cli("compare " + shell_quote((dir_ / "none.yaml").string()));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("none.yaml"), std::string::npos) << missing.output;

  const std::string broken =
      edited_scene("drop_low_pressure.yaml", {{"stiffness: 100.0", "stiffnes: 100.0"}});
  const CommandResult typo = run_cli("compare " + shell_quote(broken) + out_arg());
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_TRUE(has_location(typo.output, "drop_low_pressure.yaml")) << typo.output;

  const std::string scene = edited_scene("drop_low_pressure.yaml", {});
  const CommandResult unknown =
      run_cli("compare " + shell_quote(scene) + " --backends native,physx" + out_arg());
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("unknown backend `physx`"), std::string::npos) << unknown.output;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "compare.json"));  // nothing ran
}

TEST_F(CompareCli, PlanningSceneReportsPathLengthAndReplans) {
  // narrow_gap with a 162-node body.
  const std::string scene = edited_scene("narrow_gap.yaml", {{"level: 3", "level: 2"}});
  const CommandResult r = run_cli("compare " + shell_quote(scene) + out_arg());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("path length (m)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("replans"), std::string::npos) << r.output;
  const nlohmann::json j = read_compare_json();
  ASSERT_TRUE(j.is_object());
  EXPECT_TRUE(j["planning"].get<bool>());
  for (const nlohmann::json& b : j["backends"]) {
    EXPECT_EQ(b["outcome"], "success") << b.dump();
    // Start (-1.2, 0, 0) to goal (1.2, 0, 0): at least the straight 2.4 m.
    EXPECT_GE(b["path_length"].get<double>(), 2.4 - 1e-9);
    EXPECT_GE(b["replans"].get<int>(), 0);
  }
}

// --seed, --planner and --frames mean what they mean on `run`: each backend's row and run folder
// are what `softplan run --backend B` with the same flags gives.
TEST_F(CompareCli, SeedPlannerAndFramesAreRunsOwn) {
  // narrow_gap with a 162-node body and a short time limit: a planning run of a few seconds.
  const std::string scene = edited_scene("narrow_gap.yaml", {{"level: 3", "level: 2"}});
  const std::string flags = " --seed 11 --planner rrt_connect";
  const CommandResult r =
      run_cli("compare " + shell_quote(scene) + flags + " --frames" + out_arg());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = read_compare_json();
  ASSERT_EQ(j["backends"].size(), 2u);
  for (const nlohmann::json& row : j["backends"]) {
    const std::string backend = row["backend"].get<std::string>();
    const fs::path alone = dir_ / ("run_" + backend);
    const CommandResult single = run_cli("run " + shell_quote(scene) + " --backend " + backend +
                                         flags + " --out " + shell_quote(alone.string()));
    ASSERT_EQ(single.exit_code, 0) << single.output;
    std::ifstream in(alone / "report.json");
    const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
    ASSERT_TRUE(report.is_object());
    EXPECT_EQ(report["seed"], 11);
    EXPECT_EQ(report["planner"], "rrt_connect");
    for (const char* key :
         {"outcome", "steps", "replans", "path_length", "final_volume_ratio", "min_volume_ratio",
          "max_spring_strain", "max_penetration", "simulated_seconds", "tunnelled_nodes"}) {
      EXPECT_EQ(row[key], report[key]) << backend << ": " << key;
    }
    // The backend's own report in the comparison says the same seed and planner.
    std::ifstream own_in(dir_ / "out" / backend / "report.json");
    const nlohmann::json own = nlohmann::json::parse(own_in, nullptr, false);
    EXPECT_EQ(own["seed"], 11) << backend;
    EXPECT_EQ(own["planner"], "rrt_connect") << backend;
    EXPECT_EQ(own["steps"], report["steps"]) << backend;
    // --frames: each backend's frames and frame log in its own folder.
    EXPECT_TRUE(fs::exists(dir_ / "out" / backend / "frames.bin")) << backend;
    EXPECT_TRUE(fs::exists(dir_ / "out" / backend / "frames" / "frame_00000.png")) << backend;
    EXPECT_NE(r.output.find(backend + " frames: "), std::string::npos) << r.output;
  }
  // Another planner reaches both backends' runs too (each report names it), and without --frames
  // no frame log is written.
  const CommandResult prm =
      run_cli("compare " + shell_quote(scene) + " --seed 11 --planner prm" + out_arg());
  ASSERT_EQ(prm.exit_code, 0) << prm.output;
  for (const char* backend : {"native", "bullet"}) {
    std::ifstream in(dir_ / "out" / backend / "report.json");
    const nlohmann::json own = nlohmann::json::parse(in, nullptr, false);
    EXPECT_EQ(own["planner"], "prm") << backend;
    EXPECT_FALSE(fs::exists(dir_ / "out" / backend / "frames.bin")) << backend;
  }
}

TEST_F(CompareCli, PlannerOnAFreeRunIsANotice) {
  const std::string scene =
      edited_scene("drop_low_pressure.yaml", {{"max_time: 3.0", "max_time: 0.05"}});
  const CommandResult r = run_cli("compare " + shell_quote(scene) +
                                  " --backends native --planner prm --seed 3" + out_arg());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("notice: --planner: has no effect on a scene without a task"),
            std::string::npos)
      << r.output;
  const CommandResult typo =
      run_cli("compare " + shell_quote(scene) + " --planner prn" + out_arg());
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
}

}  // namespace
}  // namespace softplan
