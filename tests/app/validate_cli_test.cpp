// `softplan validate` end to end: the exit code and the located message of every broken scene in
// tests/scene/bad/cases.txt, and exit 0 on every shipped scene.

#include <gtest/gtest.h>
#include <sys/wait.h>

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

}  // namespace
}  // namespace softplan
