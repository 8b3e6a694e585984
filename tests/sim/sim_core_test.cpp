// The backend-independent model builder and material monitor.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "geometry/measures.hpp"
#include "sim_test_support.hpp"

namespace softplan::test {
namespace {

TEST(SoftBodyModel, IcosphereCountsMassesAndVolume) {
  Scene scene = empty_scene();
  scene.body.mass = 2.0;
  scene.body.bending_stiffness = 5.0;
  const SoftBodyModel model = icosphere_model(scene, 2, 1.0, {1.0, 2.0, 3.0});
  const std::size_t v = model.node_count();
  ASSERT_EQ(v, 162U);
  EXPECT_EQ(model.faces.size(), 2 * v - 4);                       // Euler: F = 2V − 4
  EXPECT_EQ(model.springs.size(), 3 * v - 6);                     // E = 3V − 6
  EXPECT_EQ(model.bending_springs.size(), model.springs.size());  // every edge is interior
  double mass = 0.0;
  for (std::size_t i = 0; i < v; ++i) {
    mass += model.masses[i];
    EXPECT_DOUBLE_EQ(model.masses[i] * model.inverse_masses[i], 1.0);
  }
  EXPECT_NEAR(mass, 2.0, 1e-12);
  EXPECT_NEAR(model.total_mass, 2.0, 1e-12);
  int valence5 = 0;
  for (const std::int32_t c : model.incident_face_count) valence5 += c == 5 ? 1 : 0;
  EXPECT_EQ(valence5, 12);
  EXPECT_NEAR(model.rest_volume, signed_volume(model.rest_positions, model.faces), 1e-15);
  EXPECT_LT(model.rest_volume, 4.0 / 3.0 * std::numbers::pi);  // inscribed polyhedron
  EXPECT_GT(model.rest_volume, 0.95 * 4.0 / 3.0 * std::numbers::pi);
  EXPECT_NEAR(model.bounding_radius, 1.0, 1e-12);
  for (const Spring& s : model.springs) {
    EXPECT_NEAR(s.rest_length, norm(model.rest_positions[s.i] - model.rest_positions[s.j]), 0.0);
    EXPECT_EQ(s.stiffness, scene.body.stiffness);
  }
}

TEST(SoftBodyModel, FromSceneMovesTheBodyAndRejectsBadInput) {
  Scene scene = empty_scene();
  scene.body.mesh = make_icosphere(1, 0.5);
  scene.body.position = {0.0, 2.0, 0.0};
  Result<SoftBodyModel> model = build_soft_body_model(scene);
  ASSERT_TRUE(model.ok());
  EXPECT_NEAR(mass_centroid(model.value(), model->rest_positions).y, 2.0, 1e-12);
  scene.body.mass = 0.0;
  Result<SoftBodyModel> bad = build_soft_body_model(scene);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.diagnostics().front().key, "body.mass");
}

TEST(MaterialMonitor, UniformScalingGivesStrainAndVolumeRatio) {
  const Scene scene = empty_scene();
  const SoftBodyModel model = icosphere_model(scene, 2, 1.0);
  std::vector<Vec3> x = model.rest_positions;
  MaterialReading rest = measure_material(model, x);
  EXPECT_NEAR(rest.max_spring_strain, 0.0, 1e-15);
  EXPECT_NEAR(rest.volume_ratio, 1.0, 1e-15);
  for (Vec3& p : x) p *= 1.1;
  const MaterialReading scaled = measure_material(model, x);
  EXPECT_NEAR(scaled.max_spring_strain, 0.1, 1e-12);
  EXPECT_NEAR(scaled.volume_ratio, 1.331, 1e-12);
  // One spring stretched to twice its length is the worst one.
  x = model.rest_positions;
  const Spring& s = model.springs[10];
  x[s.i] = x[s.j] + (x[s.i] - x[s.j]) * 2.0;
  const MaterialReading local = measure_material(model, x);
  EXPECT_NEAR(local.max_spring_strain, 1.0, 1e-12);
  EXPECT_EQ(local.worst_spring, 10);
  const MaterialLimits limits{0.5, 0.5};
  EXPECT_EQ(check_material(local, limits), MaterialViolation::kSpringStrain);
  EXPECT_EQ(check_material(scaled, limits), MaterialViolation::kNone);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = model.rest_positions[i] * 0.7;  // V/V0 0.343
  EXPECT_EQ(check_material(measure_material(model, x), limits), MaterialViolation::kVolumeLoss);
}

TEST(MaterialMonitor, BoundingEllipsoidVolumeIsBlindToADent) {
  Scene scene = empty_scene();
  scene.body.volume_method = VolumeMethod::kBoundingEllipsoid;
  const SoftBodyModel model = icosphere_model(scene, 3, 1.0);
  std::vector<Vec3> x = model.rest_positions;
  // Push the upper cap in: the exact volume drops, the bounding ellipsoid cannot see it while
  // the bounding box stays the same.
  for (Vec3& p : x) {
    if (p.y > 0.6 && std::abs(p.x) < 0.5 && std::abs(p.z) < 0.5) p.y = 0.6 - (p.y - 0.6);
  }
  const double exact_ratio =
      signed_volume(x, model.faces) / signed_volume(model.rest_positions, model.faces);
  const MaterialReading reading = measure_material(model, x);
  EXPECT_LT(exact_ratio, 0.98);
  EXPECT_GT(reading.volume_ratio, exact_ratio + 0.01);
}

}  // namespace
}  // namespace softplan::test
