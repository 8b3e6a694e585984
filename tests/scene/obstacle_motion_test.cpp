// Prescribed obstacle motion (obstacle_motion.hpp) against its closed forms, MovingObstacles'
// queries in the obstacle's frame, and the loader's `motion:` key.

#include "softplan/scene/obstacle_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene/moving_obstacles.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

TEST(ObstacleMotionTest, LinearMovesOnlyBetweenItsTimes) {
  ObstacleMotion m;
  m.kind = MotionKind::kLinear;
  m.velocity = {0.5, 0, 0};
  m.start_time = 1.0;
  m.end_time = 3.0;
  EXPECT_EQ(motion_offset(m, 0.5), Vec3{});
  EXPECT_EQ(motion_velocity(m, 0.5), Vec3{});
  EXPECT_EQ(motion_offset(m, 2.0), (Vec3{0.5, 0, 0}));
  EXPECT_EQ(motion_velocity(m, 2.0), m.velocity);
  EXPECT_EQ(motion_offset(m, 10.0), (Vec3{1.0, 0, 0}));
  EXPECT_EQ(motion_velocity(m, 10.0), Vec3{});
  m.end_time = -1.0;  // forever
  EXPECT_EQ(motion_offset(m, 11.0), (Vec3{5.0, 0, 0}));
}

TEST(ObstacleMotionTest, OscillationAndItsDerivative) {
  ObstacleMotion m;
  m.kind = MotionKind::kOscillate;
  m.amplitude = {0, 0.3, 0};
  m.period = 2.0;
  m.phase_deg = 30.0;
  for (const double t : {0.0, 0.1, 0.77, 1.5, 3.2}) {
    const double theta = std::numbers::pi * t + std::numbers::pi / 6.0;
    EXPECT_NEAR(motion_offset(m, t).y, 0.3 * std::sin(theta), 1e-15);
    EXPECT_NEAR(motion_velocity(m, t).y, 0.3 * std::numbers::pi * std::cos(theta), 1e-14);
    // The derivative matches a central difference.
    const double h = 1e-6;
    EXPECT_NEAR(motion_velocity(m, t).y,
                (motion_offset(m, t + h).y - motion_offset(m, t - h).y) / (2 * h), 1e-8);
  }
}

TEST(ObstacleMotionTest, KeyframesInterpolateAndHold) {
  ObstacleMotion m;
  m.kind = MotionKind::kKeyframes;
  m.times = {1.0, 2.0, 4.0};
  m.offsets = {{0, 0, 0}, {0, 0, 1}, {2, 0, 1}};
  EXPECT_EQ(motion_offset(m, 0.0), Vec3{});
  EXPECT_EQ(motion_velocity(m, 0.0), Vec3{});
  EXPECT_EQ(motion_offset(m, 1.5), (Vec3{0, 0, 0.5}));
  EXPECT_EQ(motion_velocity(m, 1.5), (Vec3{0, 0, 1}));
  EXPECT_EQ(motion_offset(m, 3.0), (Vec3{1, 0, 1}));
  EXPECT_EQ(motion_velocity(m, 3.0), (Vec3{1, 0, 0}));
  EXPECT_EQ(motion_offset(m, 9.0), (Vec3{2, 0, 1}));
  EXPECT_EQ(motion_velocity(m, 9.0), Vec3{});
}

// The range bounds every sampled offset over the interval, and is tight at its ends.
TEST(ObstacleMotionTest, RangeContainsTheMotion) {
  ObstacleMotion osc;
  osc.kind = MotionKind::kOscillate;
  osc.amplitude = {0.2, -0.4, 0};
  osc.period = 1.0;
  ObstacleMotion keys;
  keys.kind = MotionKind::kKeyframes;
  keys.times = {0.0, 0.3, 0.6};
  keys.offsets = {{0, 0, 0}, {1, -1, 0}, {0, 0, 0}};
  for (const ObstacleMotion& m : {osc, keys}) {
    // [0.2, 0.3] is shorter than a quarter period and holds the oscillation's extremum at 0.25.
    for (const auto& [t0, t1] :
         {std::pair{0.0, 0.05}, {0.1, 0.2}, {0.2, 0.3}, {0.2, 0.45}, {0.0, 3.0}}) {
      const OffsetRange r = motion_range(m, t0, t1);
      if (m.kind == MotionKind::kOscillate && t0 == 0.2 && t1 == 0.3) {
        EXPECT_NEAR(r.hi.x, 0.2, 1e-12);  // reached at t = 0.25 only, not at either end
        EXPECT_NEAR(r.lo.y, -0.4, 1e-12);
      }
      for (int k = 0; k <= 200; ++k) {
        const Vec3 d = motion_offset(m, t0 + (t1 - t0) * k / 200.0);
        EXPECT_GE(d.x, r.lo.x - 1e-12);
        EXPECT_GE(d.y, r.lo.y - 1e-12);
        EXPECT_LE(d.x, r.hi.x + 1e-12);
        EXPECT_LE(d.y, r.hi.y + 1e-12);
      }
    }
  }
}

