// `bullet.pressure`: Bullet's own kPR against the thirds rule applied through btSoftBody's force
// API, on an irregular body at rest in zero gravity. The thirds forces are the exact gradient of
// the enclosed volume, so they carry no net force or torque; kPR's per-node normals do.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "../sim_test_support.hpp"
#include "sim/bullet/bullet_test_support.hpp"

namespace softplan {
namespace {

// A 642-node icosphere whose vertices are moved by up to 15% of the radius (fixed seed): faces of
// mixed sizes and shapes, as a scanned or remeshed body has.
Scene irregular_ball(BulletPressure pressure, double jitter_size = 0.075) {
  Scene scene = testing::empty_scene(3, 0.5);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-jitter_size, jitter_size);
  for (Vec3& v : scene.body.mesh.vertices)
    v += Vec3{jitter(random), jitter(random), jitter(random)};
  scene.body.stiffness = 100.0;
  scene.body.gas_amount = 20.0;
  scene.bullet.pressure = pressure;
  return scene;
}

struct Drift {
  double linear = 0.0;   // |Σ m v| / Σ m|v| at the end
  double angular = 0.0;  // |Σ x × m v| / Σ m|x||v|
  double volume_ratio = 0.0;
};

Drift drift_after(BulletPressure pressure, double seconds, double jitter = 0.075) {
  const Scene scene = irregular_ball(pressure, jitter);
  auto sim = testing::make_bullet(scene);
  Drift d;
  if (sim == nullptr) {
    ADD_FAILURE() << "no simulator";
    return d;
  }
  const double dt = scene.simulation.dt;
  for (int i = 0; i < static_cast<int>(seconds / dt) && sim->status().ok(); ++i) sim->step(dt);
  EXPECT_TRUE(sim->status().ok()) << sim->status().message;
  d.linear = norm(test::linear_momentum(*sim)) / test::momentum_scale(*sim);
  d.angular = norm(test::angular_momentum(*sim)) / test::angular_momentum_scale(*sim);
  d.volume_ratio = sim->last_stats().volume_ratio;
  return d;
}

TEST(BulletPressure, ThirdsConservesMomentumOnAnIrregularBody) {
  const Drift thirds = drift_after(BulletPressure::kThirds, 2.0);
  const Drift kpr = drift_after(BulletPressure::kKpr, 2.0);
  std::printf("after 2 s at rest: thirds |p|/Σm|v| %.3g, |L|/Σm|x||v| %.3g; kpr %.3g, %.3g\n",
              thirds.linear, thirds.angular, kpr.linear, kpr.angular);
  EXPECT_LT(thirds.linear, 1e-9);
  // What the option is for: kPR pushes the same body around (measured: nearly all of its motion
  // is a net drift, 0.99).
  EXPECT_GT(kpr.linear, 0.1);
  // Angular momentum is not asserted: Bullet's position-based links conserve it only to first
  // order in dt (each correction is along the link's current direction, the velocity is
  // (x − q)/dt), and both laws end up spinning this body (docs/backends.md, "Pressure").
}

TEST(BulletPressure, BothLawsInflateARegularBallAlike) {
  // The same gas law nRT/V: on a regular icosphere the per-node normals of kPR and the thirds
  // rule agree to the mesh's valence irregularity (12 of 642 nodes have five neighbours).
  const Drift thirds = drift_after(BulletPressure::kThirds, 3.0, 0.0);
  const Drift kpr = drift_after(BulletPressure::kKpr, 3.0, 0.0);
  std::printf("settled V/V0: thirds %.5f, kpr %.5f\n", thirds.volume_ratio, kpr.volume_ratio);
  EXPECT_GT(thirds.volume_ratio, 1.01);
  EXPECT_NEAR(thirds.volume_ratio / kpr.volume_ratio, 1.0, 0.01);
}

}  // namespace
}  // namespace softplan
