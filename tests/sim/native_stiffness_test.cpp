// Stiff springs: the original report's "painful parameter hunt". At a step where semi-implicit
// Euler is reported unstable, backward Euler stays bounded and reaches the same equilibrium.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim_test_support.hpp"

namespace softplan::test {
namespace {

Scene stiff_scene(Integrator integrator) {
  Scene scene = empty_scene();
  scene.body.stiffness = 1e5;
  scene.body.gas_amount = 3000.0;
  scene.simulation.drag = 50.0;
  scene.simulation.integrator = integrator;
  return scene;
}

// ω_max² ≈ 12 k N / M gives 2/ω_max = 1.8e-4 s for k = 1e5 N/m on 162 nodes of 1 kg in all; the
// step here is 5.5 times that.
constexpr double kDt = 1e-3;

TEST(Stiffness, SemiImplicitEulerIsReportedUnstable) {
  const Scene scene = stiff_scene(Integrator::kSemiImplicitEuler);
  auto sim = make_native(scene, icosphere_model(scene, 2, 1.0));
  int n = 0;
  while (n < 2000 && sim->step(kDt).ok()) ++n;
  const SimStatus& status = sim->status();
  ASSERT_FALSE(status.ok()) << "semi-implicit Euler survived 2000 steps at dt = " << kDt;
  std::printf("semi-implicit: %s\n", status.message.c_str());
  EXPECT_EQ(status.step, n + 1);  // detected in the step it happened
  EXPECT_FALSE(status.quantity.empty());
  EXPECT_FALSE(status.message.empty());
  // The state handed out stays finite (the bad step is rolled back).
  for (const Vec3& p : sim->positions()) ASSERT_TRUE(is_finite(p));
  EXPECT_EQ(sim->step_count(), n);
  // Once unstable, further steps are refused.
  EXPECT_FALSE(sim->step(kDt).ok());
  EXPECT_EQ(sim->step_count(), n);
}

// The control: the same body is stable with semi-implicit Euler below the stability limit, so
// the failure above is the step size, not the set-up.
TEST(Stiffness, SemiImplicitEulerIsStableBelowTheLimit) {
  const Scene scene = stiff_scene(Integrator::kSemiImplicitEuler);
  auto sim = make_native(scene, icosphere_model(scene, 2, 1.0));
  for (int n = 0; n < 1000; ++n) ASSERT_TRUE(sim->step(1e-4).ok()) << sim->status().message;
}

TEST(Stiffness, ImplicitEulerStaysBoundedAndReachesTheVirialEquilibrium) {
  const Scene scene = stiff_scene(Integrator::kImplicitEuler);
  auto sim = make_native(scene, icosphere_model(scene, 2, 1.0));
  const double three_nrt = 3.0 * scene.body.gas_amount;
  double residual = 1.0;
  int steps = 0;
  int newton = 0;
  int linear = 0;
  for (; steps < 2000 && residual > 1e-8; ++steps) {
    ASSERT_TRUE(sim->step(kDt).ok()) << sim->status().message;
    ASSERT_LT(sim->last_stats().volume_ratio, 2.0);  // bounded
    // Every step's Newton solve converged to the tolerance (an unconverged one is retried).
    ASSERT_LE(sim->last_stats().solver_residual, scene.simulation.newton_tolerance);
    ASSERT_EQ(sim->last_stats().retries, 0);
    newton += sim->last_stats().newton_iterations;
    linear += sim->last_stats().solver_iterations;
    residual = std::abs(spring_virial(sim->model(), sim->positions()) - three_nrt) / three_nrt;
  }
  std::printf(
      "implicit: virial residual %.3g after %d steps, V/V0 %.5f, %d Newton and %d CG "
      "iterations\n",
      residual, steps, sim->last_stats().volume_ratio, newton, linear);
  EXPECT_LT(residual, 1e-6) << "after " << steps << " steps";
  EXPECT_GT(newton, 0);
  EXPECT_GE(linear, newton);
}

}  // namespace
}  // namespace softplan::test
