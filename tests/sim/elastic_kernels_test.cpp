// The native FEM kernels: forces against the energy's gradient, a stress-free rest state, the
// element stiffness against the forces' derivative and its definiteness, the polar rotation of
// inverted and degenerate elements; and the semi-implicit integrator with a tet body: momentum,
// energy, the inversion guard.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <vector>

#include "sim/fem_test_support.hpp"

namespace softplan {
namespace {

using test::tet_box_model;

constexpr std::array<ElasticModel, 2> kModels{ElasticModel::kCorotated, ElasticModel::kNeoHookean};

// A deterministic, smooth but not affine deformation of the rest shape with a rotation in it.
std::vector<Vec3> deformed(const SoftBodyModel& model, double amount) {
  std::vector<Vec3> x = model.rest_positions;
  const Mat3 turn = rotation_from_euler_deg({20.0, -35.0, 50.0});
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 p = x[i];
    const Vec3 bent{p.x * (1.0 + amount) + amount * p.y * p.y * 4.0,
                    p.y * (1.0 - 0.5 * amount) + amount * std::sin(7.0 * p.z) * 0.05,
                    p.z + amount * p.x * p.y * 3.0};
    x[i] = turn * bent;
  }
  return x;
}

std::vector<Vec3> forces_at(const SoftBodyModel& model, std::span<const Vec3> x) {
  std::vector<Vec3> f(model.node_count());
  native::add_elastic_forces(model, x, {}, f);
  return f;
}

class EachModel : public ::testing::TestWithParam<ElasticModel> {};

TEST_P(EachModel, RestStateIsStressFreeWithZeroEnergy) {
  const SoftBodyModel model = tet_box_model({0.2, 0.1, 0.1}, 4, GetParam(), 1e5, 0.3, 1000.0);
  const std::vector<Vec3> f = forces_at(model, model.rest_positions);
  for (const Vec3& fi : f) EXPECT_LT(norm(fi), 1e-9);
  EXPECT_NEAR(native::elastic_energy(model, model.rest_positions), 0.0, 1e-12);
}

TEST_P(EachModel, RigidMotionsCostNothing) {
  const SoftBodyModel model = tet_box_model({0.2, 0.1, 0.1}, 3, GetParam(), 1e5, 0.3, 1000.0);
  std::vector<Vec3> x = model.rest_positions;
  const Mat3 turn = rotation_from_euler_deg({70.0, 10.0, -120.0});
  for (Vec3& p : x) p = turn * p + Vec3{1.0, -2.0, 3.0};
  EXPECT_NEAR(native::elastic_energy(model, x), 0.0, 1e-9);
  for (const Vec3& fi : forces_at(model, x)) EXPECT_LT(norm(fi), 1e-7);
}

TEST_P(EachModel, ForcesAreTheNegativeGradientOfTheEnergy) {
  const SoftBodyModel model = tet_box_model({0.2, 0.1, 0.1}, 2, GetParam(), 1e5, 0.3, 1000.0);
  std::vector<Vec3> x = deformed(model, 0.15);
  const std::vector<Vec3> f = forces_at(model, x);
  const double h = 1e-7;
  double worst = 0.0;
  double scale = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const Vec3 step = c == 0 ? Vec3{h, 0, 0} : (c == 1 ? Vec3{0, h, 0} : Vec3{0, 0, h});
      const Vec3 keep = x[i];
      x[i] = keep + step;
      const double up = native::elastic_energy(model, x);
      x[i] = keep - step;
      const double down = native::elastic_energy(model, x);
      x[i] = keep;
      const double derivative = (up - down) / (2.0 * h);
      const double fc = c == 0 ? f[i].x : (c == 1 ? f[i].y : f[i].z);
      worst = std::max(worst, std::abs(fc + derivative));
      scale = std::max(scale, std::abs(fc));
    }
  }
  ASSERT_GT(scale, 1.0);
  EXPECT_LT(worst, 1e-6 * scale);
}

