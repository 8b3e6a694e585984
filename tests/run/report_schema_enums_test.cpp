// The JSON Schemas' name lists (docs/schemas/*.schema.json) are the name tables the reports are
// written from: every `enum` list in a schema equals its EnumTable's names, in order, and every
// `enum` list has a table here, so a name added to a table (or to a schema) alone fails.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "run/report_names.hpp"
#include "scene/scene_enums.hpp"
#include "softplan/run/report_json.hpp"

namespace softplan::run {
namespace {

using nlohmann::json;

json read_schema(const std::string& name) {
  std::ifstream in(std::string(SOFTPLAN_SOURCE_DIR) + "/docs/schemas/" + name);
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// Every `enum` list in the schema, by its JSON pointer ("/properties/outcome").
void collect_enums(const json& node, const std::string& pointer, std::map<std::string, json>& out) {
  if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      collect_enums(node[i], pointer + "/" + std::to_string(i), out);
    return;
  }
  if (!node.is_object()) return;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (it.key() == "enum") {
      out[pointer] = it.value();
    } else {
      collect_enums(it.value(), pointer + "/" + it.key(), out);
    }
  }
}

template <class E>
json names_of(const EnumTable<E>& table) {
  json names = json::array();
  for (const std::string_view name : table.names()) names.push_back(std::string(name));
  return names;
}

// The exit statuses a report can hold: each outcome's, and 128 + SIGINT / SIGTERM.
json exit_statuses() {
  std::set<int> codes{130, 143};
  for (const EnumName<RunOutcome>& e : kRunOutcomes.entries()) {
    RunResult r;
    r.outcome = e.value;
    if (e.value != RunOutcome::kInterrupted) codes.insert(r.exit_status());
  }
  return json(std::vector<int>(codes.begin(), codes.end()));
}

std::map<std::string, json> report_tables() {
  return {
      {"/$defs/removed_edge/properties/constraint", names_of(kBrokenConstraints)},
      {"/$defs/planner_trace/properties/sampler", names_of(kSamplerKinds)},
      {"/$defs/planner_trace/properties/cache", names_of(kRoadmapCacheStates)},
      {"/$defs/failure/properties/budget", names_of(kBudgetSettings)},
      {"/properties/kind", names_of(kReportKinds)},
      {"/properties/body/properties/kind", names_of(kReportBodyKinds)},
      {"/properties/outcome", names_of(kRunOutcomes)},
      {"/properties/exit_code", exit_statuses()},
      {"/properties/status", names_of(kReportStatuses)},
      {"/properties/integrator", names_of(kIntegrators)},
      {"/properties/planner", names_of(kPlannerKinds)},
      {"/properties/follower", names_of(kFollowerKinds)},
      {"/properties/return_mode", names_of(kReturnModes)},
      {"/properties/goal_test", names_of(kGoalTests)},
      {"/properties/goal_region/properties/type", names_of(kGoalRegionKinds)},
      {"/properties/moving_obstacles/properties/policy", names_of(kMovingObstaclePolicies)},
      {"/properties/kinodynamic/properties/end", names_of(kKinodynamicEnds)},
  };
}

void expect_schema_lists(const std::string& schema_name,
                         const std::map<std::string, json>& tables) {
  const json schema = read_schema(schema_name);
  ASSERT_FALSE(schema.is_discarded()) << schema_name;
  std::map<std::string, json> lists;
  collect_enums(schema, "", lists);
  for (const auto& [pointer, names] : lists) {
    const auto table = tables.find(pointer);
    if (table == tables.end()) {
      ADD_FAILURE() << schema_name << pointer << ": an enum list with no name table behind it";
      continue;
    }
    EXPECT_EQ(names, table->second) << schema_name << pointer;
  }
  for (const auto& [pointer, names] : tables)
    EXPECT_TRUE(lists.contains(pointer)) << schema_name << pointer << ": no such enum list";
}

TEST(ReportSchemaEnums, ReportSchemaListsAreTheNameTables) {
  expect_schema_lists("report.schema.json", report_tables());
}

TEST(ReportSchemaEnums, CompareSchemaListsAreTheNameTables) {
  expect_schema_lists("compare.schema.json",
                      {{"/$defs/backend/properties/outcome", names_of(kRunOutcomes)}});
}

// The report's own tables: names and values unique, every value named, names parse back.
template <class E>
void expect_complete(const EnumTable<E>& table, int value_count) {
  std::set<std::string_view> names;
  std::set<int> values;
  for (const EnumName<E>& e : table.entries()) {
    names.insert(e.name);
    values.insert(static_cast<int>(e.value));
    EXPECT_EQ(table.parse(e.name), e.value) << e.name;
  }
  EXPECT_EQ(static_cast<int>(names.size()), value_count);
  EXPECT_EQ(static_cast<int>(values.size()), value_count);
  EXPECT_EQ(static_cast<int>(table.entries().size()), value_count);
}

TEST(ReportSchemaEnums, ReportTablesNameEveryValueOnce) {
  expect_complete(kBrokenConstraints, 8);
  expect_complete(kRoadmapCacheStates, 5);
  expect_complete(kBudgetSettings, 8);
  expect_complete(kReportKinds, 2);
  expect_complete(kReportStatuses, 2);
  expect_complete(kReportBodyKinds, 2);
  expect_complete(kReturnModes, 2);
  expect_complete(kKinodynamicEnds, 4);
}

}  // namespace
}  // namespace softplan::run
