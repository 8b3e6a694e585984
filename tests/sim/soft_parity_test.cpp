// Soft worlds on both backends: the same scene (built in code, tests/sim/bullet/
// soft_world_scenes.hpp) through make_scene_simulator on native and Bullet, compared on what both
// must agree on — a ball resting on an anchored pillow, two balls meeting head-on, a ball pushed
// through a curtain. The cross-backend tests fail while a backend steps no soft obstacles; the
// `BulletHalf` tests check the Bullet side alone against the figures it was measured at.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "sim/bullet/soft_world_scenes.hpp"
#include "sim/material_monitor.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

using soft_world::centroid_velocity;
using soft_world::obstacle_model;

// Measured with both backends (native from the merged soft world, implicit Euler on the pillow
// and the curtain; Bullet at dt 1/600 s):
// Ball centroid height on the pillow after 2 s: native 0.6244 m, Bullet 0.6265 m (the pillow's
// top at rest is at 0.405 m, the ball's radius 0.25 m: it sinks ~0.03 m into the pillow). The
// backends reach the pillow's stiffness differently (Bullet's links are calibrated springs,
// docs/backends.md), which moves the rest height by millimetres.
constexpr double kBulletPillowHeight = 0.6265;   // m
constexpr double kPillowHeightTolerance = 0.01;  // m, between the backends (measured 2.1 mm)
// Head-on (bullet.pressure: thirds, which conserves momentum on Bullet; native ignores the key):
// exchanged momentum native 1.636, Bullet 1.714 kg·m/s; rebounds native 0.636, Bullet 0.714 m/s
// each.
constexpr double kBulletExchange = 1.714;      // kg·m/s
constexpr double kBulletRebound = 0.714;       // m/s
constexpr double kExchangeTolerance = 0.15;    // kg·m/s, between the backends (measured 0.078)
constexpr double kReboundTolerance = 0.15;     // m/s, between the backends (measured 0.078)
constexpr double kBulletHalfTolerance = 0.01;  // Bullet against its own measured figures
// Curtain: the ball's centroid must end this far behind the curtain's plane (z = 0), m: more
// than its radius, so that the whole ball went through.
constexpr double kThroughTheCurtain = 0.3;

std::unique_ptr<Simulator> make(const std::string& backend, const Scene& scene) {
  Result<std::unique_ptr<Simulator>> sim = make_scene_simulator(backend, scene);
  EXPECT_TRUE(sim.ok()) << backend << ": " << (sim.ok() ? "" : sim.diagnostics().front().message);
  return sim.ok() ? std::move(sim).value() : nullptr;
}

// What a run of one backend gave; `stepped_obstacles` false when the backend stepped none.
struct Outcome {
  bool stepped_obstacles = false;
  bool stable = true;
  double value = 0.0;      // the scene's figure (height, exchanged momentum, ball z)
  double rebound_a = 0.0;  // head-on: the robot's speed back along −x, m/s
  double rebound_b = 0.0;  // head-on: the other ball's along +x, m/s
  int crossings = 0;       // curtain: robot nodes that crossed the sheet within a step
  std::string why;         // the status message when it went unstable
};

Outcome run_pillow(const std::string& backend) {
  const Scene scene = soft_world::pillow_scene(backend);
  Outcome out;
  const auto sim = make(backend, scene);
  if (sim == nullptr) return out;
  out.stepped_obstacles = sim->soft_obstacle_count() == scene.soft_obstacles.size();
  if (!out.stepped_obstacles) return out;
  for (int i = 0; i < 1200 && out.stable; ++i) out.stable = sim->step(scene.simulation.dt).ok();
  out.why = sim->status().message;
  out.value = mass_centroid(sim->model(), sim->positions()).y;
  return out;
}

Outcome run_head_on(const std::string& backend) {
  Scene scene = soft_world::head_on_scene(backend);
  scene.bullet.pressure = BulletPressure::kThirds;
  Outcome out;
  const auto sim = make(backend, scene);
  if (sim == nullptr) return out;
  out.stepped_obstacles = sim->soft_obstacle_count() == scene.soft_obstacles.size();
  if (!out.stepped_obstacles) return out;
  for (int i = 0; i < 600 && out.stable; ++i) out.stable = sim->step(scene.simulation.dt).ok();
  out.why = sim->status().message;
  const Vec3 a = centroid_velocity(sim->model(), sim->velocities());
  const Vec3 b = centroid_velocity(obstacle_model(*sim, 0), sim->soft_obstacle_velocities(0));
  out.value = 1.0 - a.x;  // the robot's 1 kg came in at +1 m/s
  out.rebound_a = -a.x;
  out.rebound_b = b.x;
  return out;
}

