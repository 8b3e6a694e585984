// Roadmap tests. Planner outcomes are statistical: each property is asserted over a fixed set of
// seeds with a stated minimum success rate, never on one lucky seed.

#include "softplan/plan/roadmap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <utility>
#include <vector>

#include "softplan/scene/scene_enums.hpp"

namespace softplan {
namespace {

// Box [-1, 1]³ cut by the wall |x| < 0.1 with a square hole |y|, |z| < hole_half. The solid part
// is the union of four boxes (above, below, left and right of the hole); validity = Euclidean
// distance to each box at least `clearance`.
double box_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 d = component_max(component_max(lo - p, p - hi), Vec3{});
  const bool inside =
      p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y && p.z > lo.z && p.z < hi.z;
  return inside ? -1.0 : norm(d);
}

struct WallWorld {
  double hole_half = 0.3;
  double clearance = 0.05;
  bool has_hole = true;

  [[nodiscard]] bool valid(const Vec3& p) const {
    const double h = has_hole ? hole_half : 0.0;
    const double big = 10.0;
    const Vec3 boxes[4][2] = {{{-0.1, h, -big}, {0.1, big, big}},
                              {{-0.1, -big, -big}, {0.1, -h, big}},
                              {{-0.1, -h, h}, {0.1, h, big}},
                              {{-0.1, -h, -big}, {0.1, h, -h}}};
    for (const auto& box : boxes)
      if (box_distance(p, box[0], box[1]) < clearance) return false;
    return true;
  }

  [[nodiscard]] PointValidity validity() const {
    return [w = *this](const Vec3& p) { return w.valid(p); };
  }
};

RoadmapConfig wall_config(PlannerKind kind, unsigned seed) {
  RoadmapConfig config;
  config.kind = kind;
  config.bounds = {{-1, -1, -1}, {1, 1, 1}};
  config.k_nearest = 10;
  config.motion_resolution = 0.01;
  config.seed = seed;
  return config;
}

constexpr Vec3 kStart{-0.8, 0.0, 0.0};
constexpr Vec3 kGoal{0.8, 0.0, 0.0};

// Independent re-check of a straight segment at 2 mm (finer than the planner's 10 mm): a path
// that passes this is collision-free up to that resolution.
bool segment_clear(const WallWorld& world, const Vec3& a, const Vec3& b) {
  const int n = std::max(1, static_cast<int>(std::ceil(norm(b - a) / 0.002)));
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    // Accept a tolerance of one planner step: the planner checks every 10 mm, so a corner can be
    // clipped by at most half a step; we re-check against a clearance reduced accordingly.
    WallWorld loose = world;
    loose.clearance = world.clearance - 0.006;
    if (!loose.valid(a + t * (b - a))) return false;
  }
  return true;
}

double path_length(const Roadmap& roadmap, const std::vector<MilestoneId>& path) {
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    length += norm(roadmap.milestone(path[i + 1]) - roadmap.milestone(path[i]));
  return length;
}

// Textbook Dijkstra over the exported edge list, to check the roadmap's A* against.
double dijkstra_length(const Roadmap& roadmap, MilestoneId from, MilestoneId to) {
  const std::vector<Vec3> m = roadmap.milestones();
  std::vector<std::vector<std::pair<MilestoneId, double>>> adj(m.size());
  for (const RoadmapEdge& e : roadmap.edges()) {
    const double w = norm(m[e.a] - m[e.b]);
    adj[e.a].emplace_back(e.b, w);
    adj[e.b].emplace_back(e.a, w);
  }
  std::vector<double> dist(m.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, MilestoneId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  dist[from] = 0.0;
  q.emplace(0.0, from);
  while (!q.empty()) {
    auto [d, u] = q.top();
    q.pop();
    if (d > dist[u]) continue;
    for (auto [v, w] : adj[u])
      if (d + w < dist[v]) {
        dist[v] = d + w;
        q.emplace(dist[v], v);
      }
  }
  return dist[to];
}

TEST(RoadmapTest, SameSeedGivesTheSameRoadmap) {
  WallWorld world;
  Roadmap a(wall_config(PlannerKind::kPrm, 7), world.validity());
  a.grow(300);
  Roadmap b(wall_config(PlannerKind::kPrm, 7), world.validity());
  b.grow(300);
  ASSERT_EQ(a.milestone_count(), 300U);
  ASSERT_EQ(a.milestones(), b.milestones());
  const auto ea = a.edges();
  const auto eb = b.edges();
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t i = 0; i < ea.size(); ++i) {
    EXPECT_EQ(ea[i].a, eb[i].a);
    EXPECT_EQ(ea[i].b, eb[i].b);
  }
  Roadmap c(wall_config(PlannerKind::kPrm, 8), world.validity());
  c.grow(300);
  EXPECT_NE(a.milestones(), c.milestones());
}

