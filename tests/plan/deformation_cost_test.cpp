// The deformation-cost estimate (src/plan/deformation_cost.hpp) and the least-cost roadmap over
// soft obstacles: analytic values of the estimate, its monotonicity and additivity, and the route
// the planner chooses between a short way through a soft obstacle and a longer free one
// (statistical over fixed seeds).

#include "plan/deformation_cost.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "plan/roadmap.hpp"
#include "plan/roadmap_cache.hpp"
#include "plan/roadmap_test_support.hpp"
#include "scene/obstacle_field.hpp"

namespace softplan {
namespace {

constexpr double kBodyRadius = 0.25;

SoftObstacle blob(const Vec3& position, double radius, double stiffness, double gas) {
  SoftObstacle o;
  o.name = "blob";
  o.body.mesh = make_icosphere(2, radius);
  o.body.position = position;
  o.body.stiffness = stiffness;
  o.body.gas_amount = gas;
  return o;
}

SoftObstacle curtain(const Vec3& position, double width, double height) {
  SoftObstacle o;
  o.name = "curtain";
  o.body.mesh_kind = BodyMeshKind::kSheet;
  o.body.mesh = make_sheet(width, height, 8);
  o.body.position = position;
  o.body.stiffness = 500.0;
  o.body.gas_amount = 0.0;
  return o;
}

TEST(IndentationEnergyTest, ZeroWithoutOverlap) {
  const SoftMaterial m{1000.0, 10.0, 1.0};
  EXPECT_EQ(indentation_energy(0.0, kBodyRadius, m), 0.0);
  EXPECT_EQ(indentation_energy(-0.3, kBodyRadius, m), 0.0);
  EXPECT_EQ(indentation_energy(0.1, 0.0, m), 0.0);
  EXPECT_EQ(indentation_energy(std::nan(""), kBodyRadius, m), 0.0);
}

// At δ = r the membrane term of a sheet (no gas) is c·√3·k·(1/2)²·2πr²; a pressurised obstacle's
// energy is its gas's, G·ln(V₀ / (V₀ − ΔV)) with ΔV half the ball at δ = r and all of it at 2r.
TEST(IndentationEnergyTest, MatchesTheFormulaAtHalfAndFullDepth) {
  const double k = 1000.0;
  const double r = kBodyRadius;
  const double membrane =
      kMembraneCalibration * std::numbers::sqrt3 * k * 0.25 * 2.0 * std::numbers::pi * r * r;
  EXPECT_NEAR(indentation_energy(r, r, {k, 0.0, 0.0}), membrane, 1e-9 * membrane);
  EXPECT_NEAR(indentation_energy(2.0 * r, r, {k, 0.0, 0.0}), membrane, 1e-9 * membrane);
  const double g = 10.0;
  const double v0 = 2.0;
  const double half_ball = 2.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(indentation_energy(r, r, {k, g, v0}), g * std::log(v0 / (v0 - half_ball)), 1e-12);
  EXPECT_NEAR(indentation_energy(2.0 * r, r, {k, g, v0}), g * std::log(v0 / (v0 - 2.0 * half_ball)),
              1e-12);
  // Gas in an open mesh (no volume) is no gas: the membrane answers.
  EXPECT_NEAR(indentation_energy(r, r, {k, g, 0.0}), membrane, 1e-9 * membrane);
}

TEST(IndentationEnergyTest, MonotoneInDepthAndStiffness) {
  const SoftMaterial soft_sheet{500.0, 0.0, 0.0};
  const SoftMaterial stiff_sheet{2000.0, 0.0, 0.0};
  const SoftMaterial blob{500.0, 10.0, 1.0};
  const SoftMaterial stiff_blob{2000.0, 10.0, 1.0};
  double last_sheet = 0.0;
  double last_blob = 0.0;
  for (int i = 1; i <= 100; ++i) {
    const double depth = 2.0 * kBodyRadius * i / 100.0;
    const double sheet = indentation_energy(depth, kBodyRadius, soft_sheet);
    const double gas = indentation_energy(depth, kBodyRadius, blob);
    // The membrane grows strictly up to r and is held there; the gas grows strictly up to 2r.
    if (depth <= kBodyRadius)
      EXPECT_GT(sheet, last_sheet) << "depth " << depth;
    else
      EXPECT_EQ(sheet, last_sheet) << "depth " << depth;
    EXPECT_GT(gas, last_blob) << "depth " << depth;
    EXPECT_NEAR(indentation_energy(depth, kBodyRadius, stiff_sheet), 4.0 * sheet, 1e-9 * sheet);
    EXPECT_EQ(indentation_energy(depth, kBodyRadius, stiff_blob), gas);  // the gas pays
    last_sheet = sheet;
    last_blob = gas;
  }
  // Past 2r nothing more is displaced.
  EXPECT_EQ(indentation_energy(3.0 * kBodyRadius, kBodyRadius, blob), last_blob);
}

TEST(DeformationEstimateTest, ZeroOutsideTheBodyRadius) {
  const DeformationEstimate est({blob({0, 0, 0}, 0.5, 1000.0, 10.0)}, kBodyRadius);
  // The icosphere's faces lie within 0.5 of the centre: 0.76 is clear of the ball of 0.25.
  EXPECT_EQ(est.point_energy({0.76, 0.0, 0.0}), 0.0);
  EXPECT_EQ(est.point_energy({0.0, -3.0, 0.0}), 0.0);
  EXPECT_EQ(est.edge_energy({-2, 1, 0}, {2, 1, 0}, 0.02), 0.0);
  EXPECT_EQ(est.edge_energy({0, 0, 0}, {0, 0, 0}, 0.02), 0.0);  // no length, no energy
  EXPECT_GT(est.point_energy({0.6, 0.0, 0.0}), 0.0);
  EXPECT_GT(est.edge_energy({-2, 0, 0}, {2, 0, 0}, 0.02), 0.0);
}

TEST(DeformationEstimateTest, DepthGrowsTowardTheCentre) {
  const DeformationEstimate est({blob({0, 0, 0}, 0.5, 1000.0, 10.0)}, kBodyRadius);
  double last_depth = 0.0;
  double last_energy = 0.0;
  for (int i = 0; i <= 80; ++i) {
    const Vec3 c{0.8 - 0.01 * i, 0.0, 0.0};
    const double d = est.depth(0, c);
    const double e = est.point_energy(c);
    EXPECT_GE(d, last_depth - 1e-12) << c.x;
    EXPECT_GE(e, last_energy - 1e-9) << c.x;
    last_depth = d;
    last_energy = e;
  }
  EXPECT_DOUBLE_EQ(est.depth(0, {0, 0, 0}), 2.0 * kBodyRadius);  // the whole ball inside
}

TEST(DeformationEstimateTest, MonotoneInStiffness) {
  const DeformationEstimate soft({blob({0, 0, 0}, 0.5, 500.0, 0.0)}, kBodyRadius);
  const DeformationEstimate stiff({blob({0, 0, 0}, 0.5, 1500.0, 0.0)}, kBodyRadius);
  const double e_soft = soft.edge_energy({-1, 0.2, 0}, {1, 0.2, 0}, 0.02);
  EXPECT_GT(e_soft, 0.0);
  // No gas: the energy is linear in the stiffness.
  EXPECT_NEAR(stiff.edge_energy({-1, 0.2, 0}, {1, 0.2, 0}, 0.02), 3.0 * e_soft, 1e-9 * e_soft);
}

// Additive: an edge split where its samples fall on the same points costs the sum of its parts.
TEST(DeformationEstimateTest, AdditiveAlongAnEdge) {
  const DeformationEstimate est({blob({0, 0, 0}, 0.5, 1000.0, 10.0)}, kBodyRadius);
  const Vec3 a{-1.0, 0.1, 0.0};
  const Vec3 b{0.0, 0.1, 0.0};
  const Vec3 c{1.0, 0.1, 0.0};
  const double whole = est.edge_energy(a, c, 0.02);                                // 100 pieces
  const double parts = est.edge_energy(a, b, 0.02) + est.edge_energy(b, c, 0.02);  // 50 + 50
  EXPECT_GT(whole, 0.0);
  EXPECT_NEAR(whole, parts, 1e-9 * whole);
  // And the same either way along it.
  EXPECT_NEAR(est.edge_energy(c, a, 0.02), whole, 1e-9 * whole);
}

// A cloth has no inside: the depth is the ball's overlap with the sheet, at most r, and no gas.
TEST(DeformationEstimateTest, SheetDepthIsAtMostTheRadius) {
  SoftObstacle sheet = curtain({0, 0, 0}, 1.0, 1.0);  // in the x–y plane
  const DeformationEstimate est({sheet}, kBodyRadius);
  EXPECT_NEAR(est.depth(0, {0, 0, 0}), kBodyRadius, 1e-12);
  EXPECT_NEAR(est.depth(0, {0, 0, 0.1}), kBodyRadius - 0.1, 1e-12);
  EXPECT_EQ(est.depth(0, {0, 0, 0.3}), 0.0);
  EXPECT_GT(est.edge_energy({0, 0, -1}, {0, 0, 1}, 0.02), 0.0);
}

// A point is within an obstacle's limits while the predicted membrane strain,
// √kMembraneCalibration · δ / (2 (2r − δ)), stays under max_spring_strain: on the sheet itself
// (δ = r) that is √0.01 · 0.5 = 0.05, so a limit of 0.02 blocks it and 0.1 does not; the crossover
// for 0.02 lies at δ / (2r − δ) = 0.4, i.e. δ = 0.8r / 1.4 (a centre 0.43 r from the sheet).
TEST(DeformationEstimateTest, LimitsBlockWhereThePredictedStrainBreaksThem) {
  SoftObstacle fragile = curtain({0, 0, 0}, 1.0, 1.0);
  const DeformationEstimate unlimited({fragile}, kBodyRadius);
  EXPECT_TRUE(unlimited.within_limits({0, 0, 0}));
  fragile.limits.max_spring_strain = 0.02;
  const DeformationEstimate est({fragile}, kBodyRadius);
  EXPECT_FALSE(est.within_limits({0, 0, 0}));
  const double crossover = kBodyRadius - 0.8 * kBodyRadius / 1.4;
  EXPECT_FALSE(est.within_limits({0, 0, crossover - 1e-3}));
  EXPECT_TRUE(est.within_limits({0, 0, crossover + 1e-3}));
  EXPECT_TRUE(est.within_limits({0, 0, 0.3}));  // no overlap at all
  fragile.limits.max_spring_strain = 0.1;
  EXPECT_TRUE(DeformationEstimate({fragile}, kBodyRadius).within_limits({0, 0, 0}));
}

// The volume limit of a closed obstacle: V/V0 after the ball's cap (height δ) is pushed in.
TEST(DeformationEstimateTest, VolumeLimitBlocksADeepIndentation) {
  SoftObstacle soft = blob({0, 0, 0}, 0.5, 200.0, 5.0);
  soft.limits.min_volume_ratio = 0.9;
  const DeformationEstimate est({soft}, kBodyRadius);
  EXPECT_TRUE(est.within_limits({0.74, 0, 0}));  // a 1 cm dent: V/V0 ≈ 0.9999
  EXPECT_FALSE(est.within_limits({0.3, 0, 0}));  // a 45 cm dent: V/V0 ≈ 0.88
}

// Rotation about the centroid, then the move to body.position (as the simulator places it).
TEST(DeformationEstimateTest, PlacesTheRestMeshLikeTheSimulator) {
  SoftObstacle sheet = curtain({1, 2, 3}, 2.0, 0.5);
  sheet.rotation = rotation_from_euler_deg({0.0, 90.0, 0.0});  // the sheet's x turns to −z
  const TriMesh placed = placed_soft_obstacle_mesh(sheet);
  for (std::size_t i = 0; i < placed.vertices.size(); ++i) {
    const Vec3 expect = sheet.rotation * sheet.body.mesh.vertices[i] + Vec3{1, 2, 3};
    EXPECT_NEAR(norm(placed.vertices[i] - expect), 0.0, 1e-12);
  }
  const DeformationEstimate est({sheet}, kBodyRadius);
  EXPECT_GT(est.point_energy({1.0, 2.0, 3.9}), 0.0);  // the turned sheet reaches z = 3 ± 1
  EXPECT_EQ(est.point_energy({1.9, 2.0, 3.0}), 0.0);  // and no longer reaches x = 1 ± 1
}

// The route-choice world: a wall x = 0 (|x| < 0.1, across the slab |z| < 0.3 of the bounds) with a
// hole |y| < 0.6 on the straight line start–goal, filled by a soft blob (radius 0.7), and a free
// gap above y = 2.2. Short route ≈ 4 m through the blob, the long one ≈ 6.1 m over the wall.
Scene route_scene(double soft_cost, SoftObstaclePolicy policy, PlannerKind kind) {
  Scene scene;
  scene.world.bounds = {{-2.5, -1.5, -0.3}, {2.5, 3.5, 0.3}};
  scene.body.mesh = make_icosphere(2, kBodyRadius);
  Obstacle lower;
  lower.kind = ObstacleKind::kBox;
  lower.center = {0.0, -1.05, 0.0};
  lower.half_extents = {0.1, 0.45, 0.5};
  Obstacle middle = lower;
  middle.center = {0.0, 1.4, 0.0};
  middle.half_extents = {0.1, 0.8, 0.5};
  scene.obstacles = {lower, middle};
  scene.soft_obstacles = {blob({0, 0, 0}, 0.7, 1000.0, 10.0)};
  scene.planner.kind = kind;
  scene.planner.soft_cost = soft_cost;
  scene.planner.soft_obstacles = policy;
  scene.planner.clearance = 0.1;
  scene.planner.initial_milestones = 500;
  return scene;
}

enum class Route { kNone, kThroughBlob, kOverWall };

// Where the path crosses x = 0.
Route route_of(const Roadmap& roadmap, const std::vector<MilestoneId>& path) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 a = roadmap.milestone(path[i]);
    const Vec3 b = roadmap.milestone(path[i + 1]);
    if ((a.x < 0.0) == (b.x < 0.0)) continue;
    const double y = a.y + (b.y - a.y) * (0.0 - a.x) / (b.x - a.x);
    return y < 1.0 ? Route::kThroughBlob : Route::kOverWall;
  }
  return Route::kNone;
}

