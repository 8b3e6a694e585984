// The honest crossings of soft surfaces (sim/soft_penetration.hpp) on hand-made geometry: a node
// through a moving triangle, one sliding along it, one resting on it, one riding with it; a
// closed obstacle entered and one left; and the soft obstacle's own reading (material_monitor).

#include "sim/soft_penetration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/material_monitor.hpp"
#include "sim/soft_body_model.hpp"

namespace softplan {
namespace {

constexpr double kSlack = 1e-3;  // m

// A triangle in the plane z = h, its normal +z (CCW seen from above), spanning x, y in [-1, 1].
void flat_triangle(double h, Vec3 (&t)[3]) {
  t[0] = {-1.0, -1.0, h};
  t[1] = {1.0, -1.0, h};
  t[2] = {0.0, 1.0, h};
}

TEST(SoftPenetrationTest, ANodeThroughAStillTriangleCrossesIt) {
  Vec3 t[3];
  flat_triangle(0.0, t);
  double depth = 0.0;
  EXPECT_TRUE(node_crossed_triangle({0, 0, 0.1}, {0, 0, -0.05}, t, t, true, kSlack, depth));
  EXPECT_DOUBLE_EQ(depth, 0.05);
  // From below, a sheet counts too; a closed surface's triangle only inward (from +z).
  EXPECT_TRUE(node_crossed_triangle({0, 0, -0.1}, {0, 0, 0.05}, t, t, true, kSlack, depth));
  EXPECT_FALSE(node_crossed_triangle({0, 0, -0.1}, {0, 0, 0.05}, t, t, false, kSlack, depth));
  // Beside the triangle: no crossing.
  EXPECT_FALSE(node_crossed_triangle({3, 0, 0.1}, {3, 0, -0.1}, t, t, true, kSlack, depth));
}

TEST(SoftPenetrationTest, ANodeCrossesATriangleThatMovesThroughIt) {
  // The node stands still at z = 0; the triangle sweeps from z = +0.1 to z = −0.1 past it: the
  // node went from below the triangle to above it, a crossing in the triangle's frame.
  Vec3 t0[3];
  Vec3 t1[3];
  flat_triangle(0.1, t0);
  flat_triangle(-0.1, t1);
  double depth = 0.0;
  EXPECT_TRUE(node_crossed_triangle({0, 0, 0}, {0, 0, 0}, t0, t1, true, kSlack, depth));
  EXPECT_NEAR(depth, 0.1, 1e-15);
  // The same sweep beside the node misses it.
  EXPECT_FALSE(node_crossed_triangle({2, 2, 0}, {2, 2, 0}, t0, t1, true, kSlack, depth));
}

TEST(SoftPenetrationTest, ANodeRidingWithAMovingTriangleCrossesNothing) {
  // Both move 0.5 m down in the step, the node 1 cm above the triangle throughout.
  Vec3 t0[3];
  Vec3 t1[3];
  flat_triangle(0.0, t0);
  flat_triangle(-0.5, t1);
  double depth = 0.0;
  EXPECT_FALSE(node_crossed_triangle({0, 0, 0.01}, {0, 0, -0.49}, t0, t1, true, kSlack, depth));
  EXPECT_EQ(depth, 0.0);
}

TEST(SoftPenetrationTest, ANodeSlidingAlongOrRestingOnATriangleCrossesNothing) {
  Vec3 t[3];
  flat_triangle(0.0, t);
  double depth = 0.0;
  // Sliding in the plane, and within the slack below it.
  EXPECT_FALSE(node_crossed_triangle({-0.5, 0, 0}, {0.5, 0, 0}, t, t, true, kSlack, depth));
  EXPECT_FALSE(
      node_crossed_triangle({-0.5, 0, 1e-5}, {0.5, 0, -0.5 * kSlack}, t, t, true, kSlack, depth));
  EXPECT_DOUBLE_EQ(depth, 0.5 * kSlack);  // a shallow crossing is a penetration, not a tunnel
  // A sheet's node that starts in its plane has no side to leave.
  EXPECT_FALSE(node_crossed_triangle({0, 0, 0}, {0, 0, -0.1}, t, t, true, kSlack, depth));
  // A closed surface's node there is outside: going in is entering.
  EXPECT_TRUE(node_crossed_triangle({0, 0, 0}, {0, 0, -0.1}, t, t, false, kSlack, depth));
  // Resting on it, and resting just under it (a penalty contact's sag): no side changes.
  EXPECT_FALSE(node_crossed_triangle({0, 0, 1e-4}, {0, 0, 1e-4}, t, t, true, kSlack, depth));
  EXPECT_FALSE(node_crossed_triangle({0, 0, -1e-4}, {0, 0, -1e-4}, t, t, true, kSlack, depth));
  EXPECT_EQ(depth, 0.0);
}

TEST(SoftPenetrationTest, ADegenerateTriangleHasNoSides) {
  const Vec3 t[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  double depth = 0.0;
  EXPECT_FALSE(node_crossed_triangle({0.5, 1, 0}, {0.5, -1, 0}, t, t, true, kSlack, depth));
}

// A sheet's step against a few robot nodes: only the one that passes through counts, and the
// tunnelled list merges with what the rigid monitor found, ascending and distinct.
TEST(SoftPenetrationTest, ASheetStepCountsTheNodesThatPassedThrough) {
  const TriMesh sheet = make_sheet(1.0, 1.0, 4);  // in z = 0, x, y in [−0.5, 0.5]
  const std::vector<Vec3> before = {{0, 0, 0.05}, {0.2, 0.1, 0.05}, {2, 0, 0.05}, {0, 0.3, 0.0}};
  const std::vector<Vec3> after = {{0, 0, -0.05}, {0.2, 0.1, 0.04}, {2, 0, -0.05}, {0.1, 0.3, 0}};
  const SoftSurfaceStep surface{sheet.faces, sheet.vertices, sheet.vertices, false};
  PenetrationReading out;
  out.tunnelled = {1, 7};  // as if the rigid monitor had found these
  SoftPenetrationScratch scratch;
  measure_soft_penetration(surface, before, after, kSlack, out, scratch, false);
  EXPECT_EQ(out.tunnelled, (std::vector<std::int32_t>{0, 1, 7}));
  EXPECT_DOUBLE_EQ(out.max_penetration, 0.05);
  EXPECT_EQ(out.deepest_node, 0);
}

// A closed ball of radius 0.5: a node that enters deeper than the slack tunnelled (whether it
// stops inside or comes out the far side in the same step); one that leaves does not count.
TEST(SoftPenetrationTest, AClosedObstacleCountsInwardCrossingsOnly) {
  const TriMesh ball = make_icosphere(2, 0.5);
  ASSERT_TRUE(is_closed_surface(ball.faces));
  const SoftSurfaceStep surface{ball.faces, ball.vertices, ball.vertices, true};
  const std::vector<Vec3> before = {{0.8, 0.01, 0.02}, {0.8, 0.01, 0.02}, {0.1, 0.01, 0.02}};
  const std::vector<Vec3> after = {{0.3, 0.01, 0.02}, {-0.9, 0.01, 0.02}, {0.9, 0.01, 0.02}};
  PenetrationReading out;
  SoftPenetrationScratch scratch;
  measure_soft_penetration(surface, before, after, kSlack, out, scratch, false);
  EXPECT_EQ(out.tunnelled, (std::vector<std::int32_t>{0, 1}));
  EXPECT_GT(out.max_penetration, 1.0);  // node 1: ~1.4 m past the entry face's plane
}

// A node that sinks through a sheet 0.1 mm a step (less than the 1 mm slack in any one step) is
// remembered from the step it crossed and counted once, in the step it is 1 mm through; one
// that dips 0.5 mm and comes back is never counted; a restore (continues = false) forgets.
TEST(SoftPenetrationTest, ASlowSinkThroughASheetIsCountedOnce) {
  const TriMesh sheet = make_sheet(1.0, 1.0, 2);
  const SoftSurfaceStep surface{sheet.faces, sheet.vertices, sheet.vertices, false};
  SoftPenetrationScratch scratch;
  int counted_at = -1;
  int counts = 0;
  // Node 1's height after step k: from +0.2 mm down 0.1 mm a step to −0.5 mm, back to +0.2 mm.
  const auto dip = [](int k) {
    return k < 7 ? 2e-4 - 1e-4 * (k + 1) : std::min(2e-4, -5e-4 + 1e-4 * (k - 6));
  };
  for (int k = 0; k < 30; ++k) {
    const std::vector<Vec3> before = {{0.1, 0.1, 0.00105 - 1e-4 * k},
                                      {0.2, 0.2, k == 0 ? 2e-4 : dip(k - 1)}};
    const std::vector<Vec3> after = {{0.1, 0.1, 0.00105 - 1e-4 * (k + 1)}, {0.2, 0.2, dip(k)}};
    PenetrationReading out;
    measure_soft_penetration(surface, before, after, kSlack, out, scratch, k > 0);
    for (const std::int32_t node : out.tunnelled) {
      EXPECT_EQ(node, 0);
      counted_at = k;
      ++counts;
    }
  }
  EXPECT_EQ(counts, 1);
  EXPECT_EQ(counted_at, 20);  // z = 1.05 mm − 2.1 mm = −1.05 mm: more than 1 mm through
  // From a restored state the entry is forgotten: a node found deep behind the sheet is not a
  // crossing of this step.
  PenetrationReading out;
  const std::vector<Vec3> deep = {{0.1, 0.1, -0.01}, {0.2, 0.2, 0.0}};
  measure_soft_penetration(surface, deep, deep, kSlack, out, scratch, false);
  EXPECT_TRUE(out.tunnelled.empty());
  EXPECT_EQ(out.max_penetration, 0.0);
}

TEST(SoftPenetrationTest, AnOpenSheetIsNotAClosedSurface) {
  EXPECT_FALSE(is_closed_surface(make_sheet(1.0, 1.0, 3).faces));
  EXPECT_TRUE(is_closed_surface(make_icosphere(1, 1.0).faces));
}

// The soft obstacle's reading: strain, displacement and energy against hand computations.
TEST(SoftObstacleReadingTest, StretchedSheetReadsItsStrainDisplacementAndEnergy) {
  BodySettings settings;
  settings.mass = 1.0;
  settings.stiffness = 100.0;
  settings.gas_amount = 0.0;
  const SoftBodyModel model = build_soft_body_model(make_sheet(1.0, 1.0, 2), settings);
  std::vector<Vec3> x = model.rest_positions;
  const SoftObstacleReading rest = measure_soft_obstacle(model, x);
  EXPECT_DOUBLE_EQ(rest.max_spring_strain, 0.0);
  EXPECT_DOUBLE_EQ(rest.volume_ratio, 1.0);  // a sheet encloses nothing
  EXPECT_DOUBLE_EQ(rest.max_displacement, 0.0);
  EXPECT_DOUBLE_EQ(rest.elastic_energy, 0.0);
  // Stretch every x coordinate by 10 %: each spring's stretch is known, so is the energy.
  for (Vec3& p : x) p.x *= 1.1;
  double energy = 0.0;
  double strain = -1.0;
  for (const Spring& s : model.springs) {
    const double length = norm(x[s.i] - x[s.j]);
    energy += 0.5 * s.stiffness * (length - s.rest_length) * (length - s.rest_length);
    strain = std::max(strain, (length - s.rest_length) / s.rest_length);
  }
  for (const Spring& s : model.bending_springs) {
    const double length = norm(x[s.i] - x[s.j]);
    energy += 0.5 * s.stiffness * (length - s.rest_length) * (length - s.rest_length);
  }
  const SoftObstacleReading read = measure_soft_obstacle(model, x);
  EXPECT_NEAR(read.max_spring_strain, 0.1, 1e-12);  // a spring along x
  EXPECT_NEAR(read.max_spring_strain, strain, 1e-15);
  EXPECT_NEAR(read.max_displacement, 0.05, 1e-12);  // the edge at x = ±0.5
  EXPECT_NEAR(read.elastic_energy, energy, 1e-12);
  EXPECT_GT(read.elastic_energy, 0.0);
}

TEST(SoftObstacleReadingTest, ACompressedGasHoldsItsIsothermalWork) {
  BodySettings settings;
  settings.mass = 1.0;
  settings.stiffness = 0.0;
  settings.gas_amount = 5.0;
  const SoftBodyModel model = build_soft_body_model(make_icosphere(2, 0.5), settings);
  std::vector<Vec3> x = model.rest_positions;
  for (Vec3& p : x) p = p * 0.9;  // about the origin, the mesh's centre: V = 0.729 V0
  const SoftObstacleReading read = measure_soft_obstacle(model, x);
  EXPECT_NEAR(read.volume_ratio, 0.729, 1e-9);
  EXPECT_NEAR(read.elastic_energy, 5.0 * std::log(1.0 / 0.729), 1e-6);
}

TEST(SoftObstacleReadingTest, UnsetLimitsCannotBeBroken) {
  SoftObstacleReading read;
  read.max_spring_strain = 5.0;
  read.volume_ratio = 0.01;
  EXPECT_EQ(check_soft_obstacle(read, {}), MaterialViolation::kNone);
  SoftObstacleLimits strain;
  strain.max_spring_strain = 4.0;
  EXPECT_EQ(check_soft_obstacle(read, strain), MaterialViolation::kSoftObstacleStrain);
  SoftObstacleLimits volume;
  volume.min_volume_ratio = 0.5;
  EXPECT_EQ(check_soft_obstacle(read, volume), MaterialViolation::kSoftObstacleVolume);
  read.max_spring_strain = 1.0;
  read.volume_ratio = 0.9;
  SoftObstacleLimits both = strain;
  both.min_volume_ratio = 0.5;
  EXPECT_EQ(check_soft_obstacle(read, both), MaterialViolation::kNone);
}

}  // namespace
}  // namespace softplan
