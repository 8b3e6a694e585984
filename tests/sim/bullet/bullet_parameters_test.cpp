#include "sim/bullet/bullet_parameters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/bullet/bullet_test_support.hpp"

namespace softplan::bullet {
namespace {

TEST(LinkMapping, ReachesTheSceneStiffnessWithinTheLimits) {
  for (const double k : {1.0, 100.0, 1000.0, 3000.0}) {
    for (const std::size_t n : {162u, 642u, 2562u}) {
      for (const double dt : {1e-3, 1.0 / 600.0}) {
        const double node_mass = 1.0 / static_cast<double>(n);
        const LinkMapping m = map_spring_stiffness(k, node_mass, n, dt);
        SCOPED_TRACE(::testing::Message() << "k " << k << " N " << n << " dt " << dt);
        ASSERT_FALSE(m.saturated);
        EXPECT_GT(m.link_stiffness, 0.0);
        EXPECT_LE(m.link_stiffness, kMaxLinkStiffness);
        EXPECT_NEAR(m.achieved_stiffness, k, 1e-9 * k);
        EXPECT_NEAR(equivalent_link_stiffness(m.link_stiffness, m.iterations, node_mass, n, dt), k,
                    1e-9 * k);
        if (m.iterations > 1) {
          // Minimal: one iteration fewer cannot reach k even at its largest allowed kLST.
          const int fewer = m.iterations - 1;
          const double a_fewer =
              LinkCalibration{}.a0 +
              (LinkCalibration{}.b0 + LinkCalibration{}.b1 * (fewer - 1)) / static_cast<double>(n);
          const double best = std::min(kMaxLinkStiffness, kMaxCompounding / a_fewer);
          EXPECT_LT(equivalent_link_stiffness(best, fewer, node_mass, n, dt), k);
        }
      }
    }
  }
}

TEST(LinkMapping, SmallStiffnessIsOneIterationAndLinearInK) {
  // Drop scenes: k = 100 N/m, 642 nodes of 1/642 kg, dt = 1 ms.
  const double node_mass = 1.0 / 642.0;
  const LinkMapping a = map_spring_stiffness(50.0, node_mass, 642, 1e-3);
  const LinkMapping b = map_spring_stiffness(100.0, node_mass, 642, 1e-3);
  EXPECT_EQ(a.iterations, 1);
  EXPECT_EQ(b.iterations, 1);
  // Small-kLST limit: k = C0 · kLST · m / (2 dt²) → kLST ≈ 2 dt² k / (C0 m) = 0.1324 at 100 N/m,
  // less the compounding correction kLST/(1 − a·kLST).
  const double linear = 2e-6 * 100.0 / (LinkCalibration{}.c0 * node_mass);
  EXPECT_LT(b.link_stiffness, linear);
  EXPECT_GT(b.link_stiffness, 0.85 * linear);
  EXPECT_GT(b.link_stiffness, a.link_stiffness * 1.9);
}

TEST(LinkMapping, StiffSpringsNeedMoreIterationsAndSaturate) {
  const double node_mass = 1.0 / 642.0;
  const LinkMapping soft = map_spring_stiffness(1000.0, node_mass, 642, 1.0 / 600.0);
  const LinkMapping stiff = map_spring_stiffness(1e4, node_mass, 642, 1.0 / 600.0);
  EXPECT_GT(stiff.iterations, soft.iterations);
  const LinkMapping impossible = map_spring_stiffness(1e9, node_mass, 642, 1.0 / 600.0);
  EXPECT_TRUE(impossible.saturated);
  EXPECT_EQ(impossible.iterations, kMaxPositionIterations);
  EXPECT_LT(impossible.achieved_stiffness, 1e9);
}

TEST(Damping, KdpIsTheExactDecayOfTheDragOverOneStep) {
  EXPECT_EQ(damping_coefficient(0.0, 1e-3), 0.0);
  const double dt = 1.0 / 600.0;
  const double kdp = damping_coefficient(5.0, dt);
  // Over 1 s of steps the velocity decays by exp(−drag · 1 s).
  EXPECT_NEAR(std::pow(1.0 - kdp, 600.0), std::exp(-5.0), 1e-12);
}

TEST(MapParameters, CarriesPressureFrictionMarginAndNotices) {
  Scene scene = testing::empty_scene(2);
  scene.body.gas_amount = 42.0;
  scene.body.friction = 0.3;
  scene.simulation.contact_margin = 0.007;
  scene.simulation.drag = 2.0;
  SoftBodyModel model = testing::model_for(scene);
  BulletParameters p = map_parameters(scene, model);
  EXPECT_EQ(p.pressure, 42.0);  // kPR is nRT exactly (btSoftBody::applyForces)
  EXPECT_EQ(p.body_friction, 0.3);
  EXPECT_EQ(p.collision_margin, 0.007);
  EXPECT_NEAR(p.damping, 1.0 - std::exp(-2.0 * scene.simulation.dt), 1e-15);
  EXPECT_NEAR(p.node_mass, 1.0 / 162.0, 1e-15);
  EXPECT_NEAR(p.links.achieved_stiffness, 1000.0, 1e-9);
  EXPECT_TRUE(p.notices.empty());

  scene.body.volume_method = VolumeMethod::kBoundingEllipsoid;
  scene.simulation.integrator = Integrator::kRk4;
  model = testing::model_for(scene);
  p = map_parameters(scene, model);
  EXPECT_EQ(p.notices.size(), 2u);
}

TEST(MapParameters, AThreadCountAboveOneIsSaidAutoAndOneAreNot) {
  // Bullet steps on one thread: `auto` (0) and 1 are what it does; 4 is a request it cannot keep.
  Scene scene = testing::empty_scene(2);
  const SoftBodyModel model = testing::model_for(scene);
  for (const int threads : {0, 1}) {
    scene.simulation.threads = threads;
    EXPECT_TRUE(map_parameters(scene, model).notices.empty()) << threads;
  }
  scene.simulation.threads = 4;
  const BulletParameters p = map_parameters(scene, model);
  ASSERT_EQ(p.notices.size(), 1u);
  EXPECT_NE(p.notices[0].find("simulation.threads 4: Bullet steps on one thread"),
            std::string::npos)
      << p.notices[0];
}

TEST(MapParameters, InflationBeyondTheCalibratedRangeIsSaid) {
  // 162 nodes, k 1000 N/m: uniform scaling gives s(s − 1) = 3 nRT / (k Σ L0²).
  Scene scene = testing::empty_scene(2);
  scene.body.gas_amount = 10.0;
  SoftBodyModel model = testing::model_for(scene);
  EXPECT_NEAR(predicted_inflation(model), testing::uniform_scaling_volume_ratio(model, 1000.0),
              1e-12);
  EXPECT_LT(predicted_inflation(model), kCalibratedInflation);
  EXPECT_TRUE(map_parameters(scene, model).notices.empty());
  scene.body.gas_amount = 2000.0;
  model = testing::model_for(scene);
  ASSERT_GT(predicted_inflation(model), kCalibratedInflation);
  const BulletParameters p = map_parameters(scene, model);
  ASSERT_EQ(p.notices.size(), 1u);
  EXPECT_NE(p.notices[0].find("predicted to inflate to V/V0"), std::string::npos) << p.notices[0];
  scene.body.gas_amount = 0.0;
  EXPECT_EQ(predicted_inflation(testing::model_for(scene)), 1.0);
}

// A stiffness the links cannot reach (more than 64 iterations) leaves a softer body,
// which inflates further than the scene's stiffness says. 162 nodes, R 0.2 m, k 1e6 N/m capped at
// 1.7e3 N/m (dt 5 ms), nRT 600 J: predicted from the reached stiffness V/V0 2.90 (settled on
// Bullet: 2.56), from the requested one 1.00 — which used to be all the warning looked at.
TEST(MapParameters, CappedStiffnessPredictsInflationFromTheReachedStiffness) {
  Scene scene = testing::empty_scene(2, 0.2);
  scene.body.stiffness = 1e6;
  scene.body.gas_amount = 600.0;
  scene.simulation.dt = 5e-3;
  const SoftBodyModel model = testing::model_for(scene);
  const BulletParameters p = map_parameters(scene, model);
  ASSERT_TRUE(p.links.saturated);
  const double reached = p.links.achieved_stiffness / scene.body.stiffness;
  EXPECT_LT(predicted_inflation(model), 1.01);
  const double inflation = predicted_inflation(model, reached);
  EXPECT_NEAR(inflation, testing::uniform_scaling_volume_ratio(model, p.links.achieved_stiffness),
              1e-9);
  EXPECT_GT(inflation, 2.5);
  ASSERT_EQ(p.notices.size(), 2u);
  EXPECT_NE(p.notices[0].find("the Bullet body is softer"), std::string::npos) << p.notices[0];
  EXPECT_NE(p.notices[1].find("predicted to inflate to V/V0 2.90"), std::string::npos)
      << p.notices[1];
  // Capped but with little gas: still within the calibrated range, no inflation warning.
  scene.body.gas_amount = 5.0;
  const BulletParameters little = map_parameters(scene, testing::model_for(scene));
  ASSERT_EQ(little.notices.size(), 1u);
  EXPECT_NE(little.notices[0].find("softer"), std::string::npos);
}

TEST(MapParameters, UncappedStiffnessPredictsFromTheSceneStiffness) {
  // 162 nodes, k 1000 N/m reached exactly: the prediction is the scene's, as before.
  Scene scene = testing::empty_scene(2);
  scene.body.gas_amount = 2000.0;
  const SoftBodyModel model = testing::model_for(scene);
  const BulletParameters p = map_parameters(scene, model);
  ASSERT_FALSE(p.links.saturated);
  char expected[64];
  std::snprintf(expected, sizeof expected, "inflate to V/V0 %.2f", predicted_inflation(model));
  ASSERT_EQ(p.notices.size(), 1u);
  EXPECT_NE(p.notices[0].find(expected), std::string::npos) << p.notices[0];
}

// ½Mv² against nRT. The thrown ball (1 kg, nRT 10 J) at 50 m/s: 125; at 30 m/s: 45,
// the limit, no warning; a moving obstacle's speed adds to the body's.
TEST(MapParameters, ImpactTheGasCannotAbsorbIsAWarning) {
  Scene scene = testing::empty_scene(2, 0.17);
  scene.body.stiffness = 100.0;
  scene.body.gas_amount = 10.0;
  const SoftBodyModel model = testing::model_for(scene);
  EXPECT_DOUBLE_EQ(impact_ratio(50.0, model), 125.0);
  EXPECT_DOUBLE_EQ(impact_ratio(30.0, model), 45.0);
  const auto impact_notices = [&](const Scene& s) {
    const BulletParameters p = map_parameters(s, model);
    return std::count_if(p.notices.begin(), p.notices.end(), [](const std::string& n) {
      return n.find("times its gas's nRT") != std::string::npos;
    });
  };
  scene.body.velocity = {30.0, 0.0, 0.0};
  EXPECT_EQ(impact_notices(scene), 0);
  scene.body.velocity = {0.0, -50.0, 0.0};
  EXPECT_EQ(impact_notices(scene), 1);
  {
    const BulletParameters p = map_parameters(scene, model);
    EXPECT_NE(p.notices.back().find("at 50 m/s the body's kinetic energy is 125 times"),
              std::string::npos)
        << p.notices.back();
  }
  // At rest, hit by a box moving at 50 m/s.
  scene.body.velocity = {};
  Obstacle wall;
  wall.kind = ObstacleKind::kBox;
  wall.half_extents = {0.01, 0.5, 0.5};
  wall.center = {1.0, 0.0, 0.0};
  wall.motion.kind = MotionKind::kLinear;
  wall.motion.velocity = {-50.0, 0.0, 0.0};
  scene.obstacles = {wall};
  EXPECT_EQ(impact_notices(scene), 1);
  // No gas: nothing to compare with, no warning.
  scene.body.gas_amount = 0.0;
  EXPECT_EQ(impact_ratio(50.0, testing::model_for(scene)), 0.0);
}

}  // namespace
}  // namespace softplan::bullet