struct Plan {
  Route route = Route::kNone;
  double length = 0.0;
  double energy = 0.0;  // J, the path's estimate
  bool enters_blob = false;
};

Plan plan_once(const Scene& scene, unsigned seed) {
  Scene s = scene;
  s.planner.seed = seed;
  const ObstacleField field(s.obstacles);
  Roadmap roadmap = make_scene_roadmap(s, field);
  roadmap.grow(s.planner.initial_milestones);
  const MilestoneId from = roadmap.attach({-2.0, 0.0, 0.0}).value();
  const MilestoneId to = roadmap.attach({2.0, 0.0, 0.0}).value();
  const PathQuery q = find_path(roadmap, from, to, 3000);
  Plan plan;
  if (q.path.empty()) return plan;
  plan.route = route_of(roadmap, q.path);
  plan.energy = roadmap.path_energy(q.path);
  const DeformationEstimate est(s);
  for (std::size_t i = 0; i + 1 < q.path.size(); ++i) {
    const Vec3 a = roadmap.milestone(q.path[i]);
    const Vec3 b = roadmap.milestone(q.path[i + 1]);
    plan.length += norm(b - a);
    const int steps = static_cast<int>(norm(b - a) / 0.005) + 1;
    for (int k = 0; k <= steps; ++k) {
      // Half the planner's resolution (0.02 m) may be clipped at a corner: allow that much.
      const Vec3 p = a + (static_cast<double>(k) / steps) * (b - a);
      if (!est.is_clear(p, s.planner.clearance - 0.011)) plan.enters_blob = true;
    }
  }
  return plan;
}

