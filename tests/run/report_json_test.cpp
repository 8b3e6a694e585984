// report.json from a RunResult: versioned, one key per fact, nulls for non-finite numbers, any
// bytes in names survive.

#include "softplan/run/report_json.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "run/report_names.hpp"
#include "softplan/base/version.hpp"

namespace softplan::run {
namespace {

RunResult planning_result() {
  RunResult r;
  r.outcome = RunOutcome::kSuccess;
  r.planning.emplace();
  r.planning->path = {0, 3};
  r.planning->path_positions = {{0, 0, 0}, {3, 4, 0}};
  return r;
}

TEST(ReportJson, CarriesSchemaAndSoftplanVersions) {
  const nlohmann::json j = nlohmann::json::parse(report_json(RunResult{}));
  EXPECT_EQ(j["schema_version"], kReportSchemaVersion);
  EXPECT_EQ(j["softplan_version"], std::string(softplan_version()));
  EXPECT_EQ(j["kind"], "free");
  EXPECT_EQ(j["outcome"], "completed");
  EXPECT_FALSE(j.contains("planner"));
}

// The build facts come from the libraries' headers and the build's revision file: dotted numbers
// of Debian 12's OMPL 1.5, Bullet 3.x and Assimp 5.x, and a revision that is never empty.
TEST(ReportJson, CarriesTheBuildFacts) {
  const nlohmann::json b = nlohmann::json::parse(report_json(RunResult{}))["build"];
  ASSERT_TRUE(b.is_object());
  EXPECT_EQ(b.size(), 4u) << b.dump();  // softplan's own version is softplan_version, once
  EXPECT_EQ(b["ompl"].get<std::string>().rfind("1.5.", 0), 0u) << b.dump();
  EXPECT_EQ(b["bullet"].get<std::string>().rfind("3.", 0), 0u) << b.dump();
  EXPECT_EQ(b["assimp"].get<std::string>().rfind("5.", 0), 0u) << b.dump();
  EXPECT_FALSE(b["revision"].get<std::string>().empty());
}

TEST(ReportJson, PlanningReportHasEachFactOnce) {
  const std::string text = report_json(planning_result());
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["kind"], "planning");
  EXPECT_EQ(j["success"], true);
  EXPECT_EQ(j["exit_code"], 0);
  EXPECT_DOUBLE_EQ(j["path_length"].get<double>(), 5.0);
  // The duplicates of earlier reports are gone: one name per quantity.
  for (const char* gone : {"max_strain", "min_volume_ratio_observed"})
    EXPECT_FALSE(j.contains(gone));
  // No key written twice at the top level (nlohmann keeps the last one, so count in the text).
  std::set<std::string> seen;
  for (const auto& [key, value] : j.items()) {
    const std::string quoted = "\n  \"" + key + "\":";
    const std::size_t first = text.find(quoted);
    ASSERT_NE(first, std::string::npos) << key;
    EXPECT_EQ(text.find(quoted, first + 1), std::string::npos) << key << " twice";
  }
}

// A failed planning run: each fact of the roadmap, the planner and the failure under one key,
// and the enumerated fields written from their tables.
TEST(ReportJson, FailedPlanningRunKeepsEachFactInOnePlace) {
  RunResult r = planning_result();
  r.outcome = RunOutcome::kReplanBudget;
  PlanningReport& p = *r.planning;
  p.milestones = 40;
  p.roadmap_edges = 90;
  p.replans = 2;
  p.trace.routes_found = 3;
  p.trace.cache = RoadmapCacheState::kStale;
  RemovedEdge e;
  e.constraint = BrokenConstraint::kTunnelled;
  e.edges_blocked = 4;
  p.removed_edges = {e, e};
  FailureReport f;
  f.budget = BudgetSetting::kMaxReplans;
  f.removed_tunnelled = 2;
  r.failure = f;
  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["roadmap"]["milestones"], 40);
  EXPECT_EQ(j["roadmap"]["edges"], 90);
  EXPECT_EQ(j["replans"], 2);
  EXPECT_EQ(j["planner_trace"]["routes_found"], 3);
  EXPECT_EQ(j["planner_trace"]["cache"], "stale");
  EXPECT_EQ(j["removed_edges"][0]["constraint"], "tunnelled");
  EXPECT_EQ(j["removed_edges"][0]["edges_blocked"], 4);
  EXPECT_EQ(j["failure"]["budget"], "planner.max_replans");
  EXPECT_EQ(j["failure"]["failures_by_constraint"],
            nlohmann::json({{"max_spring_strain", 0},
                            {"min_volume_ratio", 0},
                            {"stall", 0},
                            {"tunnelled", 2},
                            {"soft_obstacle_strain", 0},
                            {"soft_obstacle_volume", 0},
                            {"max_principal_strain", 0},
                            {"min_element_volume_ratio", 0}}));
  EXPECT_EQ(j["failure"]["damaged_soft_obstacles"], nlohmann::json::array());
  EXPECT_FALSE(j["removed_edges"][0].contains("soft_obstacle"));  // the body's own failure
  EXPECT_EQ(j["soft_obstacles"], nlohmann::json::array());        // a rigid world
  // The keys of schema version 5 that repeated these (docs/report-keys.md).
  for (const char* gone : {"type", "milestones", "edges"})
    EXPECT_FALSE(j["planner_trace"].contains(gone)) << gone;
  for (const char* gone : {"kind", "milestones", "routes_found", "replans_used", "edges_removed"})
    EXPECT_FALSE(j["failure"].contains(gone)) << gone;
  EXPECT_FALSE(j["removed_edges"][0].contains("edges_removed"));
  EXPECT_FALSE(j.contains("distance_to_region"));
}

