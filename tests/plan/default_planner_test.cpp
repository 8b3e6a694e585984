// The default planner in narrow passages (docs/planning.md, "The default planner"), statistics
// over fixed seeds, no timing: with every planner key at its default but the clearance, the
// first query of a run connects bug_trap and long_tunnel_trap within the budget for at least 19
// of seeds 1..20; the tree seed is what does it (the old default, prm without it, misses on the
// long tunnel), its path is part of the roadmap (milestones connected to their neighbours), and
// replanning after a removed edge still searches that roadmap.

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "plan/roadmap.hpp"
#include "scene/obstacle_field.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

constexpr int kSeeds = 20;

// The shipped scene with its planner map back at the defaults, but for the clearance.
Scene default_planner_scene(const std::string& name, unsigned seed) {
  Result<Scene> loaded = load_scene(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + name);
  EXPECT_TRUE(loaded.ok()) << name;
  Scene scene = std::move(loaded).value();
  PlannerSettings defaults;
  defaults.clearance = scene.planner.clearance;
  defaults.seed = seed;
  scene.planner = defaults;
  return scene;
}

struct FirstQuery {
  PathQuery query;
  std::size_t milestones = 0;
};

// The first query of a run, as run_planning makes it.
FirstQuery first_query(const Scene& scene) {
  const ObstacleField field(scene.obstacles);
  Roadmap roadmap = make_scene_roadmap(scene, field);
  roadmap.grow(scene.planner.initial_milestones);
  roadmap.reseed(scene.planner.seed);
  const MilestoneId s = roadmap.attach(scene.task->start).value();
  const MilestoneId g = roadmap.attach(scene.task->goal).value();
  roadmap.connect(s, g);
  FirstQuery out;
  out.query = find_path(roadmap, s, g, scene.planner.max_milestones, scene.planner.growth_step);
  out.milestones = roadmap.milestone_count();
  return out;
}

int connected_seeds(const std::string& name, bool tree_seed) {
  int connected = 0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    Scene scene = default_planner_scene(name, seed);
    scene.planner.tree_seed = tree_seed;
    const FirstQuery q = first_query(scene);
    if (!q.query.path.empty()) {
      ++connected;
      EXPECT_LE(q.milestones, static_cast<std::size_t>(scene.planner.max_milestones)) << seed;
    }
  }
  return connected;
}

TEST(DefaultPlannerTest, TheDefaultsAreARoadmapWithATreeSeed) {
  const PlannerSettings p;
  EXPECT_EQ(p.kind, PlannerKind::kPrm);
  EXPECT_TRUE(p.tree_seed);
  EXPECT_FALSE(p.shortcut.has_value());  // auto
}

TEST(DefaultPlannerTest, ConnectsBugTrapForNineteenOfTwentySeeds) {
  EXPECT_GE(connected_seeds("bug_trap.yaml", true), 19);
}

TEST(DefaultPlannerTest, ConnectsTheLongTunnelForNineteenOfTwentySeeds) {
  EXPECT_GE(connected_seeds("long_tunnel_trap.yaml", true), 19);
}

// The long tunnel is what the tree seed is for: without it prm's roadmap mostly ends its
// 5 000-milestone budget unconnected or grows far past the initial roadmap.
TEST(DefaultPlannerTest, TheTreeSeedIsWhatConnectsTheLongTunnelEarly) {
  int seeded = 0;
  std::size_t with_seed = 0;
  std::size_t without_seed = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Scene scene = default_planner_scene("long_tunnel_trap.yaml", seed);
    const FirstQuery on = first_query(scene);
    seeded += on.query.tree_seeded ? 1 : 0;
    with_seed += on.milestones;
    scene.planner.tree_seed = false;
    const FirstQuery off = first_query(scene);
    EXPECT_FALSE(off.query.tree_seeded);
    without_seed += off.query.path.empty() ? 5000 : off.milestones;
  }
  EXPECT_GE(seeded, 4);
  EXPECT_LT(with_seed, without_seed);
}