Obstacle moving_box() {
  Obstacle box;
  box.kind = ObstacleKind::kBox;
  box.name = "door";
  box.center = {0, 0, 0};
  box.half_extents = {0.1, 0.5, 0.5};
  box.motion.kind = MotionKind::kLinear;
  box.motion.velocity = {1.0, 0, 0};
  return box;
}

// The static field leaves a moving obstacle out; MovingObstacles finds it where it is.
TEST(MovingObstaclesTest, QueriesHappenWhereTheObstacleIsAtTheTime) {
  const std::vector<Obstacle> obstacles{moving_box()};
  const ObstacleField field(obstacles);
  EXPECT_TRUE(field.is_clear({0, 0, 0}, 0.0));
  EXPECT_FALSE(field.inside(0, {0, 0, 0}));
  const MovingObstacles moving(obstacles);
  ASSERT_EQ(moving.size(), 1U);
  EXPECT_TRUE(moving.inside(0, {0, 0, 0}, 0.0));
  EXPECT_FALSE(moving.inside(0, {0, 0, 0}, 1.0));  // moved 1 m along x
  EXPECT_TRUE(moving.inside(0, {1, 0, 0}, 1.0));
  EXPECT_FALSE(moving.is_clear({1.15, 0, 0}, 0.1, 1.0));
  EXPECT_TRUE(moving.is_clear({1.25, 0, 0}, 0.1, 1.0));
  std::vector<MovingHit> hits;
  moving.contacts({1.12, 0, 0}, 0.05, 1.0, hits);
  ASSERT_EQ(hits.size(), 1U);
  EXPECT_NEAR(hits[0].hit.signed_distance, 0.02, 1e-12);
  EXPECT_NEAR(hits[0].hit.point.x, 1.1, 1e-12);
  EXPECT_EQ(hits[0].hit.obstacle, 0);
  EXPECT_EQ(hits[0].velocity, (Vec3{1, 0, 0}));
  const Aabb b = moving.bounds_at(0, 2.0);
  EXPECT_NEAR(b.min.x, 1.9, 1e-12);
  EXPECT_TRUE(moving.may_reach({2.5, 0, 0}, {2.6, 0.1, 0.1}, 2.0, 3.0));
  EXPECT_FALSE(moving.may_reach({2.5, 0, 0}, {2.6, 0.1, 0.1}, 0.0, 1.0));
}

// A still node the obstacle runs over is entered in the relative frame: the sweep finds it.
TEST(MovingObstaclesTest, SweepSeesAnObstacleRunningIntoAStillPoint) {
  const MovingObstacles moving({moving_box()});
  const Vec3 p{0.5, 0, 0};  // the box's +x face reaches it at t = 0.4
  const std::optional<MovingSweepHit> hit = moving.sweep(p, 0.3, p, 0.5);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 0.5, 1e-12);  // halfway through the step, in the relative frame
  EXPECT_NEAR(hit->normal.x, 1.0, 1e-12);
  EXPECT_NEAR(hit->point.x, 0.6, 1e-12);  // the face, where it is at the step's end
  EXPECT_FALSE(moving.sweep(p, 0.0, p, 0.3).has_value());
}

TEST(ObstacleMotionTest, LoaderReadsEveryMotionType) {
  const char* text = R"(softplan: 1
obstacles:
  - {type: box, center: [0, 0, 0], half_extents: [0.1, 0.1, 0.1],
     motion: {type: linear, velocity: [1, 0, 0], start_time: 1, end_time: 2}}
  - {type: sphere, center: [1, 1, 1], radius: 0.2,
     motion: {type: oscillate, amplitude: [0, 0.5, 0], period: 2, phase_deg: 90}}
  - {type: box, center: [2, 0, 0], half_extents: [0.1, 0.1, 0.1],
     motion: {type: keyframes, times: [0, 1, 3], offsets: [[0, 0, 0], [0, 1, 0], [1, 1, 0]]}}
body:
  mesh: {type: icosphere, level: 1, radius: 0.1}
  position: [-3, 0, 0]
)";
  Result<Scene> scene = load_scene_from_string(text, "motion.yaml");
  ASSERT_TRUE(scene.ok()) << scene.diagnostics()[0].to_string();
  const std::vector<Obstacle>& o = scene->obstacles;
  EXPECT_EQ(o[0].motion.kind, MotionKind::kLinear);
  EXPECT_EQ(o[0].motion.end_time, 2.0);
  EXPECT_EQ(o[1].motion.kind, MotionKind::kOscillate);
  EXPECT_NEAR(motion_offset(o[1].motion, 0.0).y, 0.5, 1e-15);
  EXPECT_EQ(o[2].motion.kind, MotionKind::kKeyframes);
  EXPECT_EQ(o[2].motion.offsets.size(), 3U);
}

}  // namespace
}  // namespace softplan
