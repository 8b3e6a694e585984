// Follower tests on a spring-only test double (tests/follow/spring_cloud_simulator.hpp): progress
// along a two-segment path, the material monitor, stall, instability and the time limit.

#include "follow/follower.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "follow/spring_cloud_simulator.hpp"
#include "geometry/generators.hpp"
#include "scene/scene_enums.hpp"

namespace softplan {
namespace {

GoalSpec point_goal(const Vec3& goal, double tolerance, GoalTest test) {
  GoalSpec spec;
  spec.goal = goal;
  spec.tolerance = tolerance;
  spec.test = test;
  return spec;
}

constexpr double kDt = 1e-3;  // s; the stiffest node oscillates at ω ≈ 410 rad/s, 2/ω ≈ 4.9 ms
const std::vector<Vec3> kPath = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};

SoftBodyModel ball() {
  TriMesh mesh = make_icosphere(1, 0.25);  // 42 nodes
  BodySettings body;
  body.mass = 0.5;
  body.stiffness = 500.0;
  body.damping = 0.5;
  return build_soft_body_model(mesh, body);
}

FollowerSettings settings_for(FollowerKind kind) {
  FollowerSettings s;
  s.kind = kind;
  return s;  // the scene defaults: speed 0.5 m/s, force 20 N, k 20 /s², radius 0.15 m
}

// Distance from p to the polyline kPath.
double path_distance(const Vec3& p) {
  double best = 1e300;
  for (std::size_t i = 0; i + 1 < kPath.size(); ++i) {
    const Vec3 d = kPath[i + 1] - kPath[i];
    const double t = std::clamp(dot(p - kPath[i], d) / squared_norm(d), 0.0, 1.0);
    best = std::min(best, norm(kPath[i] + t * d - p));
  }
  return best;
}

struct PathRun {
  std::vector<SegmentOutcome> outcomes;
  double max_deviation = 0.0;  // m, centroid from the path
  double time = 0.0;           // s
  Vec3 final_centroid;
};

PathRun run_path(testing::SpringCloudSimulator& sim, Follower& follower, const GoalSpec& goal,
                 const FollowLimits& limits) {
  PathRun run;
  const StepObserver observe = [&](const Simulator& s, const MaterialReading&) {
    run.max_deviation =
        std::max(run.max_deviation, path_distance(mass_centroid(s.model(), s.positions())));
  };
  for (std::size_t i = 0; i + 1 < kPath.size(); ++i) {
    const PathSegment segment{kPath[i], kPath[i + 1], i + 2 == kPath.size()};
    const SegmentResult r = follow_segment(sim, follower, segment, goal, limits, kDt, observe);
    run.outcomes.push_back(r.outcome);
    run.final_centroid = r.centroid;
    if (r.outcome != SegmentOutcome::kArrived) break;
  }
  run.time = sim.time();
  return run;
}

FollowLimits loose_limits() {
  FollowLimits limits;
  limits.material = {10.0, 0.0};  // never broken: progress is what these tests look at
  limits.max_time = 20.0;
  return limits;
}

class ForceFollowerTest : public ::testing::TestWithParam<FollowerKind> {};

// The force followers reach the goal along the L-shaped path (2 m at 0.5 m/s takes 4 s; allow
// 3×), passing the corner milestone first.
TEST_P(ForceFollowerTest, ReachesTheGoalAlongTwoSegments) {
  testing::SpringCloudSimulator sim(ball());
  FollowerSettings s = settings_for(GetParam());
  if (GetParam() == FollowerKind::kAttractor) {
    // The original report's attractor has no damping of its own: it needs a damped world (here a
    // global drag of 4 /s) and a gentler pull (2 N: terminal speed 2 N / (0.5 kg · 4 /s) = 1 m/s).
    // Undamped, it orbits the goal: see AttractorOrbitsWithoutDamping.
    sim.drag = 4.0;
    s.force = 2.0;
  }
  std::unique_ptr<Follower> follower = make_follower(s);
  const GoalSpec goal = point_goal(kPath.back(), 0.1, GoalTest::kCentroid);
  const PathRun run = run_path(sim, *follower, goal, loose_limits());
  ASSERT_EQ(run.outcomes.size(), 2U);
  EXPECT_EQ(run.outcomes[0], SegmentOutcome::kArrived);
  EXPECT_EQ(run.outcomes[1], SegmentOutcome::kGoalReached);
  EXPECT_LE(norm(run.final_centroid - kPath.back()), 0.1 + 1e-12);
  EXPECT_LT(run.time, 12.0);
}

INSTANTIATE_TEST_SUITE_P(Kinds, ForceFollowerTest,
                         ::testing::Values(FollowerKind::kSoftConstraint, FollowerKind::kAttractor,
                                           FollowerKind::kHybrid),
                         [](const auto& param_info) {
                           return std::string(kFollowerKinds.name(param_info.param));
                         });

// The original report's observation, reproduced: with no damping and the default 20 N the body
// overshoots the corner attractor and then circles the goal attractor instead of reaching it, until
// the stall detector ends the follower.
TEST(FollowerTest, AttractorOrbitsWithoutDamping) {
  testing::SpringCloudSimulator sim(ball());
  std::unique_ptr<Follower> follower = make_follower(settings_for(FollowerKind::kAttractor));
  double closest = 1e300;
  const StepObserver observe = [&](const Simulator& s, const MaterialReading&) {
    closest = std::min(closest, norm(mass_centroid(s.model(), s.positions()) - kPath.back()));
  };
  const GoalSpec goal = point_goal(kPath.back(), 0.1, GoalTest::kCentroid);
  const FollowLimits limits = loose_limits();
  const SegmentResult first =
      follow_segment(sim, *follower, {kPath[0], kPath[1], false}, goal, limits, kDt, observe);
  ASSERT_EQ(first.outcome, SegmentOutcome::kArrived);
  const SegmentResult second =
      follow_segment(sim, *follower, {kPath[1], kPath[2], true}, goal, limits, kDt, observe);
  EXPECT_EQ(second.outcome, SegmentOutcome::kStalled);
  EXPECT_GT(closest, goal.tolerance);
}

// The constraint's pull keeps soft-constraint and hybrid within 0.15 m of the path (the corner
// is cut by at most the activation radius); the original report's attractor has no such pull and
// swings wider at the corner — measured, not asserted tighter than that.
TEST(FollowerTest, ConstraintFollowersStayNearThePath) {
  for (FollowerKind kind : {FollowerKind::kSoftConstraint, FollowerKind::kHybrid}) {
    testing::SpringCloudSimulator sim(ball());
    std::unique_ptr<Follower> follower = make_follower(settings_for(kind));
    const PathRun run = run_path(sim, *follower, point_goal(kPath.back(), 0.1, GoalTest::kCentroid),
                                 loose_limits());
    EXPECT_LT(run.max_deviation, 0.15) << kFollowerKinds.name(kind);
  }
}

// Drag: the driven node ends at the goal plus its initial offset from the centroid, and the
// spring-held body follows it (centroid within one body radius of the goal).
TEST(FollowerTest, DragPullsTheBodyAlong) {
  testing::SpringCloudSimulator sim(ball());
  std::unique_ptr<Follower> follower = make_follower(settings_for(FollowerKind::kDrag));
  FollowLimits limits = loose_limits();
  limits.stall_time = 1.0;
  const GoalSpec goal = point_goal(kPath.back(), 0.1, GoalTest::kAnyNode);
  const PathRun run = run_path(sim, *follower, goal, limits);
  ASSERT_FALSE(run.outcomes.empty());
  EXPECT_EQ(run.outcomes.back(), SegmentOutcome::kGoalReached);
  EXPECT_LT(norm(run.final_centroid - kPath.back()), 0.25 + 0.1);
  EXPECT_GT(run.final_centroid.y, 0.5);  // it got round the corner
  EXPECT_EQ(sim.driven_node(), -1);      // released at the end of the segment
}

TEST(FollowerTest, SpringStrainLimitStopsTheSegment) {
  testing::SpringCloudSimulator sim(ball());
  std::unique_ptr<Follower> follower = make_follower(settings_for(FollowerKind::kDrag));
  FollowLimits limits = loose_limits();
  limits.material.max_spring_strain = 0.01;
  const SegmentResult r =
      follow_segment(sim, *follower, {kPath[0], kPath[1], false},
                     point_goal(kPath.back(), 0.1, GoalTest::kCentroid), limits, kDt);
  EXPECT_EQ(r.outcome, SegmentOutcome::kViolated);
  EXPECT_EQ(r.violation, MaterialViolation::kSpringStrain);
  EXPECT_GT(r.reading.max_spring_strain, 0.01);
  EXPECT_GE(r.reading.worst_spring, 0);
  EXPECT_LT(r.steps, 1000);  // dragging one node at 0.5 m/s strains its springs within 1 s
}

TEST(FollowerTest, VolumeLimitStopsTheSegment) {
  testing::SpringCloudSimulator sim(ball());
  std::unique_ptr<Follower> follower = make_follower(settings_for(FollowerKind::kHybrid));
  FollowLimits limits = loose_limits();
  limits.material.min_volume_ratio = 1.01;  // the body starts at V/V0 = 1
  const SegmentResult r =
      follow_segment(sim, *follower, {kPath[0], kPath[1], false},
                     point_goal(kPath.back(), 0.1, GoalTest::kCentroid), limits, kDt);
  EXPECT_EQ(r.outcome, SegmentOutcome::kViolated);
  EXPECT_EQ(r.violation, MaterialViolation::kVolumeLoss);
  EXPECT_EQ(r.steps, 1);
  EXPECT_NEAR(r.reading.volume_ratio, 1.0, 1e-3);
}

// No force: no progress; the stall detector ends the segment once stall_time has passed.
TEST(FollowerTest, StallDetectorEndsAFollowerWithoutProgress) {
  testing::SpringCloudSimulator sim(ball());
  FollowerSettings s = settings_for(FollowerKind::kHybrid);
  s.force = 0.0;
  std::unique_ptr<Follower> follower = make_follower(s);
  FollowLimits limits = loose_limits();
  limits.stall_time = 0.5;
  const SegmentResult r =
      follow_segment(sim, *follower, {kPath[0], kPath[1], false},
                     point_goal(kPath.back(), 0.1, GoalTest::kCentroid), limits, kDt);
  EXPECT_EQ(r.outcome, SegmentOutcome::kStalled);
  EXPECT_GE(sim.time(), 0.5);
  EXPECT_LE(sim.time(), 0.5 + 2 * kDt);
}

TEST(FollowerTest, UnstableSimulatorEndsTheSegment) {
  testing::SpringCloudSimulator sim(ball());
  sim.fail_at_step = 10;
  std::unique_ptr<Follower> follower = make_follower(settings_for(FollowerKind::kHybrid));
  const SegmentResult r =
      follow_segment(sim, *follower, {kPath[0], kPath[1], false},
                     point_goal(kPath.back(), 0.1, GoalTest::kCentroid), loose_limits(), kDt);
  EXPECT_EQ(r.outcome, SegmentOutcome::kUnstable);
  EXPECT_EQ(r.steps, 10);
}

TEST(FollowerTest, TimeLimitEndsTheSegment) {
  testing::SpringCloudSimulator sim(ball());
  std::unique_ptr<Follower> follower = make_follower(settings_for(FollowerKind::kHybrid));
  FollowLimits limits = loose_limits();
  limits.max_time = 0.25;
  const SegmentResult r =
      follow_segment(sim, *follower, {kPath[0], kPath[1], false},
                     point_goal(kPath.back(), 0.1, GoalTest::kCentroid), limits, kDt);
  EXPECT_EQ(r.outcome, SegmentOutcome::kTimeUp);
  EXPECT_GE(sim.time(), 0.25);
  EXPECT_LT(sim.time(), 0.25 + 2 * kDt);
}

// Hybrid: with the body held (a large opposing force), the attraction grows past `force` —
// the integral part that pushes through a squeeze — and never beyond 4× force.
TEST(FollowerTest, HybridAttractionGrowsWhileHeldBack) {
  testing::SpringCloudSimulator sim(ball());
  const FollowerSettings s = settings_for(FollowerKind::kHybrid);
  std::unique_ptr<Follower> follower = make_follower(s);
  const PathSegment segment{kPath[0], kPath[1], false};
  follower->begin_segment(sim, segment);
  const SoftBodyModel& model = sim.model();
  std::vector<Vec3> forces(model.node_count());
  BodyView body{sim.positions(),
                sim.velocities(),
                model.masses,
                model.total_mass,
                mass_centroid(model, sim.positions()),
                Vec3{}};
  auto total_x = [&] {
    double sum = 0.0;
    for (const Vec3& f : forces) sum += f.x;
    return sum;
  };
  std::fill(forces.begin(), forces.end(), Vec3{});
  follower->compute(sim, body, kDt, forces);
  const double first = total_x();
  EXPECT_NEAR(first, s.force * (1.0 + kDt / 0.5), 1e-9);  // P part 1, integral dt/τ
  for (int i = 0; i < 5000; ++i) {                        // 5 s standing still
    std::fill(forces.begin(), forces.end(), Vec3{});
    follower->compute(sim, body, kDt, forces);
  }
  EXPECT_NEAR(total_x(), 4.0 * s.force, 1e-9);
}

TEST(FollowerTest, StallDetectorMeasuresProgressOverTheWindow) {
  StallDetector stall(1.0, 0.01);
  EXPECT_FALSE(stall.update(0.0, 1.0));
  EXPECT_FALSE(stall.update(0.9, 0.995));  // under 1 cm, but within the window
  EXPECT_FALSE(stall.update(1.0, 0.985));  // 1.5 cm: progress, window restarts at t = 1
  EXPECT_FALSE(stall.update(1.9, 0.980));
  EXPECT_TRUE(stall.update(2.05, 0.980));
  stall.reset();
  EXPECT_FALSE(stall.update(5.0, 0.5));
}

TEST(FollowerTest, GoalTestsCentroidAndAnyNode) {
  const std::vector<Vec3> nodes = {{0.9, 0, 0}, {1.5, 0, 0}};
  const Vec3 centroid{1.2, 0, 0};
  const SoftBodyModel no_model;  // the point tests read the positions only
  EXPECT_FALSE(
      goal_reached(point_goal({1, 0, 0}, 0.15, GoalTest::kCentroid), no_model, nodes, centroid));
  EXPECT_TRUE(
      goal_reached(point_goal({1, 0, 0}, 0.2, GoalTest::kCentroid), no_model, nodes, centroid));
  EXPECT_TRUE(
      goal_reached(point_goal({1, 0, 0}, 0.15, GoalTest::kAnyNode), no_model, nodes, centroid));
  EXPECT_FALSE(
      goal_reached(point_goal({1, 0, 0}, 0.05, GoalTest::kAnyNode), no_model, nodes, centroid));
}

// Every follower of the name table can be made, and is the one asked for.
TEST(FollowerTest, EveryTableEntryMakesItsFollower) {
  for (const EnumName<FollowerKind>& entry : kFollowerKinds.entries())
    EXPECT_EQ(make_follower(FollowerSettings{entry.value})->kind(), entry.value) << entry.name;
}

}  // namespace
}  // namespace softplan