Outcome run_curtain(const std::string& backend) {
  const Scene scene = soft_world::curtain_scene(backend);
  Outcome out;
  const auto sim = make(backend, scene);
  if (sim == nullptr) return out;
  out.stepped_obstacles = sim->soft_obstacle_count() == scene.soft_obstacles.size();
  if (!out.stepped_obstacles) return out;
  soft_world::TunnelWatch watch(*sim, 0);
  for (int i = 0; i < 1200 && out.stable; ++i) {
    sim->set_external_forces(soft_world::curtain_push(*sim));
    out.crossings += watch.step(*sim, scene.simulation.dt);
    out.stable = sim->status().ok();
  }
  out.why = sim->status().message;
  out.value = mass_centroid(sim->model(), sim->positions()).z;
  return out;
}

void expect_stepped(const Outcome& out, const std::string& backend) {
  ASSERT_TRUE(out.stepped_obstacles)
      << backend << " steps no soft obstacles: the parity test needs both backends' soft worlds";
  ASSERT_TRUE(out.stable) << backend << " went unstable: " << out.why;
}

TEST(SoftParity, BallRestsOnThePillowAtTheSameHeight) {
  const Outcome native = run_pillow("native");
  const Outcome bullet = run_pillow("bullet");
  expect_stepped(native, "native");
  expect_stepped(bullet, "bullet");
  if (HasFatalFailure()) return;
  std::printf("pillow: ball centroid y native %.4f m, bullet %.4f m\n", native.value, bullet.value);
  EXPECT_NEAR(native.value, bullet.value, kPillowHeightTolerance);
}

TEST(SoftParity, HeadOnCollisionExchangesTheSameMomentum) {
  const Outcome native = run_head_on("native");
  const Outcome bullet = run_head_on("bullet");
  expect_stepped(native, "native");
  expect_stepped(bullet, "bullet");
  if (HasFatalFailure()) return;
  std::printf(
      "head-on: exchanged native %.4f, bullet %.4f kg m/s; rebounds native %.4f / %.4f, "
      "bullet %.4f / %.4f m/s\n",
      native.value, bullet.value, native.rebound_a, native.rebound_b, bullet.rebound_a,
      bullet.rebound_b);
  EXPECT_NEAR(native.value, bullet.value, kExchangeTolerance);
  EXPECT_NEAR(native.rebound_a, bullet.rebound_a, kReboundTolerance);
  EXPECT_NEAR(native.rebound_b, bullet.rebound_b, kReboundTolerance);
}

TEST(SoftParity, BothBackendsLetTheBallThroughTheCurtain) {
  for (const std::string backend : {"native", "bullet"}) {
    const Outcome out = run_curtain(backend);
    expect_stepped(out, backend);
    if (HasFatalFailure()) return;
    std::printf("curtain (%s): ball centroid z %.3f m, %d crossings\n", backend.c_str(), out.value,
                out.crossings);
    EXPECT_GT(out.value, kThroughTheCurtain) << backend;
    EXPECT_EQ(out.crossings, 0) << backend;
  }
}

// The Bullet side alone, against the figures the tolerances above were stated from.
TEST(SoftParityBulletHalf, Pillow) {
  const Outcome bullet = run_pillow("bullet");
  expect_stepped(bullet, "bullet");
  EXPECT_NEAR(bullet.value, kBulletPillowHeight, kBulletHalfTolerance);
}

TEST(SoftParityBulletHalf, HeadOn) {
  const Outcome bullet = run_head_on("bullet");
  expect_stepped(bullet, "bullet");
  EXPECT_NEAR(bullet.value, kBulletExchange, kBulletHalfTolerance);
  EXPECT_NEAR(bullet.rebound_a, kBulletRebound, kBulletHalfTolerance);
  EXPECT_NEAR(bullet.rebound_b, kBulletRebound, kBulletHalfTolerance);
}

TEST(SoftParityBulletHalf, Curtain) {
  const Outcome bullet = run_curtain("bullet");
  expect_stepped(bullet, "bullet");
  EXPECT_GT(bullet.value, kThroughTheCurtain);
  EXPECT_EQ(bullet.crossings, 0);
}

}  // namespace
}  // namespace softplan