// K p against the central difference of the forces along p, at the rest shape (where R K0 Rᵀ is
// the corotated model's exact stiffness and the Neo-Hookean tangent is semi-definite).
TEST_P(EachModel, ElementStiffnessIsTheForceDerivativeAtRest) {
  SoftBodyModel model = tet_box_model({0.1, 0.1, 0.1}, 1, GetParam(), 1e5, 0.3, 1000.0);
  const std::vector<Vec3> rest = model.rest_positions;
  std::vector<Vec3> p(rest.size());
  test::UnitNoise noise(7);
  for (Vec3& pi : p) pi = Vec3{noise(), noise(), noise()};
  const double h = 1e-6;
  std::vector<Vec3> up = rest;
  std::vector<Vec3> down = rest;
  for (std::size_t i = 0; i < p.size(); ++i) {
    up[i] += p[i] * h;
    down[i] -= p[i] * h;
  }
  const std::vector<Vec3> fu = forces_at(model, up);
  const std::vector<Vec3> fd = forces_at(model, down);
  std::vector<Vec3> kp(rest.size());
  native::ElementMatrix k;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    native::element_stiffness(model, rest, t, k);
    for (int a = 0; a < 4; ++a) {
      for (int c = 0; c < 4; ++c) {
        const auto na = static_cast<std::size_t>(model.tets[t][static_cast<std::size_t>(a)]);
        const auto nc = static_cast<std::size_t>(model.tets[t][static_cast<std::size_t>(c)]);
        const Eigen::Vector3d v =
            k.block<3, 3>(3 * a, 3 * c) * Eigen::Vector3d{p[nc].x, p[nc].y, p[nc].z};
        kp[na] += Vec3{v.x(), v.y(), v.z()};
      }
    }
  }
  // The stable-step product is the same linearisation.
  std::vector<Vec3> product(rest.size());
  native::add_stiffness_product(model, rest, p, product);
  double worst = 0.0;
  double scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 numeric = (fu[i] - fd[i]) * (-1.0 / (2.0 * h));
    worst = std::max({worst, norm(numeric - kp[i]), norm(product[i] - kp[i])});
    scale = std::max(scale, norm(kp[i]));
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-5 * scale);
}

TEST_P(EachModel, ElementStiffnessIsPositiveSemiDefiniteEvenInverted) {
  const SoftBodyModel model = tet_box_model({0.1, 0.1, 0.1}, 1, GetParam(), 1e5, 0.3, 1000.0);
  std::vector<Vec3> x = deformed(model, 0.4);
  // Push the first tet's first corner through its opposite face.
  const Tet& tet = model.tets[0];
  const Vec3 centre = (x[tet[1]] + x[tet[2]] + x[tet[3]]) * (1.0 / 3.0);
  x[tet[0]] = centre + (centre - x[tet[0]]) * 0.5;
  ASSERT_LT(native::smallest_volume_ratio(model, x).min_volume_ratio, 0.0);
  native::ElementMatrix k;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    native::element_stiffness(model, x, t, k);
    ASSERT_TRUE(k.allFinite());
    EXPECT_LT((k - k.transpose()).norm(), 1e-9 * k.norm());
    const Eigen::SelfAdjointEigenSolver<native::ElementMatrix> solver(k);
    EXPECT_GT(solver.eigenvalues().minCoeff(), -1e-9 * solver.eigenvalues().maxCoeff());
  }
  for (const Vec3& f : forces_at(model, x)) EXPECT_TRUE(is_finite(f));
}

INSTANTIATE_TEST_SUITE_P(Fem, EachModel, ::testing::ValuesIn(kModels));

TEST(PolarRotation, IsAProperRotationForInvertedAndDegenerateGradients) {
  const Eigen::Matrix3d turn = [] {
    const Mat3 m = rotation_from_euler_deg({30.0, 40.0, 50.0});
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i) r.row(i) << m.rows[i].x, m.rows[i].y, m.rows[i].z;
    return r;
  }();
  const Eigen::Matrix3d stretch = Eigen::Vector3d{1.2, 0.9, 0.7}.asDiagonal();
  EXPECT_LT((native::polar_rotation(turn * stretch) - turn).norm(), 1e-12);
  // Inverted: a reflection in the stretch; R stays proper.
  const Eigen::Matrix3d inverted = turn * Eigen::Vector3d{1.2, 0.9, -0.3}.asDiagonal();
  const Eigen::Matrix3d r = native::polar_rotation(inverted);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((r - turn).norm(), 1e-12);
  // Flat and zero gradients: finite rotations.
  for (const Eigen::Matrix3d& f :
       {Eigen::Matrix3d(turn * Eigen::Vector3d{1.0, 1.0, 0.0}.asDiagonal()),
        Eigen::Matrix3d(Eigen::Matrix3d::Zero())}) {
    const Eigen::Matrix3d q = native::polar_rotation(f);
    ASSERT_TRUE(q.allFinite());
    EXPECT_NEAR(q.determinant(), 1.0, 1e-12);
  }
}

