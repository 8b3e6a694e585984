// load_scene_with_overrides: keys replaced or added, list entries by index, validation exactly
// as for a file, errors located at the override.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

constexpr const char* kScene = R"(softplan: 1
obstacles:
  - {type: plane, name: floor, normal: [0, 1, 0], offset: 0}
  - {type: box, name: block, center: [2, 0.5, 0], half_extents: [0.5, 0.5, 0.5]}
body:
  position: [0, 1, 0]
  stiffness: 800
)";

Result<Scene> load(const std::vector<SceneOverride>& overrides) {
  return load_scene_with_overrides(kScene, "test.yaml", overrides);
}

std::string errors(const Result<Scene>& r) {
  std::string out;
  for (const Diagnostic& d : r.diagnostics()) out += d.to_string() + "\n";
  return out;
}

TEST(SceneOverrides, ReplaceAddAndIndex) {
  const Result<Scene> r = load({{"body.stiffness", "2500"},
                                {"simulation.dt", "0.001"},
                                {"obstacles.1.center", "[3, 0.5, 0]"},
                                {"planner.type", "\"lazy_prm\""}});
  ASSERT_TRUE(r.ok()) << errors(r);
  EXPECT_EQ(r->body.stiffness, 2500.0);
  EXPECT_EQ(r->simulation.dt, 0.001);  // a section the file did not have
  EXPECT_EQ(r->obstacles[1].center, (Vec3{3, 0.5, 0}));
  EXPECT_EQ(r->planner.kind, PlannerKind::kLazyPrm);
  EXPECT_EQ(r->obstacles[0].name, "floor");  // the rest as the file says
}

TEST(SceneOverrides, NoOverrideIsTheFile) {
  const Result<Scene> r = load({});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->body.stiffness, 800.0);
}

TEST(SceneOverrides, InvalidValuesAreLocatedAtTheOverride) {
  const Result<Scene> r = load({{"body.stiffness", "-1"}, {"body.stifness", "5"}});
  ASSERT_FALSE(r.ok());
  const std::string text = errors(r);
  EXPECT_NE(text.find("<override body.stiffness>: error: body.stiffness: expected a number >= 0"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("<override body.stifness>"), std::string::npos) << text;  // unknown key
}

TEST(SceneOverrides, BadPathsAndValues) {
  EXPECT_NE(errors(load({{"obstacles.5.friction", "0.1"}})).find("not an index of the list"),
            std::string::npos);
  EXPECT_NE(errors(load({{"body.stiffness.x", "1"}})).find("not a map"), std::string::npos);
  EXPECT_NE(errors(load({{"body.mass", "[1, 2"}})).find("not YAML"), std::string::npos);
  EXPECT_NE(errors(load({{"body..mass", "1"}})).find("empty part"), std::string::npos);
}

TEST(SceneOverrides, QuotedValuesOfTheFileStayStrings) {
  // The edited tree is read as parsed: a quoted "2" in the file is still a string, not the number
  // the text would become if the tree were written out and read again.
  const Result<Scene> r = load_scene_with_overrides("softplan: 1\nbody: {mass: \"2\"}\n",
                                                    "test.yaml", {{{"body.stiffness", "500"}}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(errors(r).find("test.yaml:2:14: error: body.mass: expected a number > 0, got the "
                           "string \"2\""),
            std::string::npos)
      << errors(r);
  const Result<Scene> tagged = load({{"body.stiffness", "!!str 2500"}});
  EXPECT_NE(errors(tagged).find("<override body.stiffness>: error: body.stiffness: expected a "
                                "number >= 0, got the string \"2500\""),
            std::string::npos)
      << errors(tagged);
}

TEST(SceneOverrides, ErrorsInAListEntryAreLocatedAtTheOverride) {
  // Diagnostic keys spell list entries obstacles[1]; the override obstacles.1.
  const Result<Scene> r = load({{"obstacles.1.half_extents", "[1, -1, 1]"}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(errors(r).find("<override obstacles.1.half_extents>: error: "
                           "obstacles[1].half_extents: expected three numbers > 0"),
            std::string::npos)
      << errors(r);
}

TEST(SceneOverrides, AnOverriddenBackendIsLocatedAtTheOverride) {
  // The backend name is judged after loading, at the location the scene keeps for it.
  const Result<Scene> r = load({{"simulation.backend", "physx"}});
  ASSERT_TRUE(r.ok()) << errors(r);
  EXPECT_EQ(r->simulation.backend_location.file, "<override simulation.backend>");
}

TEST(SceneOverrides, TheFileKeepsItsLocations) {
  const Result<Scene> r = load_scene_with_overrides("softplan: 1\nbody:\n  mass: -1\n", "test.yaml",
                                                    {{{"body.stiffness", "10"}}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(errors(r).find("test.yaml:3:9: error: body.mass"), std::string::npos) << errors(r);
}

}  // namespace
}  // namespace softplan
