// Regression outcomes of the shipped scenes: `softplan run` on each scene of
// tests/regression/expected_outcomes.json (native backend) must exit as recorded, and its
// report.json must match every recorded key: strings, booleans and integers exactly, numbers and
// vectors within the recorded absolute tolerance. A physics or planner change that alters what a
// scene does (lands lower, sags more, replans differently, fails) shows here, while the runs
// themselves are short. The file's "about" member says how the tolerances were chosen.
//
// After an intended change: SOFTPLAN_UPDATE_GOLDEN=1 build/bin/reliability_regression_tests
// rewrites every recorded value (and exit code) from the current runs, keeping keys and
// tolerances; review the diff and commit it with the reason.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "reliability/cli_runner.hpp"

namespace softplan::reliability {
namespace {

std::string expected_file() { return source_path("tests/regression/expected_outcomes.json"); }

nlohmann::json read_expected() { return read_json(expected_file()); }

std::vector<std::string> expected_scenes() {
  std::vector<std::string> names;
  const nlohmann::json expected = read_expected();
  if (expected.is_discarded() || !expected.contains("scenes")) return {"unreadable file"};
  for (const auto& entry : expected["scenes"].items()) names.push_back(entry.key());
  return names;
}

bool updating() {
  const char* flag = std::getenv("SOFTPLAN_UPDATE_GOLDEN");
  return flag != nullptr && std::string(flag) == "1";
}

// "a.b" into the report; nullptr when missing.
const nlohmann::json* lookup(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* at = &j;
  std::stringstream keys(dotted);
  std::string key;
  while (std::getline(keys, key, '.')) {
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
  }
  return at;
}

// Compares `actual` with one recorded expectation; "" when it holds.
std::string compare(const std::string& key, const nlohmann::json& expectation,
                    const nlohmann::json& actual) {
  if (!expectation.is_object()) {  // exact
    return actual == expectation
               ? ""
               : key + " is " + actual.dump() + ", expected " + expectation.dump();
  }
  const nlohmann::json& value = expectation.at("value");
  const double tolerance = expectation.at("tolerance").get<double>();
  const auto within = [&](const nlohmann::json& want, const nlohmann::json& got) {
    return got.is_number() && std::abs(got.get<double>() - want.get<double>()) <= tolerance;
  };
  bool ok = false;
  if (value.is_array()) {
    ok = actual.is_array() && actual.size() == value.size();
    for (std::size_t i = 0; ok && i < value.size(); ++i) ok = within(value[i], actual[i]);
  } else {
    ok = within(value, actual);
  }
  return ok ? ""
            : key + " is " + actual.dump() + ", expected " + value.dump() + " ± " +
                  std::to_string(tolerance);
}

// The recorded values replaced by the actual ones (update mode).
void record(const std::string& name, int exit_code, const nlohmann::json& report) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  nlohmann::json expected = read_expected();
  nlohmann::json& entry = expected["scenes"][name];
  entry["exit_code"] = exit_code;
  for (auto& [key, expectation] : entry["report"].items()) {
    const nlohmann::json* actual = lookup(report, key);
    if (actual == nullptr) continue;
    if (expectation.is_object()) {
      expectation["value"] = *actual;
    } else {
      expectation = *actual;
    }
  }
  std::ofstream out(expected_file());
  out << expected.dump(2) << "\n";
}

class ShippedSceneOutcome : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedSceneOutcome, MatchesTheRecordedOutcome) {
  const std::string& name = GetParam();
  const nlohmann::json expected = read_expected();
  ASSERT_FALSE(expected.is_discarded()) << expected_file() << " is not valid JSON";
  const nlohmann::json& entry = expected["scenes"][name];
  const std::filesystem::path out = fresh_out_dir("regression-" + name);
  const std::string scene = source_path(entry.at("scene").get<std::string>());
  const CommandResult r =
      run_cli("run " + shell_quote(scene) + " --backend " + entry.at("backend").get<std::string>() +
              " --out " + shell_quote(out.string()));
  const nlohmann::json report = read_json(out / "report.json");
  ASSERT_FALSE(report.is_discarded()) << "no report.json\n" << r.output;
  std::vector<std::string> problems;
  EXPECT_GE(check_run_outputs(out, problems), 2);  // report.json and trajectory.csv
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
  EXPECT_EQ(test_support::json_schema_errors(out.string()), "");
  if (updating()) {
    record(name, r.exit_code, report);
    GTEST_SKIP() << "SOFTPLAN_UPDATE_GOLDEN=1: recorded " << name << " in " << expected_file();
  }
  EXPECT_EQ(r.exit_code, entry.at("exit_code").get<int>()) << r.output;
  ASSERT_TRUE(entry.contains("report") && !entry["report"].empty());
  for (const auto& [key, expectation] : entry["report"].items()) {
    const nlohmann::json* actual = lookup(report, key);
    if (actual == nullptr) {
      ADD_FAILURE() << name << ": report.json has no " << key;
      continue;
    }
    EXPECT_EQ(compare(key, expectation, *actual), "") << name;
  }
  std::error_code ec;
  std::filesystem::remove_all(out, ec);
}

INSTANTIATE_TEST_SUITE_P(Expected, ShippedSceneOutcome, ::testing::ValuesIn(expected_scenes()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name;
                           for (const char c : param_info.param) {
                             name += std::isalnum(static_cast<unsigned char>(c)) != 0 ? c : '_';
                           }
                           return name;
                         });

// Every shipped scene has recorded outcomes, with the four key quantities.
TEST(ExpectedOutcomes, CoverEveryShippedSceneAndTheKeyQuantities) {
  const nlohmann::json expected = read_expected();
  ASSERT_FALSE(expected.is_discarded());
  std::size_t shipped = 0;
  for (const auto& file : std::filesystem::directory_iterator(source_path("scenes"))) {
    if (file.path().extension() != ".yaml") continue;
    ++shipped;
    const std::string name = file.path().stem().string();
    ASSERT_TRUE(expected["scenes"].contains(name)) << name;
    const nlohmann::json& report = expected["scenes"][name]["report"];
    EXPECT_TRUE(report.contains("final_centroid")) << name;
    EXPECT_TRUE(report.contains("final_volume_ratio")) << name;
    EXPECT_TRUE(report.contains("min_volume_ratio")) << name;
    const nlohmann::json& flag = expected["scenes"][name]["planning"];
    const bool planning = flag.is_boolean() && flag.get<bool>();
    if (planning) {
      EXPECT_TRUE(report.contains("outcome")) << name;
      EXPECT_TRUE(report.contains("replans")) << name;
    } else {
      EXPECT_TRUE(report.contains("status")) << name;
    }
    for (const auto& [key, expectation] : report.items()) {
      if (!expectation.is_object()) continue;
      EXPECT_TRUE(expectation.contains("value") && expectation.contains("tolerance"))
          << name << "." << key;
      EXPECT_GE(expectation.value("tolerance", -1.0), 0.0) << name << "." << key;
    }
  }
  EXPECT_EQ(expected["scenes"].size(), shipped);
}

}  // namespace
}  // namespace softplan::reliability
