// dt: auto (src/sim/native/stable_step.hpp; docs/simulator.md, "dt: auto"): the power
// iteration against a dense eigen-solve, the damped limit against bisection on the body, every
// shipped scene's automatic step against the largest stable step found by bisection, and the
// native re-estimate sub-stepping a body whose stiffness grows as it inflates.

#include "sim/native/stable_step.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sim/native/force_kernels.hpp"
#include "sim_test_support.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::test {
namespace {

// K = −∂F/∂x of springs and gas by central differences (at the rest shape every spring is at its
// rest length, where the clamped stiffness the estimate uses is the exact one).
Eigen::MatrixXd stiffness_matrix(const SoftBodyModel& model) {
  const std::size_t n = model.node_count();
  const native::SpringArrays springs = native::SpringArrays::from(model.springs);
  const std::vector<Vec3> zero(n);
  const auto forces = [&](const std::vector<Vec3>& x) {
    std::vector<Vec3> f(n);
    native::add_spring_forces(springs, x, zero, f);
    native::add_pressure_forces(model, model.gas_amount / native::exact_volume(x, model.faces), x,
                                f);
    return f;
  };
  Eigen::MatrixXd k(3 * n, 3 * n);
  const double h = 1e-6;
  for (std::size_t j = 0; j < 3 * n; ++j) {
    std::vector<Vec3> plus = model.rest_positions;
    std::vector<Vec3> minus = model.rest_positions;
    double* p = &plus[j / 3].x;
    double* m = &minus[j / 3].x;
    p[j % 3] += h;
    m[j % 3] -= h;
    const std::vector<Vec3> fp = forces(plus);
    const std::vector<Vec3> fm = forces(minus);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 d = (fp[i] - fm[i]) * (-0.5 / h);
      k(3 * i, j) = d.x;
      k(3 * i + 1, j) = d.y;
      k(3 * i + 2, j) = d.z;
    }
  }
  return 0.5 * (k + k.transpose());
}

TEST(StableStep, PowerIterationFindsTheLargestEigenvalue) {
  Scene scene = empty_scene();
  scene.body.gas_amount = 50.0;
  const SoftBodyModel model = icosphere_model(scene, 1, 0.5);  // 42 nodes
  const Eigen::MatrixXd k = stiffness_matrix(model);
  Eigen::VectorXd inverse_sqrt_mass(k.rows());
  for (Eigen::Index i = 0; i < k.rows(); ++i)
    inverse_sqrt_mass[i] = 1.0 / std::sqrt(model.masses[static_cast<std::size_t>(i / 3)]);
  const Eigen::MatrixXd b = inverse_sqrt_mass.asDiagonal() * k * inverse_sqrt_mass.asDiagonal();
  const double exact = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(b).eigenvalues().maxCoeff();
  std::vector<Vec3> mode(model.node_count());
  const double estimate = largest_stiffness_eigenvalue(model, model.rest_positions, 0.0, mode, 60);
  std::printf("largest eigenvalue of M^-1 K: %.6g (dense), %.6g (60 power iterations)\n", exact,
              estimate);
  EXPECT_LE(estimate, exact * (1.0 + 1e-9));  // a Rayleigh quotient: never above
  EXPECT_GT(estimate, 0.97 * exact);
  // A warm start from the last iterate gains, never loses.
  const double warm = largest_stiffness_eigenvalue(model, model.rest_positions, 0.0, mode, 8);
  EXPECT_GE(warm, estimate * (1.0 - 1e-12));
  // The contact stiffness adds k_c/m at every node (equal masses: it shifts every eigenvalue).
  std::vector<Vec3> again(model.node_count());
  const double shifted = exact + 100.0 / model.masses[0];
  const double with_contact =
      largest_stiffness_eigenvalue(model, model.rest_positions, 100.0, again, 60);
  EXPECT_LE(with_contact, shifted * (1.0 + 1e-9));
  EXPECT_GT(with_contact, 0.97 * shifted);
}

// The largest dt at which `scene`'s body (its obstacles, gravity, start) runs `seconds` without a
// guard trip, V/V0 in [0.5, 3] and strain ≤ 1, by bisection in log dt between lo and hi.
bool stable_at(const Scene& scene, const SoftBodyModel& model, double dt, double seconds) {
  auto sim = make_native(scene, model);
  const int steps = static_cast<int>(std::ceil(seconds / dt));
  for (int i = 0; i < steps; ++i) {
    if (!sim->step(dt).ok()) return false;
    const MaterialReading m = measure_material(sim->model(), sim->positions());
    if (m.volume_ratio < 0.5 || m.volume_ratio > 3.0 || m.max_spring_strain > 1.0) return false;
  }
  return true;
}
double largest_stable_dt(const Scene& scene, const SoftBodyModel& model, double lo, double hi,
                         double seconds) {
  for (int i = 0; i < 14; ++i) {
    const double mid = std::sqrt(lo * hi);
    (stable_at(scene, model, mid, seconds) ? lo : hi) = mid;
  }
  return lo;
}