struct Tally {
  int through = 0;
  int over = 0;
  int entered = 0;
  double energy_through = 0.0;  // J, the mean over the paths through the blob
  double length = 0.0;          // m, the mean over the paths found
  double energy = 0.0;          // J, the mean over the paths found
};

// Seeds 1..10; prints the counts and means (the docs' table).
Tally tally(const Scene& scene) {
  Tally t;
  int found = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Plan p = plan_once(scene, seed);
    if (p.route == Route::kThroughBlob) {
      ++t.through;
      t.energy_through += p.energy;
    }
    if (p.route == Route::kOverWall) ++t.over;
    if (p.enters_blob) ++t.entered;
    if (p.route != Route::kNone) {
      ++found;
      t.length += p.length;
      t.energy += p.energy;
    }
  }
  if (t.through > 0) t.energy_through /= t.through;
  if (found > 0) {
    t.length /= found;
    t.energy /= found;
  }
  std::printf(
      "%s, soft_cost %g %s: through %d, over %d, entered %d; mean length %.2f m, "
      "energy %.4g J\n",
      std::string(builtin_planner(scene.planner.kind).name).c_str(), scene.planner.soft_cost,
      scene.planner.soft_obstacles == SoftObstaclePolicy::kAvoid ? "avoid" : "cost", t.through,
      t.over, t.entered, t.length, t.energy);
  return t;
}

