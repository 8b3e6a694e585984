// Roadmap tests. Planner outcomes are statistical: each property is asserted over a fixed set of
// seeds with a stated minimum success rate, never on one lucky seed.

#include "plan/roadmap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <utility>
#include <vector>

#include "plan/roadmap_test_support.hpp"
#include "scene/scene_enums.hpp"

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

// ---------------------------------------------------------------------------------------------
// connect, reseed, graph()/import_graph, PlanningStop, find_path's QueryEnd, counters().

using test::expect_same_graph;
using test::same_bits;
using test::same_edges;

// A roadmap holding exactly these milestones and edges, nothing grown.
Roadmap imported(const RoadmapConfig& config, const WallWorld& world,
                 const std::vector<Vec3>& milestones, const std::vector<RoadmapEdge>& edges = {},
                 const std::vector<RoadmapEdge>& unchecked = {}) {
  Roadmap roadmap(config, world.validity());
  const Result<bool> ok = roadmap.import_graph({milestones, edges, unchecked});
  EXPECT_TRUE(ok.ok());
  return roadmap;
}

// Two milestones on the same side of the wall (a clear segment) and one behind the wall whose
// segment from the first crosses the solid part (y = z = 0.65 at x = 0, outside the hole).
const std::vector<Vec3> kThree{{-0.8, 0.5, 0.5}, {-0.8, -0.5, -0.5}, {0.8, 0.8, 0.8}};

TEST(RoadmapConnectTest, AddsAValidEdgeAndRefusesAnInvalidOne) {
  WallWorld world;
  ASSERT_TRUE(segment_clear(world, kThree[0], kThree[1]));
  ASSERT_FALSE(segment_clear(world, kThree[0], kThree[2]));
  Roadmap roadmap = imported(wall_config(PlannerKind::kPrm, 1), world, kThree);
  ASSERT_EQ(roadmap.edge_count(), 0U);
  const std::int64_t checks = roadmap.counters().motion_checks;
  EXPECT_TRUE(roadmap.connect(0, 1));
  EXPECT_TRUE(roadmap.has_edge(1, 0));
  EXPECT_EQ(roadmap.edge_count(), 1U);
  EXPECT_GT(roadmap.counters().motion_checks, checks);  // the edge was checked, not assumed
  EXPECT_FALSE(roadmap.connect(0, 2));
  EXPECT_FALSE(roadmap.connect(2, 0));
  EXPECT_FALSE(roadmap.has_edge(0, 2));
  EXPECT_EQ(roadmap.edge_count(), 1U);
  // Nonsense ids and a self loop are refused, not a crash.
  EXPECT_FALSE(roadmap.connect(0, 0));
  EXPECT_FALSE(roadmap.connect(0, 3));
  EXPECT_FALSE(roadmap.connect(-1, 0));
  EXPECT_EQ(roadmap.edge_count(), 1U);
}

// An existing edge: true (either order) and nothing is added twice.
TEST(RoadmapConnectTest, ReturnsTrueForAnExistingEdge) {
  WallWorld world;
  Roadmap roadmap = imported(wall_config(PlannerKind::kPrm, 1), world, kThree, {{0, 1}});
  EXPECT_TRUE(roadmap.connect(0, 1));
  EXPECT_TRUE(roadmap.connect(1, 0));
  EXPECT_EQ(roadmap.edge_count(), 1U);
}