TEST(RoadmapTest, MilestonesAreValidAndInsideTheBounds) {
  WallWorld world;
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 3), world.validity());
  EXPECT_EQ(roadmap.grow(400), 400);
  for (const Vec3& p : roadmap.milestones()) {
    EXPECT_TRUE(world.valid(p));
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(p[i], -1.0);
      EXPECT_LE(p[i], 1.0);
    }
  }
}

TEST(RoadmapTest, AttachReusesAnExistingMilestoneAndRejectsInvalidPoints) {
  WallWorld world;
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 3), world.validity());
  roadmap.grow(50);
  const Result<MilestoneId> s = roadmap.attach(kStart);
  ASSERT_TRUE(s.ok());
  const std::size_t n = roadmap.milestone_count();
  const Result<MilestoneId> again = roadmap.attach(kStart);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(s.value(), again.value());
  EXPECT_EQ(roadmap.milestone_count(), n);
  EXPECT_FALSE(roadmap.attach({0.0, 0.9, 0.0}).ok());  // inside the wall
  EXPECT_FALSE(roadmap.attach({3.0, 0.0, 0.0}).ok());  // outside the bounds
}

// Statistical: over 20 fixed seeds each planner kind finds a start-goal path through the hole
// in at least 19, and every path it returns is collision-free on an independent fine check.
class PlannerKindTest : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(PlannerKindTest, SolvesTheWallWithAHoleOverSeeds) {
  WallWorld world;
  int solved = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Roadmap roadmap(wall_config(GetParam(), seed), world.validity());
    roadmap.grow(300);
    const MilestoneId s = roadmap.attach(kStart).value();
    const MilestoneId g = roadmap.attach(kGoal).value();
    const PathQuery q = find_path(roadmap, s, g, 3000, 300);
    if (q.path.empty()) continue;
    ++solved;
    EXPECT_EQ(q.path.front(), s);
    EXPECT_EQ(q.path.back(), g);
    for (std::size_t i = 0; i + 1 < q.path.size(); ++i) {
      EXPECT_TRUE(roadmap.has_edge(q.path[i], q.path[i + 1]));
      EXPECT_TRUE(
          segment_clear(world, roadmap.milestone(q.path[i]), roadmap.milestone(q.path[i + 1])))
          << "seed " << seed << " segment " << i;
    }
  }
  EXPECT_GE(solved, 19) << kPlannerKinds.name(GetParam());
}

INSTANTIATE_TEST_SUITE_P(AllKinds, PlannerKindTest,
                         ::testing::Values(PlannerKind::kPrm, PlannerKind::kLazyPrm,
                                           PlannerKind::kPrmStar, PlannerKind::kRrtConnect),
                         [](const auto& param_info) {
                           return std::string(kPlannerKinds.name(param_info.param));
                         });

// A* returns the shortest roadmap path: compared with a textbook Dijkstra over edges().
TEST(RoadmapTest, ShortestPathMatchesDijkstraOverSeeds) {
  WallWorld world;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    Roadmap roadmap(wall_config(PlannerKind::kPrm, seed), world.validity());
    roadmap.grow(300);
    const MilestoneId s = roadmap.attach(kStart).value();
    const MilestoneId g = roadmap.attach(kGoal).value();
    const std::vector<MilestoneId> path = roadmap.shortest_path(s, g);
    const double reference = dijkstra_length(roadmap, s, g);
    if (std::isinf(reference)) {
      EXPECT_TRUE(path.empty());
    } else {
      ASSERT_FALSE(path.empty());
      EXPECT_NEAR(path_length(roadmap, path), reference, 1e-9) << "seed " << seed;
    }
  }
}

TEST(RoadmapTest, NoPathIsReportedWithinTheMilestoneBudget) {
  WallWorld world;
  world.has_hole = false;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Roadmap roadmap(wall_config(PlannerKind::kPrm, seed), world.validity());
    roadmap.grow(200);
    const MilestoneId s = roadmap.attach(kStart).value();
    const MilestoneId g = roadmap.attach(kGoal).value();
    const PathQuery q = find_path(roadmap, s, g, 800, 200);
    EXPECT_TRUE(q.path.empty());
    EXPECT_EQ(roadmap.milestone_count(), 800U);
    EXPECT_EQ(q.milestones_added, 800 - 202);
  }
}