// soft_cost 0: the blob is free space, the short way through it wins (10 seeds: at least 9).
TEST(DeformationRouteTest, FreeSoftObstacleTakesTheShortRoute) {
  const Tally t = tally(route_scene(0.0, SoftObstaclePolicy::kCost, PlannerKind::kPrm));
  EXPECT_GE(t.through, 9);
  EXPECT_GT(t.energy_through, 0.0);  // reported, though not weighed
}

// soft_cost 10 m/J against about a joule through the blob: the long way round (at least 9 of 10).
TEST(DeformationRouteTest, CostlySoftObstacleTakesTheLongRoute) {
  for (const PlannerKind kind : {PlannerKind::kPrm, PlannerKind::kLazyPrm, PlannerKind::kPrmStar}) {
    const Tally t = tally(route_scene(10.0, SoftObstaclePolicy::kCost, kind));
    EXPECT_GE(t.over, 9) << static_cast<int>(kind);
  }
}

// A trade, not a ban: the detour adds about 2.5 m and the way through costs about 1.3 J, so the
// route turns near 2 m/J. At the default 1 m/J the short way still wins, but across the blob's
// shallower side (less energy than the unweighed path); at 5 m/J the long way.
TEST(DeformationRouteTest, TheRouteTurnsAtTheCrossoverCost) {
  const Tally free = tally(route_scene(0.0, SoftObstaclePolicy::kCost, PlannerKind::kPrm));
  const Tally cheap = tally(route_scene(1.0, SoftObstaclePolicy::kCost, PlannerKind::kPrm));
  EXPECT_GE(cheap.through, 9);
  EXPECT_LT(cheap.energy_through, free.energy_through);
  const Tally dear = tally(route_scene(5.0, SoftObstaclePolicy::kCost, PlannerKind::kPrm));
  EXPECT_GE(dear.over, 9);
}

