// The material monitor's penetration measure: tunnelling and honest depth from each node's step
// segment, with analytic expectations (material_monitor.hpp gives the definitions).

#include "sim/material_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "geometry/generators.hpp"

namespace softplan {
namespace {

Obstacle box_at(const Vec3& c, const Vec3& h) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.name = "box";
  o.center = c;
  o.half_extents = h;
  return o;
}

Obstacle mesh_of(TriMesh m) {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.name = "mesh";
  o.mesh = std::move(m);
  return o;
}

// An open n×n grid sheet in the plane x = 0 over y, z in [-1, 1]: 2n² triangles, a two-sided
// sheet (no inside).
TriMesh sheet_x0(int n) {
  TriMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.push_back({0.0, -1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::int32_t a = j * (n + 1) + i;
      m.faces.push_back({a, a + 1, a + n + 1});
      m.faces.push_back({a + 1, a + n + 2, a + n + 1});
    }
  return m;
}

// A 2 cm slab across x: faces at x = ±0.01.
const Obstacle kSlab = box_at({0, 0, 0}, {0.01, 0.5, 0.5});

PenetrationReading one(const ObstacleField& field, const Vec3& p0, const Vec3& p1,
                       double margin = 0.0) {
  const std::vector<Vec3> before{p0};
  const std::vector<Vec3> after{p1};
  return measure_penetration(field, before, after, margin);
}

TEST(PenetrationMonitor, ASegmentThroughA2cmBoxTunnelledByItsLengthPastTheEntryFace) {
  const ObstacleField field({kSlab});
  const PenetrationReading r = one(field, {-0.1, 0.1, 0.2}, {0.1, 0.1, 0.2});
  ASSERT_EQ(r.tunnelled.size(), 1u);
  EXPECT_EQ(r.tunnelled[0], 0);
  EXPECT_EQ(r.tunnelled_through, 0);
  EXPECT_EQ(r.deepest_node, 0);
  EXPECT_NEAR(r.max_penetration, 0.11, 1e-12);  // from x = -0.01 to x = 0.1
  // The same backwards, and diagonally: the distance along the segment from the entry point.
  EXPECT_NEAR(one(field, {0.1, 0, 0}, {-0.05, 0, 0}).max_penetration, 0.06, 1e-12);
  const PenetrationReading diagonal = one(field, {-0.03, 0, 0}, {0.03, 0.08, 0});
  ASSERT_EQ(diagonal.tunnelled.size(), 1u);
  EXPECT_NEAR(diagonal.max_penetration, 0.1 * (0.04 / 0.06), 1e-12);  // |(0.06, 0.08)| = 0.1
  // The old measure reads the node as outside: the blindness this monitor fixes.
  const std::vector<Vec3> after{{0.1, 0.1, 0.2}};
  EXPECT_EQ(max_penetration(field, after), 0.0);
}

TEST(PenetrationMonitor, ASegmentEndingInsideIsNotTunnelledAndReadsItsDepth) {
  const ObstacleField field({kSlab});
  const PenetrationReading r = one(field, {-0.1, 0.1, 0.2}, {-0.004, 0.1, 0.2});
  EXPECT_TRUE(r.tunnelled.empty());
  EXPECT_NEAR(r.max_penetration, 0.006, 1e-12);  // to the face at x = -0.01
  EXPECT_EQ(r.deepest_node, 0);
  // Past the middle the nearest face is the far one: the depth as contacts() measures it.
  EXPECT_NEAR(one(field, {-0.1, 0, 0}, {0.006, 0, 0}).max_penetration, 0.004, 1e-12);
  EXPECT_TRUE(one(field, {-0.1, 0, 0}, {0.006, 0, 0}).tunnelled.empty());
  // A node already inside that moves out the far side did not enter in this step.
  EXPECT_TRUE(one(field, {0.005, 0, 0}, {0.05, 0, 0}).tunnelled.empty());
}

TEST(PenetrationMonitor, CrossingATwoSidedSheetFromEitherSideTunnelled) {
  const ObstacleField field({mesh_of(sheet_x0(2))});
  ASSERT_TRUE(field.face_is_two_sided(0));
  const PenetrationReading forward = one(field, {-0.05, 0.1, 0.3}, {0.05, 0.1, 0.3});
  ASSERT_EQ(forward.tunnelled.size(), 1u);
  EXPECT_EQ(forward.tunnelled_through, 0);
  EXPECT_NEAR(forward.max_penetration, 0.05, 1e-12);
  const PenetrationReading back = one(field, {0.02, 0.1, 0.3}, {-0.03, 0.1, 0.3});
  ASSERT_EQ(back.tunnelled.size(), 1u);
  EXPECT_NEAR(back.max_penetration, 0.03, 1e-12);
  // Landing exactly on the sheet is no crossing, and resting beside it no penetration.
  EXPECT_TRUE(one(field, {-0.05, 0.1, 0.3}, {0.0, 0.1, 0.3}).tunnelled.empty());
  EXPECT_EQ(one(field, {0.002, 0.1, 0.3}, {0.002, 0.1, 0.3}, 0.005).max_penetration, 0.0);
  // Beside the sheet, not through it.
  EXPECT_TRUE(one(field, {-0.05, 1.5, 0.3}, {0.05, 1.5, 0.3}).tunnelled.empty());
}

TEST(PenetrationMonitor, ASegmentParallelToAndOutsideAFaceIsNothing) {
  const ObstacleField field({kSlab, mesh_of(sheet_x0(2))});
  for (const double margin : {0.0, 0.005}) {
    const PenetrationReading r = one(field, {-0.011, -0.3, 0}, {-0.011, 0.3, 0.1}, margin);
    EXPECT_TRUE(r.tunnelled.empty());
    EXPECT_EQ(r.max_penetration, 0.0);
    EXPECT_EQ(r.deepest_node, -1);
  }
  // Sliding along the face exactly: not a tunnel either.
  EXPECT_TRUE(one(field, {-0.01, -0.3, 0}, {-0.01, 0.3, 0}).tunnelled.empty());
}

TEST(PenetrationMonitor, ANodeRestingWithinTheMarginIsNothing) {
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.normal = {0, 1, 0};
  const ObstacleField field({floor, kSlab});
  const double margin = 0.005;
  // At rest 2 mm from the slab and from the floor; then jittering by 1 µm within the margin.
  const std::vector<Vec3> rest{{-0.012, 0.1, 0}, {2, 0.002, 0}};
  const std::vector<Vec3> jitter{{-0.011999, 0.1, 0}, {2, 0.001999, 0}};
  for (const auto& after : {rest, jitter}) {
    const PenetrationReading r = measure_penetration(field, rest, after, margin);
    EXPECT_TRUE(r.tunnelled.empty());
    EXPECT_EQ(r.max_penetration, 0.0);
    EXPECT_EQ(r.deepest_node, -1);
  }
}

TEST(PenetrationMonitor, PlanesAreNeverTunnelledAndSpheresAre) {
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.normal = {0, 1, 0};
  Obstacle ball;
  ball.kind = ObstacleKind::kSphere;
  ball.center = {5, 0.5, 0};
  ball.radius = 0.1;
  const ObstacleField field({floor, ball});
  const PenetrationReading below = one(field, {0, 0.5, 0}, {0, -0.3, 0});
  EXPECT_TRUE(below.tunnelled.empty());  // a half-space has no far side
  EXPECT_NEAR(below.max_penetration, 0.3, 1e-12);
  const PenetrationReading through = one(field, {4.8, 0.5, 0}, {5.2, 0.5, 0});
  ASSERT_EQ(through.tunnelled.size(), 1u);
  EXPECT_EQ(through.tunnelled_through, 1);
  EXPECT_NEAR(through.max_penetration, 0.3, 1e-12);  // entered at x = 4.9
}

TEST(PenetrationMonitor, SolidMeshesTunnelledOrDeepInsideAtAnyDepth) {
  const ObstacleField field({mesh_of(make_box({0.05, 0.5, 0.5}))});  // closed: a solid
  ASSERT_FALSE(field.face_is_two_sided(0));
  const PenetrationReading through = one(field, {-0.2, 0.1, 0}, {0.2, 0.1, 0});
  ASSERT_EQ(through.tunnelled.size(), 1u);
  EXPECT_NEAR(through.max_penetration, 0.25, 1e-12);
  // Entered this step and ended 4 cm deep, far beyond contacts()'s reach of 2·margin.
  const PenetrationReading deep = one(field, {-0.2, 0.1, 0}, {-0.01, 0.1, 0}, 0.005);
  EXPECT_TRUE(deep.tunnelled.empty());
  EXPECT_NEAR(deep.max_penetration, 0.04, 1e-12);
  // Within the reach, the depth comes from contacts().
  EXPECT_NEAR(one(field, {-0.048, 0.1, 0}, {-0.048, 0.1, 0}, 0.005).max_penetration, 0.002, 1e-12);
}

TEST(PenetrationMonitor, ManyTrianglesGoThroughTheHierarchyWithTheSameAnswers) {
  // 2·20² = 800 triangles: more than are tested directly per node.
  const ObstacleField fine({mesh_of(sheet_x0(20))});
  const ObstacleField coarse({mesh_of(sheet_x0(1))});
  std::vector<Vec3> before;
  std::vector<Vec3> after;
  for (int i = 0; i < 50; ++i) {
    const double y = -0.9 + 0.037 * i;
    const double z = 0.8 - 0.031 * i;
    before.push_back({-0.02 - 0.001 * i, y, z});
    after.push_back({i % 3 == 0 ? -0.001 : 0.01 + 0.002 * i, y, z});  // every third stops short
  }
  const PenetrationReading a = measure_penetration(fine, before, after, 0.005);
  const PenetrationReading b = measure_penetration(coarse, before, after, 0.005);
  EXPECT_EQ(a.tunnelled.size(), 33u);
  EXPECT_EQ(a.tunnelled, b.tunnelled);
  EXPECT_NEAR(a.max_penetration, b.max_penetration, 1e-12);
  EXPECT_NEAR(a.max_penetration, 0.01 + 0.002 * 49, 1e-12);
  EXPECT_EQ(a.deepest_node, 49);
}

TEST(PenetrationMonitor, ABodyFarFromEveryObstacleReadsNothing) {
  const ObstacleField field({kSlab, mesh_of(sheet_x0(4))});
  const TriMesh ball = make_icosphere(3, 0.5);
  std::vector<Vec3> before = ball.vertices;
  std::vector<Vec3> after = ball.vertices;
  for (Vec3& p : before) p += Vec3{10, 0, 0};
  for (Vec3& p : after) p += Vec3{10.1, 0, 0};
  PenetrationReading r;
  r.tunnelled = {3};  // overwritten
  PenetrationScratch scratch;
  measure_penetration(field, before, after, 0.005, r, scratch);
  EXPECT_TRUE(r.tunnelled.empty());
  EXPECT_EQ(r.max_penetration, 0.0);
  EXPECT_EQ(r.tunnelled_through, -1);
  EXPECT_TRUE(scratch.candidates.triangles.empty());
}

TEST(PenetrationMonitor, TunnellingIsAViolationBeforeStrainAndVolume) {
  MaterialReading reading;
  reading.max_spring_strain = 2.0;
  const MaterialLimits limits{0.5, 0.5};
  EXPECT_EQ(check_material(reading, limits), MaterialViolation::kSpringStrain);
  reading.penetration.tunnelled = {7};
  EXPECT_EQ(check_material(reading, limits), MaterialViolation::kTunnelled);
  reading.max_spring_strain = 0.0;
  EXPECT_EQ(check_material(reading, limits), MaterialViolation::kTunnelled);
}

// A node's path in steps through one scratch (the monitor's memory between steps): the tunnelled
// count of each step.
std::vector<std::size_t> walk(const ObstacleField& field, const std::vector<Vec3>& path,
                              PenetrationScratch& scratch) {
  std::vector<std::size_t> counts;
  PenetrationReading r;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const std::vector<Vec3> before{path[k - 1]};
    const std::vector<Vec3> after{path[k]};
    measure_penetration(field, before, after, 0.0, r, scratch);
    counts.push_back(r.tunnelled.size());
  }
  return counts;
}

// A node that sinks into a 2 cm slab over several steps (a penalty contact)
// and leaves by the far face tunnelled, in the step it left; no single step crosses the slab.
TEST(PenetrationMonitor, ThroughAThinBoxOverSeveralStepsTunnelledWhenItLeaves) {
  const ObstacleField field({kSlab});
  PenetrationScratch scratch;
  const std::vector<Vec3> path{
      {-0.05, 0, 0}, {-0.005, 0, 0}, {0.0, 0, 0}, {0.005, 0, 0}, {0.05, 0, 0}};
  EXPECT_EQ(walk(field, path, scratch), (std::vector<std::size_t>{0, 0, 0, 1}));
  // Leaving it, the node is forgotten: further steps outside count nothing.
  EXPECT_EQ(walk(field, {{0.05, 0, 0}, {0.2, 0, 0}}, scratch), (std::vector<std::size_t>{0}));
}

TEST(PenetrationMonitor, SinkingInAndBackOutTheSameFaceIsNotTunnelling) {
  const ObstacleField field({kSlab});
  PenetrationScratch scratch;
  EXPECT_EQ(walk(field, {{-0.05, 0, 0}, {-0.005, 0, 0}, {-0.002, 0, 0}, {-0.05, 0, 0}}, scratch),
            (std::vector<std::size_t>{0, 0, 0}));
}

TEST(PenetrationMonitor, LeavingByASideFaceIsNotTunnelling) {
  // Entered the slab's -x face near its +y edge, left by the +y face (90° from the entry face).
  const ObstacleField field({kSlab});
  PenetrationScratch scratch;
  EXPECT_EQ(walk(field, {{-0.05, 0.49, 0}, {-0.005, 0.495, 0}, {-0.004, 0.55, 0}}, scratch),
            (std::vector<std::size_t>{0, 0}));
}

TEST(PenetrationMonitor, ASphereLeftByItsFarHalfOverStepsTunnelled) {
  Obstacle ball;
  ball.kind = ObstacleKind::kSphere;
  ball.radius = 0.1;
  const ObstacleField field({ball});
  PenetrationScratch scratch;
  EXPECT_EQ(walk(field, {{-0.2, 0, 0}, {-0.05, 0, 0}, {0.05, 0, 0}, {0.2, 0, 0}}, scratch),
            (std::vector<std::size_t>{0, 0, 1}));
}

TEST(PenetrationMonitor, AClosedMeshLeftByItsFarFaceOverStepsTunnelled) {
  const ObstacleField field({mesh_of(make_box({0.05, 0.5, 0.5}))});
  PenetrationScratch scratch;
  EXPECT_EQ(walk(field, {{-0.2, 0.1, 0}, {-0.03, 0.1, 0}, {0.03, 0.1, 0}, {0.2, 0.1, 0}}, scratch),
            (std::vector<std::size_t>{0, 0, 1}));
}

// A step that does not start where the last one ended (a snapshot restored, a body moved by
// hand) forgets what the node had entered: it cannot be judged by an entry it never made.
TEST(PenetrationMonitor, ARestoreBetweenStepsForgetsTheEntry) {
  const ObstacleField field({kSlab});
  PenetrationScratch scratch;
  EXPECT_EQ(walk(field, {{-0.05, 0, 0}, {-0.005, 0, 0}}, scratch), (std::vector<std::size_t>{0}));
  // Restored to a state inside the slab near its far face, then out of it.
  EXPECT_EQ(walk(field, {{0.008, 0, 0}, {0.05, 0, 0}}, scratch), (std::vector<std::size_t>{0}));
}

// Many nodes at once, the reported case: every node of a ball that sinks through the slab in
// small steps is counted exactly once.
TEST(PenetrationMonitor, EveryNodeOfABallSinkingThroughASlabCountsOnce) {
  const ObstacleField field({kSlab});
  TriMesh ball = make_icosphere(2, 0.1);
  translate_mesh(ball, {-0.2, 0, 0});
  std::vector<Vec3> before = ball.vertices;
  PenetrationScratch scratch;
  PenetrationReading r;
  std::vector<int> counted(before.size(), 0);
  for (int k = 0; k < 100; ++k) {  // 4 mm a step, 0.4 m in all: every node crosses x = ±0.01
    std::vector<Vec3> after = before;
    for (Vec3& p : after) p.x += 0.004;
    measure_penetration(field, before, after, 0.0, r, scratch);
    for (const std::int32_t node : r.tunnelled) ++counted[static_cast<std::size_t>(node)];
    before = after;
  }
  for (std::size_t i = 0; i < counted.size(); ++i) EXPECT_EQ(counted[i], 1) << "node " << i;
}

}  // namespace
}  // namespace softplan