// A removed edge stays removed: connect refuses it although its motion is valid, and a shortcut
// that would jump along it keeps the detour instead.
TEST(RoadmapConnectTest, NeverReAddsARemovedEdge) {
  WallWorld world;
  RoadmapConfig config = wall_config(PlannerKind::kPrm, 1);
  config.shortcut = true;
  // 0 and 1 see each other; 2 is a detour between them.
  const std::vector<Vec3> m{{-0.8, -0.2, 0.0}, {-0.8, 0.2, 0.0}, {-0.6, 0.0, 0.0}};
  Roadmap roadmap = imported(config, world, m, {{0, 1}, {0, 2}, {1, 2}});
  ASSERT_TRUE(roadmap.motion_valid(m[0], m[1]));
  ASSERT_TRUE(roadmap.remove_edge(1, 0));
  EXPECT_FALSE(roadmap.connect(0, 1));
  EXPECT_FALSE(roadmap.connect(1, 0));
  EXPECT_FALSE(roadmap.has_edge(0, 1));
  const std::vector<MilestoneId> path = roadmap.shortest_path(0, 1);
  EXPECT_EQ(path, (std::vector<MilestoneId>{0, 2, 1}));
  EXPECT_FALSE(roadmap.has_edge(0, 1));
  EXPECT_EQ(roadmap.edge_count(), 2U);
}

// A temporary block (a moving obstacle in the way) is undone by restore_edge: the edge is back
// and the next path takes it; an edge through a region blocked since stays out.
TEST(RoadmapConnectTest, RestoreEdgePutsBackARemovedEdgeUnlessARegionBlocksIt) {
  WallWorld world;
  const std::vector<Vec3> m{{-0.8, -0.2, 0.0}, {-0.8, 0.2, 0.0}, {-0.6, 0.0, 0.0}};
  Roadmap roadmap = imported(wall_config(PlannerKind::kPrm, 1), world, m, {{0, 1}, {0, 2}, {1, 2}});
  ASSERT_TRUE(roadmap.remove_edge(0, 1));
  EXPECT_EQ(roadmap.shortest_path(0, 1), (std::vector<MilestoneId>{0, 2, 1}));
  EXPECT_TRUE(roadmap.restore_edge(1, 0));
  EXPECT_TRUE(roadmap.has_edge(0, 1));
  EXPECT_EQ(roadmap.shortest_path(0, 1), (std::vector<MilestoneId>{0, 1}));
  EXPECT_TRUE(roadmap.restore_edge(0, 1));  // already there
  ASSERT_TRUE(roadmap.remove_edge(0, 1));
  roadmap.block_region({-0.8, 0.0, 0.0}, 0.05);  // across the edge, clear of its ends
  EXPECT_FALSE(roadmap.restore_edge(0, 1));
  EXPECT_FALSE(roadmap.has_edge(0, 1));
  EXPECT_FALSE(roadmap.restore_edge(0, 0));
  EXPECT_FALSE(roadmap.restore_edge(0, 99));
}

// kLazyPrm: an imported unchecked edge that crosses the wall is validated by the first query
// that uses it and dropped; afterwards connect refuses it like any invalid edge.
TEST(RoadmapConnectTest, LazyUncheckedInvalidEdgeIsDroppedByTheQuery) {
  WallWorld world;
  Roadmap roadmap = imported(wall_config(PlannerKind::kLazyPrm, 1), world, {kThree[0], kThree[2]},
                             {{0, 1}}, {{0, 1}});
  ASSERT_TRUE(roadmap.has_edge(0, 1));
  EXPECT_TRUE(roadmap.shortest_path(0, 1).empty());
  EXPECT_FALSE(roadmap.has_edge(0, 1));
  EXPECT_FALSE(roadmap.connect(0, 1));
  // The same edge imported as checked is trusted as it is (the cache's contract).
  Roadmap trusted =
      imported(wall_config(PlannerKind::kLazyPrm, 1), world, {kThree[0], kThree[2]}, {{0, 1}});
  EXPECT_EQ(trusted.shortest_path(0, 1), (std::vector<MilestoneId>{0, 1}));
}