// avoid: the blob is an obstacle with the clearance kept; no path enters it (all 10 seeds).
TEST(DeformationRouteTest, AvoidNeverEntersTheSoftObstacle) {
  const Tally t = tally(route_scene(0.0, SoftObstaclePolicy::kAvoid, PlannerKind::kPrm));
  EXPECT_EQ(t.entered, 0);
  EXPECT_EQ(t.through, 0);
  EXPECT_GE(t.over, 9);
}

// cost leaves the validity alone: the same roadmap, milestone for milestone and edge for edge,
// as the scene without its soft obstacles.
TEST(DeformationRouteTest, CostPolicyKeepsTheRoadmapOfTheRigidScene) {
  const Scene soft = route_scene(1.0, SoftObstaclePolicy::kCost, PlannerKind::kPrm);
  Scene rigid = soft;
  rigid.soft_obstacles.clear();
  const ObstacleField field(soft.obstacles);
  Roadmap a = make_scene_roadmap(soft, field);
  Roadmap b = make_scene_roadmap(rigid, field);
  a.grow(300);
  b.grow(300);
  test::expect_same_graph(a.graph(), b.graph());
}

// Every way an edge gets into the graph carries the weight: a roadmap imported from another's
// graph (the cache's path) answers with the same least-cost path, and an edge taken out and put
// back weighs what it did.
TEST(DeformationRouteTest, ImportedAndRestoredEdgesKeepTheirWeights) {
  const Scene scene = route_scene(10.0, SoftObstaclePolicy::kCost, PlannerKind::kPrm);
  const ObstacleField field(scene.obstacles);
  Roadmap grown = make_scene_roadmap(scene, field);
  grown.grow(scene.planner.initial_milestones);
  Roadmap imported = make_scene_roadmap(scene, field);
  ASSERT_TRUE(imported.import_graph(grown.graph()).ok());
  const MilestoneId s1 = grown.attach({-2.0, 0.0, 0.0}).value();
  const MilestoneId g1 = grown.attach({2.0, 0.0, 0.0}).value();
  const MilestoneId s2 = imported.attach({-2.0, 0.0, 0.0}).value();
  const MilestoneId g2 = imported.attach({2.0, 0.0, 0.0}).value();
  const std::vector<MilestoneId> p1 = grown.shortest_path(s1, g1);
  ASSERT_FALSE(p1.empty());
  EXPECT_EQ(p1, imported.shortest_path(s2, g2));
  EXPECT_EQ(route_of(grown, p1), Route::kOverWall);
  // The straight start–goal edge through the blob: added, it is still not the cheapest.
  ASSERT_TRUE(grown.connect(s1, g1));
  EXPECT_EQ(grown.shortest_path(s1, g1), p1);
  ASSERT_TRUE(grown.remove_edge(p1[0], p1[1]));
  ASSERT_TRUE(grown.restore_edge(p1[0], p1[1]));
  EXPECT_EQ(grown.shortest_path(s1, g1), p1);
}

