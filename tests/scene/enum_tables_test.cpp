// The name tables (scene_enums.hpp): names and values unique, every value named, and the scene
// format reference (docs/scene-format.md) lists exactly the table's names for each key.

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "scene/scene_enums.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

std::string scene_format_doc() {
  std::ifstream in(std::string(SOFTPLAN_SOURCE_DIR) + "/docs/scene-format.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "| `key` | `a` \| `b` |": the choice cell of the key's row in the reference.
std::string doc_row(std::string_view key, const std::vector<std::string_view>& names) {
  std::string cell;
  for (const std::string_view name : names) {
    if (!cell.empty()) cell += " \\| ";
    cell += "`" + std::string(name) + "`";
  }
  return "| `" + std::string(key) + "` | " + cell + " |";
}

template <class E>
void expect_consistent(const EnumTable<E>& table, int value_count, std::string_view key) {
  std::set<std::string_view> names;
  std::set<int> values;
  for (const EnumName<E>& e : table.entries()) {
    names.insert(e.name);
    values.insert(static_cast<int>(e.value));
    EXPECT_EQ(table.parse(e.name), e.value) << e.name;
    EXPECT_EQ(table.name(e.value), e.name);
  }
  EXPECT_EQ(names.size(), table.entries().size()) << key << ": a name twice";
  EXPECT_EQ(values.size(), table.entries().size()) << key << ": a value twice";
  // Enumerations are dense from 0: every value below the count is named.
  EXPECT_EQ(static_cast<int>(values.size()), value_count) << key;
  EXPECT_FALSE(table.parse("no such name").has_value());
  EXPECT_NE(scene_format_doc().find(doc_row(key, table.names())), std::string::npos)
      << "docs/scene-format.md has no row " << doc_row(key, table.names());
}

TEST(EnumTables, EachMatchesItsEnumAndTheReference) {
  expect_consistent(kObstacleKinds, 4, "type");
  expect_consistent(kVolumeMethods, 2, "volume_method");
  expect_consistent(kPressureDistributions, 2, "pressure_distribution");
  expect_consistent(kGoalTests, 2, "goal_test");
  expect_consistent(kPlannerKinds, 7, "type");
  expect_consistent(kGoalRegionKinds, 2, "type");
  expect_consistent(kMovingObstaclePolicies, 2, "moving_obstacles");
  expect_consistent(kFollowerKinds, 4, "type");
  expect_consistent(kIntegrators, 3, "integrator");
  expect_consistent(kContactModes, 2, "contact_mode");
  expect_consistent(kBulletPressures, 2, "pressure");
  expect_consistent(kLinearSolvers, 4, "linear_solver");
  expect_consistent(kSoftObstaclePolicies, 2, "soft_obstacles");
  expect_consistent(kElasticModels, 2, "model");
}

TEST(EnumTables, BodyMeshTypesAreTheReferenceRows) {
  const std::string doc = scene_format_doc();
  for (const EnumName<BodyMeshKind>& e : kBodyMeshKinds.entries())
    EXPECT_NE(doc.find("| `" + std::string(e.name) + "`"), std::string::npos) << e.name;
  // A soft obstacle's types are the body's surface types (the tetrahedral ones are the body's
  // only), in the same order, and the sheet.
  constexpr std::size_t kVolumetricKinds = 3;
  ASSERT_EQ(kSoftObstacleMeshKinds.entries().size() + kVolumetricKinds,
            kBodyMeshKinds.entries().size() + 1);
  for (std::size_t i = 0; i + kVolumetricKinds < kBodyMeshKinds.entries().size(); ++i) {
    EXPECT_EQ(kSoftObstacleMeshKinds.entries()[i].name, kBodyMeshKinds.entries()[i].name);
    EXPECT_EQ(kSoftObstacleMeshKinds.entries()[i].value, kBodyMeshKinds.entries()[i].value);
  }
  EXPECT_EQ(kSoftObstacleMeshKinds.parse("sheet"), BodyMeshKind::kSheet);
  EXPECT_FALSE(kBodyMeshKinds.parse("sheet").has_value());
  for (const std::string_view tet : {"tet_file", "tet_box", "tet_ball"}) {
    EXPECT_TRUE(kBodyMeshKinds.parse(tet).has_value()) << tet;
    EXPECT_FALSE(kSoftObstacleMeshKinds.parse(tet).has_value()) << tet;
  }
  EXPECT_NE(doc.find("| `sheet` |"), std::string::npos);
}

TEST(EnumTables, BackendRegistryIsTheReferenceRow) {
  const std::span<const std::string_view> names = simulator_backend_names();
  EXPECT_NE(scene_format_doc().find(doc_row("backend", {names.begin(), names.end()})),
            std::string::npos);
}

}  // namespace
}  // namespace softplan
