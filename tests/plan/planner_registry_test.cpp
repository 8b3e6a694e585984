// The planner registry: the built-in table agrees with the scene's name table and its traits
// with each other, and a planner registered from the test tree (straight_line_planner.hpp) is
// accepted by the loader only through a registry that holds it, and runs end to end.

#include "plan/planner_registry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "plan/straight_line_planner.hpp"
#include "scene/scene_enums.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

TEST(PlannerRegistry, BuiltinTableIsTheScenesNameTable) {
  const std::span<const PlannerEntry> entries = builtin_planners();
  ASSERT_EQ(entries.size(), std::size(kPlannerKindNames));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    EXPECT_EQ(entries[i].name, kPlannerKindNames[i].name);
    EXPECT_EQ(entries[i].id, kPlannerKindNames[i].value);
    EXPECT_EQ(&builtin_planner(entries[i].id), &entries[i]);
  }
  const PlannerRegistry registry;
  EXPECT_EQ(registry.find("prm_star"), &builtin_planner(PlannerKind::kPrmStar));
  EXPECT_EQ(registry.find("no such planner"), nullptr);
  EXPECT_EQ(registry.find(test::kStraightLine), nullptr);
}

// What the roadmap and the run rely on: a kinodynamic planner has no roadmap; a roadmap planner
// that connects nothing answers queries with a search of its own and grows nothing; lazy edges
// belong to a growing roadmap.
TEST(PlannerRegistry, EachEntrysTraitsAreConsistent) {
  for (const PlannerEntry& e : builtin_planners()) {
    const PlannerTraits& t = e.traits;
    if (t.kinodynamic) {
      EXPECT_FALSE(t.multi_query) << e.name;
      EXPECT_FALSE(t.needs_clearance) << e.name;
      EXPECT_EQ(e.search, nullptr) << e.name;
      continue;
    }
    EXPECT_TRUE(t.needs_clearance) << e.name;
    if (t.connection == RoadmapConnection::kNone) {
      EXPECT_NE(e.search, nullptr) << e.name;
      EXPECT_FALSE(t.multi_query) << e.name;
    }
    EXPECT_TRUE(!t.lazy_edges || t.multi_query) << e.name;
  }
  EXPECT_TRUE(builtin_planner(PlannerKind::kSst).traits.kinodynamic);
  EXPECT_EQ(builtin_planner(PlannerKind::kPrmStar).traits.connection, RoadmapConnection::kStar);
  EXPECT_TRUE(builtin_planner(PlannerKind::kLazyPrm).traits.lazy_edges);
  EXPECT_FALSE(builtin_planner(PlannerKind::kRrtConnect).traits.multi_query);
}

// The built-in entries plus the test planner: what a program with planners of its own builds.
std::vector<PlannerEntry> with_test_planner() {
  std::vector<PlannerEntry> entries(builtin_planners().begin(), builtin_planners().end());
  entries.push_back(test::kStraightLineEntry);
  return entries;
}

// A small ball in an empty box: the straight segment from start to goal is free.
std::string open_scene(std::string_view planner) {
  return R"(softplan: 1
world:
  bounds: {min: [-1.0, -1.0, -1.0], max: [1.0, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]
body:
  mesh: {type: icosphere, level: 2, radius: 0.1}
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0
task:
  start: [-0.5, 0.0, 0.0]
  goal: [0.5, 0.0, 0.0]
  goal_tolerance: 0.1
planner:
  type: )" +
         std::string(planner) +
         R"(
  clearance: 0.05
simulation:
  dt: auto
  max_time: 10.0
)";
}

TEST(PlannerRegistry, LoaderAcceptsARegisteredNameOnlyThroughItsRegistry) {
  const Result<Scene> plain = load_scene_from_string(open_scene("straight_line"), "<test>");
  ASSERT_FALSE(plain.ok());
  const std::string message = plain.diagnostics().front().message;
  EXPECT_NE(message.find("straight_line"), std::string::npos) << message;
  EXPECT_NE(message.find("rrt_connect"), std::string::npos) << message;  // the known names

  const std::vector<PlannerEntry> entries = with_test_planner();
  const std::vector<EnumName<PlannerKind>> names = PlannerRegistry(entries).names();
  const EnumTable<PlannerKind> table(names);
  const LoadOptions options{.planners = &table};
  const Result<Scene> loaded =
      load_scene_from_string(open_scene("straight_line"), "<test>", options);
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics().front().to_string();
  EXPECT_EQ(loaded->planner.kind, test::kStraightLine);
  // The built-in names read as before through the extended table.
  const Result<Scene> prm = load_scene_from_string(open_scene("prm_star"), "<test>", options);
  ASSERT_TRUE(prm.ok());
  EXPECT_EQ(prm->planner.kind, PlannerKind::kPrmStar);
}