TEST(NeoHookean, LinearisesToTheLameParameters) {
  // Small uniaxial strain ε with free lateral faces: σ ≈ E ε; pure shear γ: τ ≈ μ γ.
  SoftBodyModel model =
      tet_box_model({0.1, 0.1, 0.1}, 1, ElasticModel::kNeoHookean, 2e5, 0.3, 1000.0);
  const double eps = 1e-6;
  Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
  shear(0, 1) = eps;
  shear(1, 0) = eps;
  const Eigen::Matrix3d p = native::first_piola_stress(model, shear);
  EXPECT_NEAR(p(0, 1) / (2.0 * eps), model.lame_mu, 1e-4 * model.lame_mu);
  Eigen::Matrix3d dilate = Eigen::Matrix3d::Identity() * (1.0 + eps);
  const Eigen::Matrix3d q = native::first_piola_stress(model, dilate);
  // σ_xx = (2μ + 3λ) ε for a uniform dilation.
  EXPECT_NEAR(q(0, 0) / eps, 2.0 * model.lame_mu + 3.0 * model.lame_lambda,
              1e-4 * model.lame_lambda);
  model.elastic_model = ElasticModel::kCorotated;
  const Eigen::Matrix3d c = native::first_piola_stress(model, dilate);
  EXPECT_NEAR(c(0, 0) / eps, 2.0 * model.lame_mu + 3.0 * model.lame_lambda,
              1e-4 * model.lame_lambda);
}

// --- The semi-implicit integrator with a tet body -------------------------------------------

Scene free_scene() {
  Scene scene = test::empty_scene();
  scene.simulation.integrator = Integrator::kSemiImplicitEuler;
  return scene;
}

TEST_P(EachModel, FreeSpinningBodyConservesMomentumSemiImplicit) {
  const SoftBodyModel model =
      tet_box_model({0.2, 0.1, 0.08}, 4, GetParam(), 2e4, 0.3, 1000.0, 0.002);
  const double dt = 0.5 * test::semi_implicit_stable_dt(model);
  auto sim = test::make_native(free_scene(), model);
  ASSERT_NE(sim, nullptr);
  // Spin about an axis off every principal axis, translate, and stretch a little.
  std::vector<Vec3> x = model.rest_positions;
  std::vector<Vec3> v(x.size());
  const Vec3 omega{1.0, 3.0, -2.0};
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Vec3{x[i].x * 1.05, x[i].y, x[i].z};
    v[i] = cross(omega, x[i]) + Vec3{0.3, -0.1, 0.2};
  }
  test::set_state(*sim, x, v);
  const Vec3 p0 = test::linear_momentum(*sim);
  const Vec3 l0 = test::angular_momentum(*sim);
  const double p_scale = test::momentum_scale(*sim);
  const double l_scale = test::angular_momentum_scale(*sim);
  for (int n = 0; n < 400; ++n) ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
  EXPECT_LT(norm(test::linear_momentum(*sim) - p0), 1e-12 * p_scale);
  // Angular momentum about the origin: the centre of mass moves, so compare Σ x × m v itself.
  EXPECT_LT(norm(test::angular_momentum(*sim) - l0), 1e-10 * l_scale);
}

// RK4 evaluates the same forces at its stages: linear momentum to round-off, and its slight
// numerical damping keeps the energy from growing.
TEST_P(EachModel, Rk4KeepsLinearMomentumAndDoesNotGainEnergy) {
  const SoftBodyModel model = tet_box_model({0.2, 0.1, 0.1}, 3, GetParam(), 2e4, 0.3, 1000.0);
  Scene scene = free_scene();
  scene.simulation.integrator = Integrator::kRk4;
  auto sim = test::make_native(scene, model);
  ASSERT_NE(sim, nullptr);
  std::vector<Vec3> x = model.rest_positions;
  std::vector<Vec3> v(x.size(), Vec3{0.2, 0.0, -0.1});
  for (Vec3& p : x) p = Vec3{p.x * 1.06, p.y, p.z};
  test::set_state(*sim, x, v);
  const Vec3 p0 = test::linear_momentum(*sim);
  const double e0 = test::total_energy(*sim);
  const double dt = 0.5 * test::semi_implicit_stable_dt(model);
  for (int n = 0; n < 1000; ++n) ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
  EXPECT_LT(norm(test::linear_momentum(*sim) - p0), 1e-12 * test::momentum_scale(*sim));
  EXPECT_LT(test::total_energy(*sim), e0 * (1.0 + 1e-6));
  EXPECT_GT(test::total_energy(*sim), 0.5 * e0);
}