// Removing an edge keeps every milestone and every other edge; the re-query from the removed
// edge's first milestone avoids it; later growth never re-creates it.
TEST(RoadmapTest, RemovingAnEdgeDoesNotRebuildTheRoadmap) {
  WallWorld world;
  int replanned = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    for (PlannerKind kind : {PlannerKind::kPrm, PlannerKind::kLazyPrm}) {
      Roadmap roadmap(wall_config(kind, seed), world.validity());
      roadmap.grow(400);
      const MilestoneId s = roadmap.attach(kStart).value();
      const MilestoneId g = roadmap.attach(kGoal).value();
      const std::vector<MilestoneId> path = roadmap.shortest_path(s, g);
      if (path.size() < 3) continue;
      const std::vector<Vec3> before = roadmap.milestones();
      const std::vector<RoadmapEdge> edges_before = roadmap.edges();
      const MilestoneId u = path[1];
      const MilestoneId v = path[2];
      ASSERT_TRUE(roadmap.remove_edge(v, u));
      EXPECT_FALSE(roadmap.has_edge(u, v));
      EXPECT_FALSE(roadmap.remove_edge(u, v));
      EXPECT_EQ(roadmap.milestones(), before);
      EXPECT_EQ(roadmap.edges().size(), edges_before.size() - 1);
      const std::vector<MilestoneId> again = roadmap.shortest_path(u, g);
      if (!again.empty()) {
        ++replanned;
        EXPECT_EQ(again.front(), u);
        EXPECT_EQ(again.back(), g);
        for (std::size_t i = 0; i + 1 < again.size(); ++i)
          EXPECT_FALSE((again[i] == u && again[i + 1] == v) ||
                       (again[i] == v && again[i + 1] == u));
      }
      roadmap.grow(200);
      EXPECT_FALSE(roadmap.has_edge(u, v));
    }
  }
  EXPECT_GE(replanned, 18);  // of 20: a 400-milestone roadmap has alternatives almost always
}

// Blocking the hole separates the two halves: no path, and no edge crosses the blocked ball,
// even after the roadmap grows further.
TEST(RoadmapTest, BlockingTheOnlyPassageLeavesNoPath) {
  WallWorld world;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Roadmap roadmap(wall_config(PlannerKind::kPrm, seed), world.validity());
    roadmap.grow(400);
    const MilestoneId s = roadmap.attach(kStart).value();
    const MilestoneId g = roadmap.attach(kGoal).value();
    const int removed = roadmap.block_region({0.0, 0.0, 0.0}, 0.45);
    EXPECT_GT(removed, 0);
    const PathQuery q = find_path(roadmap, s, g, 800, 200);
    EXPECT_TRUE(q.path.empty()) << "seed " << seed;
    for (const RoadmapEdge& e : roadmap.edges()) {
      const Vec3 a = roadmap.milestone(e.a);
      const Vec3 b = roadmap.milestone(e.b);
      EXPECT_TRUE(a.x * b.x > 0.0 || std::abs(a.x) > 0.1 || std::abs(b.x) > 0.1 || norm(a) >= 0.45);
      // No edge may cross the wall plane at all: the only passage is blocked.
      EXPECT_FALSE(a.x < -0.1 && b.x > 0.1) << "seed " << seed;
      EXPECT_FALSE(b.x < -0.1 && a.x > 0.1) << "seed " << seed;
    }
    ASSERT_EQ(roadmap.blocked_regions().size(), 1U);
    EXPECT_FALSE(roadmap.attach({0.0, 0.0, 0.0}).ok());
  }
}

TEST(RoadmapTest, ShortcutPathsAreNoLongerAndStayOnRoadmapEdges) {
  WallWorld world;
  int shorter = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    RoadmapConfig plain = wall_config(PlannerKind::kPrm, seed);
    RoadmapConfig cut = plain;
    cut.shortcut = true;
    Roadmap a(plain, world.validity());
    Roadmap b(cut, world.validity());
    a.grow(300);
    b.grow(300);
    const std::vector<MilestoneId> pa =
        a.shortest_path(a.attach(kStart).value(), a.attach(kGoal).value());
    const MilestoneId bs = b.attach(kStart).value();
    const MilestoneId bg = b.attach(kGoal).value();
    const std::vector<MilestoneId> pb = b.shortest_path(bs, bg);
    ASSERT_EQ(pa.empty(), pb.empty());
    if (pa.empty()) continue;
    const double la = path_length(a, pa);
    const double lb = path_length(b, pb);
    EXPECT_LE(lb, la + 1e-12);
    if (lb < la - 1e-9) ++shorter;
    EXPECT_EQ(pb.front(), bs);
    EXPECT_EQ(pb.back(), bg);
    for (std::size_t i = 0; i + 1 < pb.size(); ++i) {
      EXPECT_TRUE(b.has_edge(pb[i], pb[i + 1]));
      EXPECT_TRUE(segment_clear(world, b.milestone(pb[i]), b.milestone(pb[i + 1])));
    }
  }
  EXPECT_GE(shorter, 5);  // a roadmap path zig-zags; shortcutting straightens most of them
}

}  // namespace
}  // namespace softplan