// connect() is the loop's direct start–goal attempt and its answer becomes
// report.trace.direct_connection. On kLazyPrm attach() may already have linked start and goal by
// an *unchecked* edge; connect() validates it (it used to return true for any existing edge).
TEST(RoadmapConnectTest, LazyConnectValidatesAnExistingUncheckedEdge) {
  WallWorld world;
  world.has_hole = false;
  Roadmap roadmap(wall_config(PlannerKind::kLazyPrm, 1), world.validity());
  const MilestoneId s = roadmap.attach(kStart).value();
  const MilestoneId g = roadmap.attach(kGoal).value();
  ASSERT_TRUE(roadmap.has_edge(s, g));  // unchecked, through the wall
  ASSERT_FALSE(roadmap.motion_valid(kStart, kGoal));
  EXPECT_FALSE(roadmap.connect(s, g));
  EXPECT_FALSE(roadmap.has_edge(s, g));
}

// Reseeding two roadmaps that were grown alike and growing them on gives identical roadmaps; so
// does reseeding a roadmap rebuilt by import_graph(graph()) of the first: the property that makes
// a run with the roadmap cache equal to one without.
class ReseedTest : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(ReseedTest, ImportedAndGrownRoadmapsGrowAlikeAfterReseed) {
  WallWorld world;
  const RoadmapConfig config = wall_config(GetParam(), 4);
  Roadmap original(config, world.validity());
  ASSERT_EQ(original.grow(150), 150);
  const RoadmapGraph initial = original.graph();
  Roadmap twin(config, world.validity());
  ASSERT_EQ(twin.grow(150), 150);
  Roadmap copy(config, world.validity());
  ASSERT_TRUE(copy.import_graph(initial).ok());
  expect_same_graph(copy.graph(), initial);

  original.reseed(11);
  original.grow(100);
  twin.reseed(11);
  twin.grow(100);
  copy.reseed(11);
  copy.grow(100);
  const RoadmapGraph grown = original.graph();
  ASSERT_EQ(grown.milestones.size(), 250U);
  expect_same_graph(twin.graph(), grown);
  expect_same_graph(copy.graph(), grown);

  // Start and goal attach alike and the query answers alike.
  const std::vector<MilestoneId> pa =
      original.shortest_path(original.attach(kStart).value(), original.attach(kGoal).value());
  const std::vector<MilestoneId> pc =
      copy.shortest_path(copy.attach(kStart).value(), copy.attach(kGoal).value());
  EXPECT_EQ(pa, pc);
  expect_same_graph(copy.graph(), original.graph());

  // A different reseed gives different growth (so the comparison above is not vacuous).
  Roadmap other(config, world.validity());
  ASSERT_TRUE(other.import_graph(initial).ok());
  other.reseed(12);
  other.grow(100);
  EXPECT_FALSE(same_bits(other.milestones(), grown.milestones));
}

INSTANTIATE_TEST_SUITE_P(RoadmapKinds, ReseedTest,
                         ::testing::Values(PlannerKind::kPrm, PlannerKind::kLazyPrm,
                                           PlannerKind::kPrmStar),
                         [](const auto& param_info) {
                           return std::string(kPlannerKinds.name(param_info.param));
                         });