TEST_P(EachModel, EnergyStaysBoundedWithoutDamping) {
  const SoftBodyModel model = tet_box_model({0.2, 0.1, 0.1}, 4, GetParam(), 2e4, 0.3, 1000.0);
  const double dt = 0.25 * test::semi_implicit_stable_dt(model);
  auto sim = test::make_native(free_scene(), model);
  ASSERT_NE(sim, nullptr);
  std::vector<Vec3> x = model.rest_positions;
  for (Vec3& p : x) p = Vec3{p.x * 1.08, p.y * 0.97, p.z};
  test::set_state(*sim, x, std::vector<Vec3>(x.size()));
  const double e0 = test::total_energy(*sim);
  ASSERT_GT(e0, 0.0);
  // The envelope of the first and the second half of the run.
  std::array<double, 2> low{e0, e0};
  std::array<double, 2> high{e0, e0};
  constexpr int kSteps = 3000;
  for (int n = 0; n < kSteps; ++n) {
    ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
    const double e = test::total_energy(*sim);
    const std::size_t half = n < kSteps / 2 ? 0 : 1;
    low[half] = std::min(low[half], e);
    high[half] = std::max(high[half], e);
  }
  // Symplectic Euler's energy oscillates by O(ω dt) around a conserved shadow energy (measured:
  // within 7% of the start at a quarter of the stable step) and does not drift: the second half's
  // envelope is inside the first half's to 1% of the start.
  EXPECT_LT(std::max(high[0], high[1]), 1.1 * e0);
  EXPECT_GT(std::min(low[0], low[1]), 0.9 * e0);
  EXPECT_LT(high[1], high[0] + 0.01 * e0);
  EXPECT_GT(low[1], low[0] - 0.01 * e0);
}

TEST_P(EachModel, AnInvertedElementIsAStatusNotANan) {
  const SoftBodyModel model = tet_box_model({0.1, 0.1, 0.1}, 2, GetParam(), 1e5, 0.3, 1000.0);
  auto sim = test::make_native(free_scene(), model);
  ASSERT_NE(sim, nullptr);
  // One corner pushed fast through its opposite face: the step ends with that element inverted.
  std::vector<Vec3> v(model.node_count());
  const Tet& tet = model.tets[5];
  const Vec3 centre =
      (model.rest_positions[tet[1]] + model.rest_positions[tet[2]] + model.rest_positions[tet[3]]) *
      (1.0 / 3.0);
  v[tet[0]] = (centre - model.rest_positions[tet[0]]) * 3000.0;
  test::set_state(*sim, model.rest_positions, v);
  const SimStatus& status = sim->step(1e-3);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.quantity, "element_volume_ratio") << status.message;
  EXPECT_LE(status.value, 0.0);
  for (const Vec3& p : sim->positions()) EXPECT_TRUE(is_finite(p));
}

// The stable-step estimate (power iterations on M⁻¹K of the elements) against measured blow-up:
// 0.9 of it runs, 1.2 of it diverges within a few hundred steps (the guard stops it).
TEST_P(EachModel, StableStepEstimateSeparatesStableFromDivergent) {
  const SoftBodyModel model = tet_box_model({0.2, 0.1, 0.1}, 4, GetParam(), 1e5, 0.3, 1000.0);
  const double estimate = test::semi_implicit_stable_dt(model);
  // Below the CFL-like bound h/c of the smallest cell (the lumped-mass limit is tighter).
  const double wave_speed = std::sqrt((model.lame_lambda + 2.0 * model.lame_mu) / 1000.0);
  EXPECT_LT(estimate, 0.05 / wave_speed);
  const auto run = [&](double dt) {
    auto sim = test::make_native(free_scene(), model);
    std::vector<Vec3> x = model.rest_positions;
    test::UnitNoise noise(3);
    for (Vec3& p : x) p += Vec3{noise(), noise(), noise()} * 1e-5;
    test::set_state(*sim, x, std::vector<Vec3>(x.size()));
    for (int n = 0; n < 1500; ++n) {
      if (!sim->step(dt).ok()) return false;
    }
    return test::total_energy(*sim) < 1.0;
  };
  EXPECT_TRUE(run(0.9 * estimate));
  EXPECT_FALSE(run(1.2 * estimate));
}

TEST(NeoHookean, LargeCompressionStaysFinite) {
  const SoftBodyModel model =
      tet_box_model({0.1, 0.1, 0.1}, 3, ElasticModel::kNeoHookean, 1e5, 0.45, 1000.0, 0.001);
  auto sim = test::make_native(free_scene(), model);
  ASSERT_NE(sim, nullptr);
  std::vector<Vec3> x = model.rest_positions;
  for (Vec3& p : x) p = Vec3{p.x, p.y * 0.15, p.z};  // J = 0.15 in every element
  test::set_state(*sim, x, std::vector<Vec3>(x.size()));
  const double dt = 0.1 * test::semi_implicit_stable_dt(model);
  double min_ratio = 1.0;
  for (int n = 0; n < 300; ++n) {
    ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
    min_ratio = std::min(min_ratio,
                         native::smallest_volume_ratio(model, sim->positions()).min_volume_ratio);
  }
  for (const Vec3& p : sim->positions()) ASSERT_TRUE(is_finite(p));
  EXPECT_GT(min_ratio, 0.0);
  // It springs back: the height recovers towards the rest shape's.
  double top = -1.0;
  for (const Vec3& p : sim->positions()) top = std::max(top, p.y);
  EXPECT_GT(top, 0.5 * 0.15 * 0.05);
}

}  // namespace
}  // namespace softplan
