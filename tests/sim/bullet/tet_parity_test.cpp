// The volumetric checks on both backends: the block squeezed on a frictionless plate and the
// cantilever under its own weight, each backend against the analytic value and against the other
// (native: co-rotational FEM, semi-implicit and implicit; Bullet: tet-edge links plus the volume
// force). docs/backends.md, "Volumetric bodies on Bullet", has the figures.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "sim/bullet/bullet_simulator.hpp"
#include "sim/bullet/tet_scenes.hpp"
#include "sim/native/native_factory.hpp"

namespace softplan {
namespace {

std::unique_ptr<Simulator> make_backend(bool bullet, const Scene& scene, SoftBodyModel model) {
  Result<std::unique_ptr<Simulator>> made = bullet ? make_bullet_simulator(scene, std::move(model))
                                                   : make_native_simulator(scene, std::move(model));
  EXPECT_TRUE(made.ok());
  return made.ok() ? std::move(made).value() : nullptr;
}

struct BlockResult {
  double youngs_ratio = 0.0;  // measured E / E
  double poisson = 0.0;       // measured ν
};

// The native implicit integrator steps the same scenes 4× (block) and 10× (cantilever) longer.
constexpr Integrator kImplicit = Integrator::kImplicitEuler;
constexpr Integrator kSemiImplicit = Integrator::kSemiImplicitEuler;

BlockResult squeeze_block(bool bullet, double nu, Integrator integrator = kSemiImplicit) {
  const double e = 1e5;
  Scene scene = testing::plate_block_scene(0.1, 4, e, nu, 1000.0);
  scene.simulation.integrator = integrator;
  scene.simulation.dt = integrator == kImplicit ? 1e-3 : 2.5e-4;
  const SoftBodyModel model = testing::tet_model_for(scene);
  const double stress = -0.02 * e;
  const std::vector<Vec3> top = testing::face_traction(model, 1, stress, 1);
  auto sim = make_backend(bullet, scene, model);
  if (!sim || !testing::run_with_forces(*sim, top, scene.simulation.dt, 0.5)) return {};
  const testing::BlockStrain s = testing::block_strain(sim->model(), sim->positions(), 1, 0);
  return {stress / s.axial / e, -s.lateral / s.axial};
}

double cantilever_ratio(bool bullet, Integrator integrator = kSemiImplicit) {
  const double length = 0.3;
  const double height = 0.05;
  const double e = 5e6;
  Scene scene = testing::cantilever_scene(length, height, 12, e, 1000.0);
  scene.simulation.integrator = integrator;
  scene.simulation.dt = integrator == kImplicit ? 1e-3 : 1e-4;
  auto sim = make_backend(bullet, scene, testing::cantilever_model(scene));
  if (!sim || !testing::run_with_forces(*sim, {}, scene.simulation.dt, 0.6)) return 0.0;
  // The pinned root stays where it was.
  for (const std::int32_t i : testing::face_nodes(sim->model(), 0, false)) {
    EXPECT_EQ(sim->positions()[static_cast<std::size_t>(i)].y,
              sim->model().rest_positions[static_cast<std::size_t>(i)].y);
  }
  return testing::tip_deflection(sim->model(), sim->positions()) /
         testing::euler_bernoulli_tip(length, height, e, 1000.0, 9.81);
}

// 2% uniaxial compression of a 0.1 m cube (E 100 kPa, 4 cells) on a frictionless plate, settled
// by drag, dt 1/4000 s. Measured: native E/E 1.0000 and ν 0.3000 / 0.4500 (co-rotational linear
// tets are exact under a uniform strain); Bullet E/E 1.012 and ν 0.293 (asked 0.3), 1.035 and
// 0.455 (asked 0.45): the PBD calibration's few per cent on E, the volume force's fit on ν.
TEST(TetParity, BlockOnPlate) {
  for (const double nu : {0.3, 0.45}) {
    const BlockResult native = squeeze_block(false, nu);
    const BlockResult bullet = squeeze_block(true, nu);
    EXPECT_NEAR(native.youngs_ratio, 1.0, 0.01) << "ν " << nu;
    EXPECT_NEAR(native.poisson, nu, 0.005) << "ν " << nu;
    EXPECT_NEAR(bullet.youngs_ratio, 1.0, 0.05) << "ν " << nu;
    EXPECT_NEAR(bullet.poisson, nu, 0.02) << "ν " << nu;
    EXPECT_NEAR(bullet.youngs_ratio / native.youngs_ratio, 1.0, 0.05) << "ν " << nu;
    EXPECT_NEAR(bullet.poisson - native.poisson, 0.0, 0.02) << "ν " << nu;
    const BlockResult implicit = squeeze_block(false, nu, kImplicit);
    std::printf("block nu %.2f: native %.4f %.4f implicit %.4f %.4f bullet %.4f %.4f\n", nu,
                native.youngs_ratio, native.poisson, implicit.youngs_ratio, implicit.poisson,
                bullet.youngs_ratio, bullet.poisson);
    EXPECT_NEAR(implicit.youngs_ratio, 1.0, 0.01) << "ν " << nu;
    EXPECT_NEAR(implicit.poisson, nu, 0.005) << "ν " << nu;
  }
}

// A 0.3 m cantilever, 0.05 m square (12 cells along, 2 across), E 5 MPa, ν 0.3, under its own
// weight, dt 1/10000 s (native's stable step; Bullet's volume force uncapped): Euler–Bernoulli
// gives 9.5 mm at the tip. Linear tets two cells thick lock in bending on both backends: measured
// native 0.521 and Bullet 0.632 of it (Bullet/native 1.21; its links bend more freely than the
// elements they stand for). Mesh refinement converging is the native FEM tests' check.
TEST(TetParity, Cantilever) {
  const double native = cantilever_ratio(false);
  const double bullet = cantilever_ratio(true);
  EXPECT_NEAR(native, 0.52, 0.03);
  EXPECT_NEAR(bullet, 0.63, 0.03);
  EXPECT_LT(native, 1.0);  // a stiff element never sags more than the beam theory
  EXPECT_NEAR(bullet / native, 1.2, 0.1);
  const double implicit = cantilever_ratio(false, kImplicit);
  std::printf("cantilever: native %.4f implicit %.4f bullet %.4f\n", native, implicit, bullet);
  EXPECT_NEAR(implicit, native, 0.01);
}

}  // namespace
}  // namespace softplan
