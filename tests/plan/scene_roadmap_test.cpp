// The planner on the shipped scenes, through the same ObstacleField the simulator uses.
// Statistical over fixed seeds.

#include <gtest/gtest.h>

#include <string>

#include "plan/roadmap.hpp"
#include "scene/obstacle_field.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

Scene load(const std::string& name) {
  Result<Scene> scene = load_scene(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + name);
  EXPECT_TRUE(scene.ok()) << (scene.diagnostics().empty() ? ""
                                                          : scene.diagnostics()[0].to_string());
  return std::move(scene).value();
}

struct Outcome {
  int solved = 0;
  int runs = 0;
};

// Plans start -> goal for seeds 1..n; every path edge is re-checked against the field at 5 mm.
Outcome plan_over_seeds(Scene scene, unsigned n, int max_milestones) {
  const ObstacleField field(scene.obstacles);
  Outcome outcome;
  for (unsigned seed = 1; seed <= n; ++seed) {
    scene.planner.seed = seed;
    Roadmap roadmap = make_scene_roadmap(scene, field);
    roadmap.grow(scene.planner.initial_milestones);
    const MilestoneId s = roadmap.attach(scene.task->start).value();
    const MilestoneId g = roadmap.attach(scene.task->goal).value();
    const PathQuery q = find_path(roadmap, s, g, max_milestones);
    ++outcome.runs;
    if (q.path.empty()) continue;
    ++outcome.solved;
    for (std::size_t i = 0; i + 1 < q.path.size(); ++i) {
      const Vec3 a = roadmap.milestone(q.path[i]);
      const Vec3 b = roadmap.milestone(q.path[i + 1]);
      const int steps = static_cast<int>(norm(b - a) / 0.005) + 1;
      for (int k = 0; k <= steps; ++k) {
        // Half the planner's resolution (0.02 m) may be clipped at a corner: allow that much.
        const Vec3 p = a + (static_cast<double>(k) / steps) * (b - a);
        EXPECT_TRUE(field.is_clear(p, scene.planner.clearance - 0.011)) << "seed " << seed;
      }
    }
  }
  return outcome;
}

TEST(SceneRoadmapTest, NarrowGapIsSolvedForNineOfTenSeeds) {
  const Scene scene = load("narrow_gap.yaml");
  const Outcome o = plan_over_seeds(scene, 10, scene.planner.max_milestones);
  EXPECT_GE(o.solved, 9);
}

TEST(SceneRoadmapTest, JumbleIsSolvedForNineOfTenSeeds) {
  const Scene scene = load("jumble.yaml");
  const Outcome o = plan_over_seeds(scene, 10, scene.planner.max_milestones);
  EXPECT_GE(o.solved, 9);
}

TEST(SceneRoadmapTest, NoPathSceneHasNoPathForAnySeed) {
  const Scene scene = load("no_path.yaml");
  const Outcome o = plan_over_seeds(scene, 3, scene.planner.max_milestones);
  EXPECT_EQ(o.solved, 0);
}

// Detour: blocking the slot leaves the route round the end of the wall.
TEST(SceneRoadmapTest, DetourHasARouteAfterTheSlotIsBlocked) {
  Scene scene = load("detour.yaml");
  const ObstacleField field(scene.obstacles);
  int solved = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    scene.planner.seed = seed;
    Roadmap roadmap = make_scene_roadmap(scene, field);
    roadmap.grow(scene.planner.initial_milestones);
    const MilestoneId s = roadmap.attach(scene.task->start).value();
    const MilestoneId g = roadmap.attach(scene.task->goal).value();
    // The slot spans the world in y: block all of it with a row of balls.
    for (double y = -0.6; y <= 0.6 + 1e-9; y += 0.1) roadmap.block_region({0.0, y, 0.0}, 0.15);
    const PathQuery q = find_path(roadmap, s, g, scene.planner.max_milestones);
    if (q.path.empty()) continue;
    ++solved;
    bool via_end = false;
    for (MilestoneId id : q.path) via_end = via_end || roadmap.milestone(id).z > 0.9;
    EXPECT_TRUE(via_end) << "seed " << seed;
  }
  EXPECT_GE(solved, 5);
}

}  // namespace
}  // namespace softplan