// The seed's milestones are roadmap milestones: connected to neighbours beyond their chain, and
// a replan after removing a path edge is answered by the same roadmap (no second seed).
TEST(DefaultPlannerTest, ASeededRoadmapReplansAfterARemovedEdge) {
  const Scene scene = default_planner_scene("bug_trap.yaml", 3);
  const ObstacleField field(scene.obstacles);
  Roadmap roadmap = make_scene_roadmap(scene, field);
  roadmap.grow(scene.planner.initial_milestones);
  const MilestoneId s = roadmap.attach(scene.task->start).value();
  const MilestoneId g = roadmap.attach(scene.task->goal).value();
  const std::size_t before = roadmap.milestone_count();
  const std::vector<MilestoneId> chain = roadmap.tree_seed_path(s, g);
  ASSERT_GE(chain.size(), 2U);
  EXPECT_EQ(chain.front(), s);
  EXPECT_EQ(chain.back(), g);
  EXPECT_EQ(roadmap.milestone_count(), before + chain.size() - 2);
  EXPECT_TRUE(roadmap.tree_seed_path(s, g).empty());  // once per target
  std::size_t extra_edges = 0;
  for (const RoadmapEdge& e : roadmap.edges())
    if (static_cast<std::size_t>(e.a) >= before || static_cast<std::size_t>(e.b) >= before)
      ++extra_edges;
  EXPECT_GT(extra_edges, chain.size() - 1);  // more than the chain's own segments
  for (std::size_t i = 0; i + 1 < chain.size(); ++i)
    EXPECT_TRUE(roadmap.has_edge(chain[i], chain[i + 1]));
  ASSERT_TRUE(roadmap.remove_edge(chain[0], chain[1]));
  const PathQuery replan = find_path(roadmap, s, g, scene.planner.max_milestones);
  EXPECT_FALSE(replan.tree_seeded);
  for (std::size_t i = 0; i + 1 < replan.path.size(); ++i)
    EXPECT_FALSE((replan.path[i] == chain[0] && replan.path[i + 1] == chain[1]) ||
                 (replan.path[i] == chain[1] && replan.path[i + 1] == chain[0]));
  EXPECT_FALSE(roadmap.has_edge(chain[0], chain[1]));
}

// A target the roadmap has answered gets no tree seed: the loop's replans (the same goal) search
// the roadmap only, as before the tree seed existed.
TEST(DefaultPlannerTest, AnAnsweredTargetIsNeverSeeded) {
  const Scene scene = default_planner_scene("bug_trap.yaml", 1);
  const ObstacleField field(scene.obstacles);
  Roadmap roadmap = make_scene_roadmap(scene, field);
  roadmap.grow(3000);
  const MilestoneId s = roadmap.attach(scene.task->start).value();
  const MilestoneId g = roadmap.attach(scene.task->goal).value();
  ASSERT_FALSE(roadmap.shortest_path(s, g).empty());
  const std::size_t before = roadmap.milestone_count();
  EXPECT_TRUE(roadmap.tree_seed_path(s, g).empty());
  EXPECT_EQ(roadmap.milestone_count(), before);
  EXPECT_EQ(roadmap.counters().rrt_queries, 0);
}

// planner.shortcut auto: on for the tree planner, off for the roadmaps; an explicit value wins.
TEST(DefaultPlannerTest, ShortcutAutoIsOnForTreePlannersOnly) {
  Scene scene = default_planner_scene("bug_trap.yaml", 1);
  EXPECT_FALSE(roadmap_config(scene).shortcut);
  scene.planner.kind = PlannerKind::kRrtConnect;
  EXPECT_TRUE(roadmap_config(scene).shortcut);
  scene.planner.shortcut = false;
  EXPECT_FALSE(roadmap_config(scene).shortcut);
  scene.planner.kind = PlannerKind::kPrm;
  scene.planner.shortcut = true;
  EXPECT_TRUE(roadmap_config(scene).shortcut);
}

// The keys as the scene file spells them: shortcut true | false | auto, tree_seed a boolean.
TEST(DefaultPlannerTest, TheKeysParse) {
  const auto planner = [](const std::string& map) {
    const Result<Scene> r = load_scene_from_string("softplan: 1\nplanner: " + map + "\n", "t");
    EXPECT_TRUE(r.ok()) << map;
    return r.ok() ? r->planner : PlannerSettings{};
  };
  EXPECT_FALSE(planner("{clearance: 0.1}").shortcut.has_value());
  EXPECT_FALSE(planner("{shortcut: auto}").shortcut.has_value());
  EXPECT_EQ(planner("{shortcut: true}").shortcut, std::optional<bool>(true));
  EXPECT_EQ(planner("{shortcut: false}").shortcut, std::optional<bool>(false));
  EXPECT_TRUE(planner("{clearance: 0.1}").tree_seed);
  EXPECT_FALSE(planner("{tree_seed: false}").tree_seed);
  EXPECT_FALSE(load_scene_from_string("softplan: 1\nplanner: {shortcut: sometimes}\n", "t").ok());
  EXPECT_FALSE(load_scene_from_string("softplan: 1\nplanner: {tree_seed: 2}\n", "t").ok());
}

}  // namespace
}  // namespace softplan