TEST(PlannerRegistry, RunRefusesAPlannerItsRegistryDoesNotHold) {
  const std::vector<PlannerEntry> entries = with_test_planner();
  const std::vector<EnumName<PlannerKind>> names = PlannerRegistry(entries).names();
  const EnumTable<PlannerKind> table(names);
  const LoadOptions options{.planners = &table};
  Result<Scene> scene = load_scene_from_string(open_scene("straight_line"), "<test>", options);
  ASSERT_TRUE(scene.ok());
  const Result<run::RunContext> context = run::RunContext::create(scene.value());
  ASSERT_FALSE(context.ok());
  EXPECT_EQ(context.diagnostics().front().key, "planner.type");
}

TEST(PlannerRegistry, ATestPlannerRunsEndToEnd) {
  const std::vector<PlannerEntry> entries = with_test_planner();
  const PlannerRegistry registry(entries);
  const std::vector<EnumName<PlannerKind>> names = registry.names();
  const EnumTable<PlannerKind> table(names);
  Result<Scene> scene =
      load_scene_from_string(open_scene("straight_line"), "<test>", {.planners = &table});
  ASSERT_TRUE(scene.ok());
  Result<run::RunContext> context = run::RunContext::create(std::move(scene).value(), {}, registry);
  ASSERT_TRUE(context.ok()) << context.diagnostics().front().to_string();
  EXPECT_EQ(context->planners().at(context->scene().planner.kind).name, "straight_line");
  const run::RunResult result = run::run_planning(context.value());
  EXPECT_EQ(result.outcome, run::RunOutcome::kSuccess) << result.message;
  ASSERT_TRUE(result.planning.has_value());
  // Start and goal and the one straight edge: nothing sampled, nothing grown.
  EXPECT_EQ(result.planning->milestones, 2U);
  EXPECT_EQ(result.planning->roadmap_edges, 1U);
  EXPECT_EQ(result.planning->trace.counters.sampler_calls, 0);
  EXPECT_EQ(result.planning->trace.counters.milestones_grown, 0);
}

// docs/architecture.md, "Extending": every file it names exists.
TEST(PlannerRegistry, ExtendingSectionNamesFilesThatExist) {
  std::ifstream in(std::string(SOFTPLAN_SOURCE_DIR) + "/docs/architecture.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::size_t begin = doc.find("## Extending");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("\n## ", begin + 1);
  const std::string section = doc.substr(begin, end == std::string::npos ? end : end - begin);
  // Every `path` in backticks under one of the tree's folders. (No std::regex: GCC 12 warns
  // inside <regex> under the sanitizer build's optimisation, and warnings are errors.)
  int named = 0;
  for (std::size_t open = section.find('`'); open != std::string::npos;
       open = section.find('`', open + 1)) {
    const std::size_t close = section.find('`', open + 1);
    if (close == std::string::npos) break;
    const std::string file = section.substr(open + 1, close - open - 1);
    open = close;
    const bool in_tree = file.starts_with("src/") || file.starts_with("include/") ||
                         file.starts_with("tests/") || file.starts_with("docs/") ||
                         file.starts_with("scripts/");
    if (!in_tree || file.find_first_of(" <") != std::string::npos) continue;  // src/sim/<name>/
    ++named;
    EXPECT_TRUE(
        std::ifstream(std::string(SOFTPLAN_SOURCE_DIR) + "/" + file).good() ||
        std::ifstream(std::string(SOFTPLAN_SOURCE_DIR) + "/" + file + "/CMakeLists.txt").good())
        << "docs/architecture.md names " << file << ", which does not exist";
  }
  EXPECT_GE(named, 8);
}

}  // namespace
}  // namespace softplan