// The shortcut never trades the detour for a straight line through the blob.
TEST(DeformationRouteTest, ShortcutKeepsTheCheapRoute) {
  Scene scene = route_scene(10.0, SoftObstaclePolicy::kCost, PlannerKind::kPrm);
  scene.planner.shortcut = true;
  const Tally t = tally(scene);
  EXPECT_GE(t.over, 9);
}

// The cache key names the soft obstacles, their policy and cost; a scene without them keeps the
// key it always had.
TEST(DeformationRouteTest, CacheKeyNamesWhatTheWeightsDependOn) {
  const Scene scene = route_scene(1.0, SoftObstaclePolicy::kCost, PlannerKind::kPrm);
  const ObstacleField field(scene.obstacles);
  Scene rigid = scene;
  rigid.soft_obstacles.clear();
  const std::string base = roadmap_cache_key(rigid, field);
  EXPECT_EQ(base.find("soft_obstacles"), std::string::npos);
  const std::string key = roadmap_cache_key(scene, field);
  EXPECT_EQ(key.substr(0, base.size()), base);
  Scene cheaper = scene;
  cheaper.planner.soft_cost = 0.5;
  Scene avoid = scene;
  avoid.planner.soft_obstacles = SoftObstaclePolicy::kAvoid;
  Scene stiffer = scene;
  stiffer.soft_obstacles[0].body.stiffness = 2000.0;
  Scene moved = scene;
  moved.soft_obstacles[0].body.position = {0.0, 0.1, 0.0};
  for (const Scene* other : {&cheaper, &avoid, &stiffer, &moved})
    EXPECT_NE(roadmap_cache_key(*other, field), key);
}

}  // namespace
}  // namespace softplan