// kLazyPrm: growth adds every edge unchecked; graph() exports them and import_graph restores
// them, so the copy still validates them before it trusts them.
TEST(RoadmapGraphTest, LazyUncheckedEdgesSurviveGraphAndImport) {
  WallWorld world;
  const RoadmapConfig config = wall_config(PlannerKind::kLazyPrm, 2);
  Roadmap original(config, world.validity());
  original.grow(200);
  const RoadmapGraph grown = original.graph();
  ASSERT_FALSE(grown.edges.empty());
  EXPECT_TRUE(same_edges(grown.unchecked, grown.edges));  // nothing validated yet
  EXPECT_TRUE(std::is_sorted(grown.unchecked.begin(), grown.unchecked.end(),
                             [](const RoadmapEdge& l, const RoadmapEdge& r) {
                               return l.a != r.a ? l.a < r.a : l.b < r.b;
                             }));
  // A query validates (and drops) some of them.
  const MilestoneId s = original.attach(kStart).value();
  const MilestoneId g = original.attach(kGoal).value();
  const std::vector<MilestoneId> path = original.shortest_path(s, g);
  const RoadmapGraph queried = original.graph();
  EXPECT_LT(queried.unchecked.size(), queried.edges.size());
  ASSERT_FALSE(queried.unchecked.empty());

  Roadmap copy(config, world.validity());
  ASSERT_TRUE(copy.import_graph(queried).ok());
  expect_same_graph(copy.graph(), queried);
  // The same query again on both: the same answer and the same edges validated or dropped.
  EXPECT_EQ(copy.shortest_path(s, g), original.shortest_path(s, g));
  expect_same_graph(copy.graph(), original.graph());
  // Every edge of a returned lazy path is valid: the restored unchecked edges were checked.
  const std::vector<MilestoneId> again = copy.shortest_path(s, g);
  for (std::size_t i = 0; i + 1 < again.size(); ++i)
    EXPECT_TRUE(segment_clear(world, copy.milestone(again[i]), copy.milestone(again[i + 1])));
}

TEST(RoadmapGraphTest, ImportRefusesANonEmptyRoadmapAndMissingMilestones) {
  WallWorld world;
  const RoadmapConfig config = wall_config(PlannerKind::kLazyPrm, 1);
  const std::vector<Vec3> two{kThree[0], kThree[1]};
  {
    Roadmap roadmap(config, world.validity());
    ASSERT_TRUE(roadmap.attach(kStart).ok());
    EXPECT_FALSE(roadmap.import_graph({two, {{0, 1}}, {}}).ok());
    EXPECT_EQ(roadmap.milestone_count(), 1U);
  }
  const std::vector<RoadmapGraph> bad{
      {two, {{0, 2}}, {}},        // edge to a missing milestone
      {two, {{-1, 0}}, {}},       // negative id
      {two, {{1, 1}}, {}},        // self loop
      {two, {{0, 1}}, {{0, 7}}},  // unchecked edge to a missing milestone
      {{}, {{0, 1}}, {}},         // edges without milestones
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    Roadmap roadmap(config, world.validity());
    const Result<bool> r = roadmap.import_graph(bad[i]);
    EXPECT_FALSE(r.ok()) << "case " << i;
    EXPECT_FALSE(r.diagnostics().empty()) << "case " << i;
    // Refused as a whole: nothing half-imported, and a good graph still goes in afterwards.
    EXPECT_EQ(roadmap.milestone_count(), 0U) << "case " << i;
    EXPECT_EQ(roadmap.edge_count(), 0U) << "case " << i;
    EXPECT_TRUE(roadmap.import_graph({two, {{0, 1}}, {}}).ok()) << "case " << i;
    EXPECT_EQ(roadmap.edge_count(), 1U) << "case " << i;
  }
}

// --- PlanningStop ---

TEST(PlanningStopTest, TheDefaultStopNeverStops) {
  const PlanningStop none;
  EXPECT_EQ(none.due(), StopReason::kNone);
  std::atomic<int> flag{0};
  PlanningStop clear;
  clear.interrupt = &flag;
  clear.deadline = std::chrono::steady_clock::now() + std::chrono::hours(1);
  EXPECT_EQ(clear.due(), StopReason::kNone);
  WallWorld world;
  world.has_hole = false;
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 1), world.validity());
  EXPECT_EQ(roadmap.grow(300, none), 300);
  EXPECT_EQ(roadmap.grow(100, clear), 100);
}

