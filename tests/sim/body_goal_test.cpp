// The goal test (body_goal.hpp) and the whole-body force patterns (body_forces.hpp) against
// hand-computed values and the conservation laws they promise.

#include "sim/body_goal.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "geometry/generators.hpp"
#include "sim/body_forces.hpp"
#include "sim/material_monitor.hpp"

namespace softplan {
namespace {

SoftBodyModel ellipsoid_model() {
  BodySettings body;
  body.mass = 2.0;
  return build_soft_body_model(make_ellipsoid(2, {0.4, 0.2, 0.2}), body);
}

std::vector<Vec3> moved(const SoftBodyModel& model, const Mat3& rotation, const Vec3& offset) {
  std::vector<Vec3> out;
  for (const Vec3& p : model.rest_positions) out.push_back(rotation * p + offset);
  return out;
}

TEST(BodyGoalTest, DistanceOutsideABoxAndASphere) {
  GoalRegion box;
  box.kind = GoalRegionKind::kBox;
  box.center = {1, 0, 0};
  box.half_extents = {0.5, 0.25, 0.25};
  EXPECT_EQ(distance_outside(box, {1.2, 0.1, -0.2}), 0.0);
  EXPECT_NEAR(distance_outside(box, {2.0, 0.0, 0.0}), 0.5, 1e-15);
  EXPECT_NEAR(distance_outside(box, {1.8, 0.65, 0.0}), 0.5, 1e-15);  // (0.3, 0.4) outside
  GoalRegion ball;
  ball.kind = GoalRegionKind::kSphere;
  ball.radius = 0.5;
  EXPECT_EQ(distance_outside(ball, {0.3, 0.3, 0.0}), 0.0);
  EXPECT_NEAR(distance_outside(ball, {0.0, 0.0, -2.0}), 1.5, 1e-15);
}

// The whole body must be inside: the centroid inside is not enough.
TEST(BodyGoalTest, RegionNeedsEveryNodeInside) {
  const SoftBodyModel model = ellipsoid_model();
  GoalSpec goal;
  goal.region.kind = GoalRegionKind::kBox;
  goal.region.center = {0, 0, 0};
  goal.region.half_extents = {0.3, 0.3, 0.3};  // the body is 0.4 long along x
  const std::vector<Vec3> x = moved(model, Mat3::identity(), {});
  GoalReading r = measure_goal(goal, model, x, mass_centroid(model, x));
  EXPECT_FALSE(r.reached());
  EXPECT_NEAR(r.distance, 0.1, 1e-12);
  // Turned 90° about z, the long axis lies along y: still 0.1 out.
  const std::vector<Vec3> turned = moved(model, rotation_from_euler_deg({0, 0, 90}), {});
  EXPECT_NEAR(measure_goal(goal, model, turned, mass_centroid(model, turned)).distance, 0.1, 1e-9);
  goal.region.half_extents = {0.41, 0.21, 0.21};
  r = measure_goal(goal, model, x, mass_centroid(model, x));
  EXPECT_TRUE(r.reached());
  EXPECT_EQ(r.distance, 0.0);
}

TEST(BodyGoalTest, OrientationErrorIsTheBestFitRotationsAngle) {
  const SoftBodyModel model = ellipsoid_model();
  GoalSpec goal;
  goal.goal = {1, 0, 0};
  goal.tolerance = 0.05;
  goal.orientation.enabled = true;
  goal.orientation.body_axis = {1, 0, 0};
  goal.orientation.direction = {0, 1, 0};
  goal.orientation.tolerance_deg = 10.0;
  for (const double angle : {0.0, 30.0, 85.0, 90.0, 120.0}) {
    const std::vector<Vec3> x = moved(model, rotation_from_euler_deg({0, 0, angle}), {1, 0, 0});
    const GoalReading r = measure_goal(goal, model, x, mass_centroid(model, x));
    const double expected = std::min(std::abs(90.0 - angle), 180.0 - std::abs(90.0 - angle));
    // acos near 1 turns a 1e-16 rounding into ~1e-6 degrees.
    EXPECT_NEAR(r.orientation_error_deg, expected, 1e-5) << angle;
    EXPECT_TRUE(r.position_reached);
    EXPECT_EQ(r.reached(), std::abs(90.0 - angle) <= 10.0) << angle;
  }
  // Not symmetric: the axis pointing the other way is 180° off.
  goal.orientation.symmetric = false;
  const std::vector<Vec3> x = moved(model, rotation_from_euler_deg({0, 0, -90}), {1, 0, 0});
  EXPECT_NEAR(measure_goal(goal, model, x, mass_centroid(model, x)).orientation_error_deg, 180.0,
              1e-5);
}

TEST(BodyGoalTest, GoalSpecCarriesTheTask) {
  TaskSettings task;
  task.goal = {1, 2, 3};
  task.goal_tolerance = 0.3;
  task.goal_test = GoalTest::kAnyNode;
  task.goal_region.kind = GoalRegionKind::kSphere;
  task.goal_orientation.enabled = true;
  const GoalSpec spec = goal_spec(task);
  EXPECT_EQ(spec.goal, task.goal);
  EXPECT_EQ(spec.tolerance, 0.3);
  EXPECT_EQ(spec.test, GoalTest::kAnyNode);
  EXPECT_EQ(spec.region.kind, GoalRegionKind::kSphere);
  EXPECT_TRUE(spec.orientation.enabled);
}

Vec3 sum(const std::vector<Vec3>& f) {
  Vec3 s;
  for (const Vec3& v : f) s += v;
  return s;
}

Vec3 moment(const std::vector<Vec3>& x, const Vec3& c, const std::vector<Vec3>& f) {
  Vec3 s;
  for (std::size_t i = 0; i < x.size(); ++i) s += cross(x[i] - c, f[i]);
  return s;
}

// add_torque: no net force, and the torque asked for on a sphere (an isotropic cloud; the
// icosphere's nodes are near enough isotropic for 2%).
TEST(BodyForcesTest, TorqueIsPureAndMatchesOnASphere) {
  BodySettings body;
  body.mass = 1.5;
  const SoftBodyModel model = build_soft_body_model(make_icosphere(3, 0.3), body);
  const std::vector<Vec3>& x = model.rest_positions;
  const Vec3 c = mass_centroid(model, x);
  std::vector<Vec3> f(x.size());
  const Vec3 torque{0.2, -0.5, 0.1};
  add_torque(model, x, c, torque, f);
  EXPECT_LT(norm(sum(f)), 1e-12);
  EXPECT_LT(norm(moment(x, c, f) - torque), 0.02 * norm(torque));
}

// add_squeeze: no net force, no torque, the total inward force asked for, nothing along the axis.
TEST(BodyForcesTest, SqueezeIsInwardAcrossTheAxisOnly) {
  const SoftBodyModel model = ellipsoid_model();
  const std::vector<Vec3>& x = model.rest_positions;
  const Vec3 c = mass_centroid(model, x);
  std::vector<Vec3> f(x.size());
  const Vec3 axis{1, 0, 0};
  add_squeeze(model, x, c, axis, 3.0, f);
  EXPECT_LT(norm(sum(f)), 1e-12);
  EXPECT_LT(norm(moment(x, c, f)), 1e-12);
  double inward = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(dot(f[i], axis), 0.0);
    inward += norm(f[i]);
    EXPECT_LE(dot(f[i], x[i] - c), 1e-15);
  }
  EXPECT_NEAR(inward, 3.0, 1e-12);
}

TEST(BodyForcesTest, UniformForceAndAngularVelocity) {
  const SoftBodyModel model = ellipsoid_model();
  std::vector<Vec3> f(model.node_count());
  add_uniform_force(model, {0, 4, 0}, f);
  EXPECT_LT(norm(sum(f) - Vec3{0, 4, 0}), 1e-12);
  // A rigid spin ω × r about the centroid reads back as ω to the isotropy of the cloud.
  BodySettings body;
  const SoftBodyModel ball = build_soft_body_model(make_icosphere(3, 0.5), body);
  const Vec3 c = mass_centroid(ball, ball.rest_positions);
  const Vec3 omega{0, 0, 2.0};
  std::vector<Vec3> v;
  for (const Vec3& p : ball.rest_positions) v.push_back(cross(omega, p - c));
  EXPECT_LT(norm(angular_velocity(ball, ball.rest_positions, v, c) - omega), 0.02 * 2.0);
}

}  // namespace
}  // namespace softplan
