// follow_segment in a soft world, on the spring-cloud test double: a soft obstacle that breaks
// its limits ends the segment (kViolated, the obstacle's index); one without limits never does;
// a body through a soft sheet tunnelled, material checks on or off; a rigid world is untouched.

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "follow/follower.hpp"
#include "follow/spring_cloud_simulator.hpp"
#include "geometry/generators.hpp"

namespace softplan {
namespace {

constexpr double kDt = 1e-3;  // s

SoftBodyModel ball() {
  BodySettings body;
  body.mass = 0.5;
  body.stiffness = 500.0;
  body.damping = 0.5;
  return build_soft_body_model(make_icosphere(1, 0.1), body);
}

// A soft blob of radius 0.15 m at (1, 0, 0) (nothing pinned).
SoftBodyModel blob() {
  BodySettings body;
  body.mass = 0.2;
  body.stiffness = 200.0;
  body.damping = 0.2;
  SoftBodyModel model = build_soft_body_model(make_icosphere(1, 0.15), body);
  for (Vec3& p : model.rest_positions) p += Vec3{1.0, 0.0, 0.0};
  return model;
}

// A 0.6 m square sheet across the x axis at x = 1 (its plane x = 1).
SoftBodyModel curtain() {
  BodySettings body;
  body.mass = 0.1;
  body.stiffness = 100.0;
  body.gas_amount = 0.0;
  SoftBodyModel model = build_soft_body_model(make_sheet(0.6, 0.6, 4), body);
  for (Vec3& p : model.rest_positions) p = Vec3{1.0, p.y, p.x};  // local x-y -> world z-y at x = 1
  return model;
}

FollowLimits loose_limits(const std::vector<SoftObstacle>& obstacles) {
  FollowLimits limits;
  limits.material = {10.0, 0.0};
  limits.max_time = 10.0;
  limits.soft_obstacles = obstacles;
  limits.penetration_margin = 1e-3;
  return limits;
}

SegmentResult straight_through(testing::SpringCloudSimulator& sim, const FollowLimits& limits) {
  FollowerSettings settings;
  settings.kind = FollowerKind::kHybrid;
  std::unique_ptr<Follower> follower = make_follower(settings);
  GoalSpec goal;
  goal.goal = {2.0, 0.0, 0.0};
  goal.tolerance = 0.1;
  return follow_segment(sim, *follower, {{0, 0, 0}, {2, 0, 0}, true}, goal, limits, kDt);
}

std::vector<SoftObstacle> named(const char* name) {
  SoftObstacle o;
  o.name = name;
  return {o};
}

TEST(SoftWorldFollowTest, AnObstacleBeyondItsStrainLimitEndsTheSegment) {
  testing::SpringCloudSimulator sim(ball());
  sim.drag = 2.0;
  sim.push_radius = 0.2;
  sim.add_soft_obstacle(blob());
  std::vector<SoftObstacle> obstacles = named("blob");
  obstacles[0].limits.max_spring_strain = 0.05;
  const SegmentResult r = straight_through(sim, loose_limits(obstacles));
  EXPECT_EQ(r.outcome, SegmentOutcome::kViolated);
  EXPECT_EQ(r.violation, MaterialViolation::kSoftObstacleStrain);
  EXPECT_EQ(r.reading.broken_obstacle, 0);
  ASSERT_EQ(r.reading.soft_obstacles.size(), 1U);
  EXPECT_GT(r.reading.soft_obstacles[0].max_spring_strain, 0.05);
  EXPECT_LT(r.centroid.x, 1.0);  // it broke on the way in
}

TEST(SoftWorldFollowTest, AVolumeLimitIsJudgedToo) {
  testing::SpringCloudSimulator sim(ball());
  sim.drag = 2.0;
  sim.push_radius = 0.2;
  sim.add_soft_obstacle(blob());
  std::vector<SoftObstacle> obstacles = named("blob");
  obstacles[0].limits.min_volume_ratio = 0.999;
  const SegmentResult r = straight_through(sim, loose_limits(obstacles));
  EXPECT_EQ(r.outcome, SegmentOutcome::kViolated);
  EXPECT_EQ(r.violation, MaterialViolation::kSoftObstacleVolume);
  EXPECT_LT(r.reading.soft_obstacles[0].volume_ratio, 0.999);
}

TEST(SoftWorldFollowTest, AnObstacleWithoutLimitsNeverEndsTheSegment) {
  testing::SpringCloudSimulator sim(ball());
  sim.drag = 2.0;
  sim.push_radius = 0.2;
  sim.add_soft_obstacle(blob());
  const SegmentResult r = straight_through(sim, loose_limits(named("blob")));
  EXPECT_EQ(r.outcome, SegmentOutcome::kGoalReached);
  EXPECT_EQ(r.violation, MaterialViolation::kNone);
  EXPECT_EQ(r.reading.broken_obstacle, -1);
}

// The double has no contact with the sheet (push radius 0): the body passes through it, which
// the monitor must see whatever the material checks say.
TEST(SoftWorldFollowTest, ABodyThroughASoftSheetTunnelled) {
  for (const bool checks : {true, false}) {
    testing::SpringCloudSimulator sim(ball());
    sim.drag = 2.0;
    sim.add_soft_obstacle(curtain());
    const std::vector<SoftObstacle> obstacles = named("curtain");  // FollowLimits keeps a span
    FollowLimits limits = loose_limits(obstacles);
    limits.check_material = checks;
    const SegmentResult r = straight_through(sim, limits);
    EXPECT_EQ(r.outcome, SegmentOutcome::kViolated) << checks;
    EXPECT_EQ(r.violation, MaterialViolation::kTunnelled) << checks;
    EXPECT_FALSE(r.reading.penetration.tunnelled.empty());
    EXPECT_GT(r.reading.penetration.max_penetration, 1e-3);
    EXPECT_NEAR(r.centroid.x, 1.0, 0.12);  // at the step its front nodes went through
  }
}

TEST(SoftWorldFollowTest, ARigidWorldReadsNoSoftObstacles) {
  testing::SpringCloudSimulator sim(ball());
  sim.drag = 2.0;
  const SegmentResult r = straight_through(sim, loose_limits({}));
  EXPECT_EQ(r.outcome, SegmentOutcome::kGoalReached);
  EXPECT_TRUE(r.reading.soft_obstacles.empty());
}

// The snapshot covers the obstacles: a restore rewinds the world with the body.
TEST(SoftWorldFollowTest, ARestoreRewindsTheObstacles) {
  testing::SpringCloudSimulator sim(ball());
  sim.drag = 2.0;
  sim.push_radius = 0.2;
  sim.add_soft_obstacle(blob());
  const SimSnapshot start = sim.snapshot();
  const std::span<const Vec3> x = sim.soft_obstacle_positions(0);
  const std::vector<Vec3> rest(x.begin(), x.end());
  ASSERT_FALSE(rest.empty());
  (void)straight_through(sim, loose_limits(named("blob")));
  const std::vector<Vec3> pushed(x.begin(), x.end());  // the double keeps its arrays in place
  EXPECT_NE(pushed, rest);
  ASSERT_TRUE(sim.restore(start).ok());
  const std::span<const Vec3> back = sim.soft_obstacle_positions(0);
  EXPECT_EQ(std::vector<Vec3>(back.begin(), back.end()), rest);
}

}  // namespace
}  // namespace softplan