// A deadline already past: grow() polls before its first sample (and every 16 sampler calls),
// find_path stops after its first search.
TEST(PlanningStopTest, APastDeadlineStopsGrowthAndTheQuery) {
  WallWorld world;
  world.has_hole = false;
  PlanningStop stop;
  stop.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  EXPECT_EQ(stop.due(), StopReason::kDeadline);
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 1), world.validity());
  EXPECT_LE(roadmap.grow(500, stop), 16);
  const MilestoneId s = roadmap.attach(kStart).value();
  const MilestoneId g = roadmap.attach(kGoal).value();
  const std::size_t before = roadmap.milestone_count();
  const PathQuery q = find_path(roadmap, s, g, 2000, 200, stop);
  EXPECT_EQ(q.end, QueryEnd::kDeadline);
  EXPECT_TRUE(q.path.empty());
  EXPECT_LE(q.milestones_added, 16);
  EXPECT_LE(roadmap.milestone_count(), before + 16);
}

// The interrupt flag (what a SIGINT handler stores: the signal's number).
TEST(PlanningStopTest, AnInterruptFlagStopsGrowthAndTheQuery) {
  WallWorld world;
  world.has_hole = false;
  std::atomic<int> flag{2};
  PlanningStop stop;
  stop.interrupt = &flag;
  EXPECT_EQ(stop.due(), StopReason::kInterrupted);
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 1), world.validity());
  EXPECT_LE(roadmap.grow(500, stop), 16);
  const MilestoneId s = roadmap.attach(kStart).value();
  const MilestoneId g = roadmap.attach(kGoal).value();
  const PathQuery q = find_path(roadmap, s, g, 2000, 200, stop);
  EXPECT_EQ(q.end, QueryEnd::kInterrupted);
  EXPECT_TRUE(q.path.empty());
}

// The flag raised while growth runs (here by the validity predicate itself, after 400 calls):
// growth ends within one polling interval instead of running to its count.
TEST(PlanningStopTest, AnInterruptDuringGrowthEndsItEarly) {
  WallWorld world;
  world.has_hole = false;
  std::atomic<int> flag{0};
  int calls = 0;
  const PointValidity validity = [&](const Vec3& p) {
    if (++calls == 400) flag.store(2);
    return world.valid(p);
  };
  PlanningStop stop;
  stop.interrupt = &flag;
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 1), validity);
  const int added = roadmap.grow(5000, stop);
  EXPECT_GT(added, 0);
  EXPECT_LT(added, 1000);
  EXPECT_EQ(stop.due(), StopReason::kInterrupted);
}

// kRrtConnect polls the stop inside its query too; the stop wins over "gave up".
TEST(PlanningStopTest, RrtConnectQueryStopsAtThePastDeadline) {
  WallWorld world;
  world.has_hole = false;
  PlanningStop stop;
  stop.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  Roadmap roadmap(wall_config(PlannerKind::kRrtConnect, 1), world.validity());
  const MilestoneId s = roadmap.attach(kStart).value();
  const MilestoneId g = roadmap.attach(kGoal).value();
  const PathQuery q = find_path(roadmap, s, g, 2000, 200, stop);
  EXPECT_EQ(q.end, QueryEnd::kDeadline);
  EXPECT_TRUE(q.path.empty());
}

// --- find_path's QueryEnd and the counters ---

TEST(QueryEndTest, FoundThroughTheHole) {
  WallWorld world;
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 1), world.validity());
  roadmap.grow(300);
  const MilestoneId s = roadmap.attach(kStart).value();
  const MilestoneId g = roadmap.attach(kGoal).value();
  const PathQuery q = find_path(roadmap, s, g, 3000, 300);
  EXPECT_EQ(q.end, QueryEnd::kFound);
  ASSERT_FALSE(q.path.empty());
  EXPECT_EQ(q.path.front(), s);
  EXPECT_EQ(q.path.back(), g);
  EXPECT_GE(q.searches, 1);
}

