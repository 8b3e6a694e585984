// Analytic checks of the native backend without obstacles: free fall, conservation of momentum,
// and the equilibrium of an inflated body (docs/simulator.md, "Reference derivations and
// figures").

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "sim_test_support.hpp"

namespace softplan::test {
namespace {

constexpr double kG = 9.81;

struct FreeFallCase {
  Integrator integrator;
  const char* name;
};

class FreeFall : public ::testing::TestWithParam<FreeFallCase> {};

// The centroid of any internal-force system falls as ½gt². Springs and pressure are active (the
// body starts uninflated, so it breathes while it falls).
TEST_P(FreeFall, CentroidFollowsTheIntegratorsDiscreteSolution) {
  Scene scene = empty_scene();
  scene.world.gravity = {0.0, -kG, 0.0};
  scene.body.gas_amount = 100.0;
  scene.simulation.integrator = GetParam().integrator;
  const double y0 = 3.0;
  auto sim = make_native(scene, icosphere_model(scene, 2, 1.0, {0.0, y0, 0.0}));
  ASSERT_TRUE(sim);
  const double dt = 1e-3;
  const int steps = GetParam().integrator == Integrator::kImplicitEuler ? 300 : 2000;
  for (int n = 1; n <= steps; ++n) {
    ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
  }
  const double y = mass_centroid(sim->model(), sim->positions()).y;
  const double t = steps * dt;
  const double continuous = y0 - 0.5 * kG * t * t;
  if (GetParam().integrator == Integrator::kRk4) {
    // RK4 integrates a constant acceleration exactly.
    EXPECT_NEAR(y, continuous, 1e-9);
  } else {
    // Semi-implicit and backward Euler both use the new velocity for the position update:
    // y_n = y0 − g·dt²·n(n+1)/2, which is ½gt² with a first-order error of g·dt·t/2.
    const double n = steps;
    const double discrete = y0 - kG * dt * dt * n * (n + 1.0) / 2.0;
    EXPECT_NEAR(y, discrete, 1e-9);
    EXPECT_NEAR(std::abs(y - continuous), 0.5 * kG * dt * t, 1e-9);
  }
  // The centroid does not drift sideways either.
  const Vec3 c = mass_centroid(sim->model(), sim->positions());
  EXPECT_NEAR(c.x, 0.0, 1e-12);
  EXPECT_NEAR(c.z, 0.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Integrators, FreeFall,
                         ::testing::Values(FreeFallCase{Integrator::kSemiImplicitEuler, "semi"},
                                           FreeFallCase{Integrator::kRk4, "rk4"},
                                           FreeFallCase{Integrator::kImplicitEuler, "implicit"}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// A tumbling, jiggling body with springs, damping, bending and pressure and no external force.
std::unique_ptr<Simulator> tumbling_body(PressureDistribution rule, Integrator integrator,
                                         double gas_amount = 100.0, Vec3 drift = {}) {
  Scene scene = empty_scene();
  scene.body.gas_amount = gas_amount;
  scene.body.damping = 0.5;
  scene.body.bending_stiffness = 50.0;
  scene.body.pressure_distribution = rule;
  scene.simulation.integrator = integrator;
  // An irregular (but valid) rest shape: a perfectly symmetric icosphere would hide the valence
  // rule's imbalance, which cancels between its twelve symmetric valence-5 vertices.
  TriMesh mesh = make_icosphere(2, 1.0);
  UnitNoise shape_noise(3);
  for (Vec3& p : mesh.vertices) p += Vec3{shape_noise(), shape_noise(), shape_noise()} * 0.05;
  translate_mesh(mesh, {0.3, -0.2, 0.1});
  SoftBodyModel model = build_soft_body_model(mesh, scene.body);
  const std::vector<Vec3> rest = model.rest_positions;
  auto sim = make_native(scene, std::move(model));
  // Random velocities plus a spin, applied as one external impulse in the first step.
  UnitNoise noise(7);
  std::vector<Vec3> impulse(rest.size());
  const Vec3 spin{0.0, 1.0, 0.5};
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const Vec3 v = drift + cross(spin, rest[i]) + Vec3{noise(), noise(), noise()} * 0.2;
    impulse[i] = v * (sim->model().masses[i] / 1e-3);
  }
  sim->set_external_forces(impulse);
  EXPECT_TRUE(sim->step(1e-3).ok());
  return sim;
}

struct MomentumDrift {
  double linear;   // |ΔP| / Σm|v|
  double angular;  // |ΔL| / Σm|x||v|
};

MomentumDrift momentum_drift(Simulator& sim, int steps, double dt) {
  const Vec3 p0 = linear_momentum(sim);
  const Vec3 l0 = angular_momentum(sim);
  const double p_scale = momentum_scale(sim);
  const double l_scale = angular_momentum_scale(sim);
  for (int n = 0; n < steps; ++n) EXPECT_TRUE(sim.step(dt).ok()) << sim.status().message;
  return {norm(linear_momentum(sim) - p0) / p_scale, norm(angular_momentum(sim) - l0) / l_scale};
}

TEST(Momentum, SemiImplicitConservesLinearAndAngularMomentum) {
  auto sim = tumbling_body(PressureDistribution::kThirds, Integrator::kSemiImplicitEuler);
  const MomentumDrift drift = momentum_drift(*sim, 2000, 5e-4);
  // A reference loop reaches 1e-15; the issue asks for 1e-9.
  EXPECT_LT(drift.linear, 1e-9);
  EXPECT_LT(drift.angular, 1e-9);
}

TEST(Momentum, Rk4AndImplicitConserveLinearMomentum) {
  for (const Integrator integrator : {Integrator::kRk4, Integrator::kImplicitEuler}) {
    auto sim = tumbling_body(PressureDistribution::kThirds, integrator);
    const MomentumDrift drift = momentum_drift(*sim, 300, 5e-4);
    EXPECT_LT(drift.linear, 1e-9) << static_cast<int>(integrator);
  }
}

// The original report's rule scales each face force by 1/valence: on an icosphere (valence 5
// and 6) the pressure forces no longer sum to zero and the body pushes itself. A body drifting at
// 1 m/s with nRT = 1000: the valence rule changes its momentum by a visible fraction, the thirds
// rule by rounding only.
TEST(Momentum, SeedValenceRuleVisiblyDrifts) {
  const Vec3 drift{1.0, 0.0, 0.0};
  double relative[2] = {0.0, 0.0};
  int k = 0;
  for (const PressureDistribution rule :
       {PressureDistribution::kThirds, PressureDistribution::kValence}) {
    auto sim = tumbling_body(rule, Integrator::kSemiImplicitEuler, 1000.0, drift);
    const Vec3 p0 = linear_momentum(*sim);
    for (int n = 0; n < 2000; ++n) ASSERT_TRUE(sim->step(5e-4).ok()) << sim->status().message;
    relative[k++] = norm(linear_momentum(*sim) - p0) / norm(p0);
  }
  std::printf("|dP|/|P0|: thirds %.3g, seed valence rule %.3g\n", relative[0], relative[1]);
  EXPECT_LT(relative[0], 1e-12);
  EXPECT_GT(relative[1], 1e-3);  // the reference loop: 0.15% to 7% (docs/simulator.md)
}

// ---- Inflation at rest ----

struct Settled {
  double virial_residual;  // |Σ k(L − L0)L − 3nRT| / 3nRT
  double volume_ratio;
  double predicted_ratio;  // s³ with s(s − 1) = 3nRT / (k ΣL0²)
  int steps;
};

double uniform_scaling_ratio(const SoftBodyModel& model) {
  double sum_l0_sq = 0.0;
  for (const Spring& s : model.springs) sum_l0_sq += s.rest_length * s.rest_length;
  const double c = 3.0 * model.gas_amount / (model.springs.front().stiffness * sum_l0_sq);
  const double s = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * c));
  return s * s * s;
}

// Settles a damped, weightless body (spring damping 0.05 plus a drag of 50/s: the reference loop's
// recipe, docs/simulator.md) until the virial residual is below `target` or `max_steps` pass.
Settled settle(const Scene& scene, SoftBodyModel model, double dt, double target, int max_steps) {
  auto sim = make_native(scene, std::move(model));
  const double three_nrt = 3.0 * sim->model().gas_amount;
  Settled out{1.0, 1.0, uniform_scaling_ratio(sim->model()), 0};
  for (int n = 1; n <= max_steps; ++n) {
    if (!sim->step(dt).ok()) {
      ADD_FAILURE() << sim->status().message;
      return out;
    }
    if (n % 50 == 0 || n == max_steps) {
      out.virial_residual =
          std::abs(spring_virial(sim->model(), sim->positions()) - three_nrt) / three_nrt;
      out.steps = n;
      if (out.virial_residual < target) break;
    }
  }
  out.volume_ratio = measure_material(sim->model(), sim->positions()).volume_ratio;
  return out;
}

Scene inflation_scene(double gas_amount) {
  Scene scene = empty_scene();
  scene.body.gas_amount = gas_amount;
  scene.simulation.drag = 50.0;
  return scene;
}

// dt = 0.35 · 2/ω_max with the safe bound ω_max² ≈ 12 k N / M (docs/simulator.md, "Reference
// derivations and figures").
double settling_dt(const SoftBodyModel& model) {
  const double k = model.springs.front().stiffness;
  return 0.7 / std::sqrt(12.0 * k * static_cast<double>(model.node_count()) / model.total_mass);
}

TEST(Inflation, VirialIdentityAndUniformScalingEstimate) {
  double previous_ratio = 1.0;
  for (const double gas : {10.0, 100.0, 1000.0, 3000.0, 10000.0}) {
    const Scene scene = inflation_scene(gas);
    SoftBodyModel model = icosphere_model(scene, 2, 1.0);
    const double dt = settling_dt(model);
    const Settled s = settle(scene, std::move(model), dt, 1e-8, 20000);
    SCOPED_TRACE(testing::Message() << "nRT " << gas << ", steps " << s.steps);
    std::printf("nRT %g steps %d virial %.3g ratio %.6f predicted %.6f\n", gas, s.steps,
                s.virial_residual, s.volume_ratio, s.predicted_ratio);
    // A reference implementation reaches 1e-13; the identity is exact at equilibrium.
    EXPECT_LT(s.virial_residual, 1e-6);
    // Within 1% of s³ for settled ratios up to about 1.5 (the icosphere's edges are not all
    // equal, so the equilibrium is not exactly a uniform scaling), 1.5% at extreme inflation.
    EXPECT_NEAR(s.volume_ratio / s.predicted_ratio, 1.0, s.predicted_ratio < 1.7 ? 0.01 : 0.015);
    // More gas, larger body: the original report's low/high-pressure demo.
    EXPECT_GT(s.volume_ratio, previous_ratio);
    previous_ratio = s.volume_ratio;
  }
  EXPECT_GT(previous_ratio, 3.0);  // the sweep really reached extreme inflation
}

// Backward Euler at 8x the step: reaches the same equilibrium.
TEST(Inflation, ImplicitEulerReachesTheSameEquilibrium) {
  Scene scene = inflation_scene(1000.0);
  scene.simulation.integrator = Integrator::kImplicitEuler;
  SoftBodyModel model = icosphere_model(scene, 2, 1.0);
  const double dt = 8.0 * settling_dt(model);
  const Settled s = settle(scene, std::move(model), dt, 1e-8, 3000);
  EXPECT_LT(s.virial_residual, 1e-6) << s.steps;
  EXPECT_NEAR(s.volume_ratio / s.predicted_ratio, 1.0, 0.01);
}

}  // namespace
}  // namespace softplan::test