// The damped limit 2(√(ζ² + 1) − ζ)/ω_max against bisection on the reference body (k 1000 N/m,
// c 0.05 N·s/m, nRT 10 J, 162 nodes of 1 kg in all): it is the linear limit, and the body is
// linear about its rest shape, so they agree closely.
TEST(StableStep, TheDampedLimitMatchesBisection) {
  for (const double damping : {0.05, 1.0}) {
    Scene scene = empty_scene();
    scene.body.damping = damping;
    const SoftBodyModel model = icosphere_model(scene, 2, 1.0);
    std::vector<Vec3> mode(model.node_count());
    const StableStepEstimate e =
        estimate_stable_step(model, scene.simulation, model.rest_positions, mode, 60);
    const double bisected = largest_stable_dt(scene, model, e.stable_dt / 3, e.stable_dt * 3, 1.0);
    std::printf("c = %g: estimated %.5g s, bisected %.5g s (ratio %.3f)\n", damping, e.stable_dt,
                bisected, e.stable_dt / bisected);
    EXPECT_NEAR(e.stable_dt / bisected, 1.0, 0.05);
  }
}

// Every shipped scene, simulated freely (its task ignored) from its start: the step dt: auto
// takes is stable and within 2× of the largest stable step bisection finds.
TEST(StableStep, AutoIsStableAndWithinTwiceTheBisectedLimitOnEveryShippedScene) {
  const std::string dir = std::string(SOFTPLAN_SOURCE_DIR) + "/scenes";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    Result<Scene> loaded = load_scene(entry.path().string());
    ASSERT_TRUE(loaded.ok()) << entry.path();
    Scene scene = loaded.value();
    if (scene.simulation.integrator == Integrator::kImplicitEuler) continue;
    scene.simulation.dt_auto = false;  // bisect fixed steps: no re-estimate, no sub-steps
    Result<SoftBodyModel> model = build_soft_body_model(scene);
    ASSERT_TRUE(model.ok());
    std::vector<Vec3> mode(model->node_count());
    const StableStepEstimate e =
        estimate_stable_step(model.value(), scene.simulation, model->rest_positions, mode, 60);
    const double seconds = std::min(0.5, scene.simulation.max_time);
    ASSERT_TRUE(stable_at(scene, model.value(), e.dt, seconds)) << entry.path();
    const double bisected =
        largest_stable_dt(scene, model.value(), e.dt, 4.0 * e.stable_dt, seconds);
    std::printf("%-24s auto %.4g s, bisected %.4g s (auto/bisected %.3f)\n",
                entry.path().stem().c_str(), e.dt, bisected, e.dt / bisected);
    EXPECT_GE(e.dt, 0.5 * bisected) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

// Inflating a body stretches its springs, which raises ω_max (the transverse term k(1 − L0/L) and
// the gas): with dt: auto the native backend re-estimates as the volume changes and sub-steps
// once the step taken at rest exceeds the current estimate; at rest it takes whole steps.
TEST(StableStep, TheReestimateSubstepsAStiffeningBody) {
  Scene scene = empty_scene();
  scene.body.gas_amount = 2e4;   // V/V0 ≈ 5.7 once inflated
  scene.simulation.drag = 20.0;  // slowly: the gas's push alone is not the instability
  scene.simulation.max_speed = 1e3;
  scene.simulation.dt_auto = true;
  scene.simulation.dt_safety = 1.0;  // the whole estimated step: sub-steps once it shrinks
  const SoftBodyModel model = icosphere_model(scene, 2, 1.0);
  std::vector<Vec3> mode(model.node_count());
  const StableStepEstimate at_rest =
      estimate_stable_step(model, scene.simulation, model.rest_positions, mode, 60);
  const double dt = at_rest.dt;
  auto sim = make_native(scene, model);
  ASSERT_TRUE(sim->step(dt).ok());
  EXPECT_EQ(sim->last_stats().substeps, 1);  // the rest shape's own estimate allows the step
  int substepped = 0;
  const int steps = static_cast<int>(2.0 / dt);
  for (int i = 1; i < steps; ++i) {
    ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
    substepped += sim->last_stats().substeps > 1 ? 1 : 0;
  }
  std::vector<Vec3> inflated_mode(model.node_count());
  const StableStepEstimate inflated =
      estimate_stable_step(model, scene.simulation, sim->positions(), inflated_mode, 60);
  std::printf(
      "V/V0 %.3f: stable step %.4g s at rest, %.4g s inflated; %d of %d steps "
      "sub-stepped\n",
      sim->last_stats().volume_ratio, at_rest.stable_dt, inflated.stable_dt, substepped, steps);
  EXPECT_GT(sim->last_stats().volume_ratio, 4.0);
  EXPECT_LT(inflated.stable_dt, dt);  // the inflated body's estimate no longer allows dt ...
  EXPECT_GT(substepped, steps / 2);   // ... so most steps of the inflated body were split
}

}  // namespace
}  // namespace softplan::test