// The wall spans the whole bounds: growth runs to max_milestones in growth_step rounds
// (102 -> 202 -> 302 -> 400), then the query reports the budget.
TEST(QueryEndTest, MilestoneBudgetOnABlockedWorld) {
  WallWorld world;
  world.has_hole = false;
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 1), world.validity());
  roadmap.grow(100);
  const MilestoneId s = roadmap.attach(kStart).value();
  const MilestoneId g = roadmap.attach(kGoal).value();
  const PathQuery q = find_path(roadmap, s, g, 400, 100);
  EXPECT_EQ(q.end, QueryEnd::kMilestoneBudget);
  EXPECT_TRUE(q.path.empty());
  EXPECT_EQ(roadmap.milestone_count(), 400U);
  EXPECT_EQ(q.milestones_added, 298);
  EXPECT_EQ(q.rounds, 3);
  EXPECT_EQ(q.searches, 4);
}

// One RRTConnect iteration cannot cross a wall that has no hole: the planner gives up, and no
// roadmap growth is tried for kRrtConnect.
TEST(QueryEndTest, RrtConnectGivesUpOnABlockedWorld) {
  WallWorld world;
  world.has_hole = false;
  RoadmapConfig config = wall_config(PlannerKind::kRrtConnect, 1);
  config.rrt_max_iterations = 1;
  Roadmap roadmap(config, world.validity());
  const MilestoneId s = roadmap.attach(kStart).value();
  const MilestoneId g = roadmap.attach(kGoal).value();
  const PathQuery q = find_path(roadmap, s, g, 2000, 200);
  EXPECT_EQ(q.end, QueryEnd::kPlannerGaveUp);
  EXPECT_TRUE(q.path.empty());
  EXPECT_EQ(q.rounds, 0);
  EXPECT_EQ(roadmap.counters().rrt_queries, 1);
  EXPECT_EQ(roadmap.milestone_count(), 2U);
}

// Free space is two tiny balls round start and goal, with a wall between them: no sample ever
// lands there, so growth adds nothing and the query says so.
TEST(QueryEndTest, NoFreeSpaceWhenNothingCanBeSampled) {
  WallWorld world;
  world.has_hole = false;
  const PointValidity validity = [world](const Vec3& p) {
    return world.valid(p) && (norm(p - kStart) < 1e-4 || norm(p - kGoal) < 1e-4);
  };
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 1), validity);
  const MilestoneId s = roadmap.attach(kStart).value();
  const MilestoneId g = roadmap.attach(kGoal).value();
  const PathQuery q = find_path(roadmap, s, g, 1000, 50);
  EXPECT_EQ(q.end, QueryEnd::kNoFreeSpace);
  EXPECT_EQ(q.milestones_added, 0);
  EXPECT_EQ(q.rounds, 1);
  const RoadmapCounters c = roadmap.counters();
  EXPECT_EQ(c.milestones_grown, 0);
  EXPECT_GT(c.sampler_calls, 0);
}

TEST(QueryEndTest, CountersFollowGrowth) {
  WallWorld world;
  Roadmap roadmap(wall_config(PlannerKind::kPrm, 1), world.validity());
  const RoadmapCounters zero = roadmap.counters();
  EXPECT_EQ(zero.sampler_calls, 0);
  EXPECT_EQ(zero.milestones_grown, 0);
  EXPECT_EQ(zero.motion_checks, 0);
  EXPECT_EQ(roadmap.grow(200), 200);
  const RoadmapCounters c = roadmap.counters();
  EXPECT_EQ(c.milestones_grown, 200);
  EXPECT_GE(c.sampler_calls, c.milestones_grown);
  EXPECT_GT(c.motion_checks, 0);
  EXPECT_EQ(c.rrt_queries, 0);
  // attach is not growth; a second grow adds to the totals.
  roadmap.attach(kStart).value();
  EXPECT_EQ(roadmap.counters().milestones_grown, 200);
  roadmap.grow(50);
  EXPECT_EQ(roadmap.counters().milestones_grown, 250);
  EXPECT_GE(roadmap.counters().sampler_calls, 250);
}

}  // namespace
}  // namespace softplan