TEST(ReportJson, NoBudgetIsAnEmptyName) {
  RunResult r = planning_result();
  r.outcome = RunOutcome::kUnstable;
  r.failure.emplace();
  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["failure"]["budget"], "");
  EXPECT_EQ(kBudgetSettings.parse(""), BudgetSetting::kNone);
}

TEST(ReportJson, NonFiniteNumbersBecomeNull) {
  RunResult r;
  r.stats.final_volume_ratio = std::numeric_limits<double>::quiet_NaN();
  r.stats.final_centroid.x = std::numeric_limits<double>::infinity();
  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_TRUE(j["final_volume_ratio"].is_null());
  EXPECT_TRUE(j["final_centroid"][0].is_null());
}

TEST(ReportJson, InvalidUtf8InNamesIsReplacedNotThrown) {
  RunResult r;
  r.scene_name = std::string("bad\xff\xfe name");
  std::string text;
  ASSERT_NO_THROW(text = report_json(r));
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_NE(j["scene_name"].get<std::string>().find("name"), std::string::npos);
}

TEST(RunOutcomes, EveryOutcomeHasANameAndAnExitCode) {
  for (const auto& entry : kRunOutcomes.entries()) {
    EXPECT_EQ(kRunOutcomes.parse(entry.name), entry.value);
    EXPECT_NE(exit_code(entry.value), ExitCode::kInternalError) << entry.name;
  }
  EXPECT_EQ(exit_code(RunOutcome::kNoSafePath), ExitCode::kNoSafePath);
  EXPECT_EQ(exit_code(RunOutcome::kReplanBudget), ExitCode::kReplanBudget);
  EXPECT_EQ(exit_code(RunOutcome::kTimeBudget), ExitCode::kTimeBudget);
  EXPECT_EQ(exit_code(RunOutcome::kRoadmapBudget), ExitCode::kRoadmapBudget);
  EXPECT_EQ(exit_code(RunOutcome::kInterrupted), ExitCode::kInterrupted);
  EXPECT_EQ(exit_code(RunOutcome::kBadInput), ExitCode::kBadInput);
  // Today's meanings of 0, 1, 2 and 5 are kept (docs/planning.md, "Exit codes").
  EXPECT_EQ(to_int(ExitCode::kSuccess), 0);
  EXPECT_EQ(to_int(ExitCode::kInternalError), 1);
  EXPECT_EQ(to_int(ExitCode::kBadInput), 2);
  EXPECT_EQ(to_int(ExitCode::kUnstable), 5);
}

TEST(RunOutcomes, EveryFailureHasItsOwnExitCode) {
  std::vector<int> codes;
  for (const auto& entry : kRunOutcomes.entries())
    if (entry.value != RunOutcome::kCompleted && entry.value != RunOutcome::kSuccess)
      codes.push_back(to_int(exit_code(entry.value)));
  std::sort(codes.begin(), codes.end());
  EXPECT_EQ(std::adjacent_find(codes.begin(), codes.end()), codes.end());
}

TEST(RunOutcomes, AnInterruptedRunExitsWith128PlusItsSignal) {
  RunResult r;
  r.outcome = RunOutcome::kInterrupted;
  r.interrupt_signal = 15;
  EXPECT_EQ(r.exit_status(), 143);
  r.interrupt_signal = 2;
  EXPECT_EQ(r.exit_status(), 130);
  r.interrupt_signal = 0;  // set programmatically, no signal named
  EXPECT_EQ(r.exit_status(), 130);
  r.outcome = RunOutcome::kTimeBudget;
  EXPECT_EQ(r.exit_status(), 6);
}

// The path's deformation estimate is a key only in scenes with soft obstacles (the loop sets it
// there), so every other report keeps its keys.
TEST(ReportJson, PlannedDeformationEnergyOnlyWhenSet) {
  RunResult r = planning_result();
  EXPECT_FALSE(nlohmann::json::parse(report_json(r)).contains("planned_deformation_energy"));
  r.planning->planned_deformation_energy = 12.5;
  EXPECT_DOUBLE_EQ(
      nlohmann::json::parse(report_json(r))["planned_deformation_energy"].get<double>(), 12.5);
}

}  // namespace
}  // namespace softplan::run
