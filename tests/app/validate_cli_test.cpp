// `softplan validate` end to end: the exit code and the located message of every broken scene in
// tests/scene/bad/cases.txt, and exit 0 on every shipped scene.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "scene/bad_cases.hpp"
#include "support/cli.hpp"

namespace softplan {
namespace {

using test_support::CommandResult;
using test_support::shell_quote;

CommandResult run_validate(const std::vector<std::string>& files) {
  std::string args = "validate";
  for (const std::string& f : files) args += " " + shell_quote(f);
  return test_support::run_cli(args);
}

class ValidateCli : public ::testing::TestWithParam<testing::BadCase> {};

TEST_P(ValidateCli, ExitCodeAndMessage) {
  const testing::BadCase& c = GetParam();
  ASSERT_TRUE(c.exit_code == 0 || c.exit_code == 2) << c.file;
  const CommandResult r = run_validate({testing::bad_scene_dir() + "/" + c.file});
  EXPECT_EQ(r.exit_code, c.exit_code) << r.output;
  EXPECT_NE(r.output.find(c.fragment), std::string::npos)
      << "expected fragment: " << c.fragment << "\ngot:\n"
      << r.output;
}

INSTANTIATE_TEST_SUITE_P(Manifest, ValidateCli, ::testing::ValuesIn(testing::read_bad_cases()),
                         [](const ::testing::TestParamInfo<testing::BadCase>& param_info) {
                           return testing::case_name(param_info.param);
                         });

TEST(ValidateCliScenes, EveryShippedSceneIsValid) {
  const std::string dir = std::string(SOFTPLAN_SOURCE_DIR) + "/scenes";
  std::vector<std::string> scenes;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") scenes.push_back(entry.path().string());
  }
  ASSERT_GE(scenes.size(), 6u);
  for (const std::string& scene : scenes) {
    const CommandResult r = run_validate({scene});
    EXPECT_EQ(r.exit_code, 0) << scene << "\n" << r.output;
    EXPECT_NE(r.output.find(": valid"), std::string::npos) << r.output;
  }
}

TEST(ValidateCliScenes, OneBadFileAmongGoodOnesFailsTheRunAndEveryFileIsReported) {
  const std::string good = std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/narrow_gap.yaml";
  const std::string bad = testing::bad_scene_dir() + "/negative_mass.yaml";
  const CommandResult r = run_validate({good, bad, good});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("narrow_gap.yaml: valid"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("negative_mass.yaml: INVALID"), std::string::npos) << r.output;
}

// The summary gives one line for the soft obstacles when there are any: each one's name, mesh
// type, nodes and (with anchors) how many of them are pinned.
TEST(ValidateCliScenes, SoftObstaclesGetOneSummaryLine) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("softplan_validate_soft_" + std::to_string(::getpid()) + ".yaml");
  {
    std::FILE* out = std::fopen(file.c_str(), "w");
    ASSERT_NE(out, nullptr);
    std::fputs(R"(softplan: 1
body: {mesh: {level: 2, radius: 0.25}}
soft_obstacles:
  - {name: blob, position: [2, 0, 0], mesh: {level: 2, radius: 0.3}}
  - name: curtain
    mesh: {type: sheet, size: [1, 1], resolution: 4}
    position: [-2, 0, 0]
    anchors: [{min: [-3, 0.45, -1], max: [-1, 0.55, 1]}]
)",
               out);
    std::fclose(out);
  }
  const CommandResult r = run_validate({file.string()});
  std::filesystem::remove(file);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(": valid (0 obstacles, 162 body nodes)\n  soft obstacles: 2 (blob: "
                          "icosphere, 162 nodes; curtain: sheet, 25 nodes, 5 pinned)\n"),
            std::string::npos)
      << r.output;
  // Without soft obstacles the summary is what it was.
  const CommandResult plain =
      run_validate({std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/narrow_gap.yaml"});
  EXPECT_EQ(plain.output.find("soft obstacles"), std::string::npos) << plain.output;
}

}  // namespace
}  // namespace softplan
