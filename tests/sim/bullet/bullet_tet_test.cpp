// The Bullet backend's tetrahedral body: the E, ν mapping (tet-edge links plus a per-tet volume
// force), snapshots, warnings and the element reading. The block and the cantilever against
// their analytic values, on both backends, are in tet_parity_test.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "geometry/tet_generators.hpp"
#include "sim/bullet/bullet_parameters.hpp"
#include "sim/bullet/bullet_simulator.hpp"
#include "sim/bullet/tet_scenes.hpp"
#include "sim/element_strain.hpp"
#include "sim/material_monitor.hpp"

namespace softplan {
namespace {

using testing::tet_box_scene;
using testing::tet_model_for;

std::unique_ptr<Simulator> make_tet_bullet(const Scene& scene, SoftBodyModel model) {
  Result<std::unique_ptr<Simulator>> made = make_bullet_simulator(scene, std::move(model));
  EXPECT_TRUE(made.ok());
  return made.ok() ? std::move(made).value() : nullptr;
}

bool has_warning(const std::vector<Diagnostic>& diagnostics, const std::string& part) {
  return std::any_of(diagnostics.begin(), diagnostics.end(), [&](const Diagnostic& d) {
    return d.message.find(part) != std::string::npos;
  });
}

TEST(BulletTetParameters, OneLinkPerUniqueTetEdgeWithVanGelderStiffness) {
  Scene scene = tet_box_scene({0.1, 0.1, 0.1}, 1, 1e5, 0.3, 1000.0);
  const SoftBodyModel model = tet_model_for(scene);
  const std::vector<Spring> links = bullet::tet_edge_springs(model);
  // One Kuhn cube: 12 edges, 6 face diagonals, 1 body diagonal.
  ASSERT_EQ(links.size(), 19U);
  double body_diagonal = 0.0;
  for (const Spring& s : links) {
    EXPECT_LT(s.i, s.j);
    if (std::fabs(s.rest_length - 0.1 * std::sqrt(3.0)) < 1e-12) body_diagonal = s.stiffness;
  }
  // Every one of the six tets holds the main diagonal: k = E · (0.1³) / (3 · 0.1²).
  EXPECT_NEAR(body_diagonal, 1e5 * 1e-3 / 3e-2, 1e-9);
}

// Bullet divides by each link's kLST: links between two pinned nodes (the cantilever's root face)
// must still have a positive one; the others follow their stiffness.
TEST(BulletTetParameters, EveryLinkHasAPositiveStiffness) {
  Scene scene = testing::cantilever_scene(0.3, 0.05, 12, 5e6, 1000.0);
  scene.simulation.dt = 1e-4;  // at the default 1 ms, E 5 MPa needs more than 64 iterations
  const SoftBodyModel model = testing::cantilever_model(scene);
  const bullet::BulletParameters p = bullet::map_parameters(scene.simulation, model);
  ASSERT_EQ(p.tet_link_stiffness.size(), p.tet_links.size());
  int between_pinned = 0;
  for (std::size_t e = 0; e < p.tet_links.size(); ++e) {
    EXPECT_GT(p.tet_link_stiffness[e], 0.0);
    EXPECT_LE(p.tet_link_stiffness[e], bullet::kMaxLinkStiffness);
    const Spring& s = p.tet_links[e];
    if (model.pinned[static_cast<std::size_t>(s.i)] != 0 &&
        model.pinned[static_cast<std::size_t>(s.j)] != 0)
      ++between_pinned;
  }
  EXPECT_GT(between_pinned, 0);
  EXPECT_EQ(p.pressure, 0.0);
  EXPECT_FALSE(p.links.saturated);
  scene.simulation.dt = 1e-3;
  EXPECT_TRUE(bullet::map_parameters(scene.simulation, model).links.saturated);
}

TEST(BulletTetParameters, FittedSplitGivesTheAskedPoissonRatio) {
  for (const double nu : {0.3, 0.45}) {
    Scene scene = tet_box_scene({0.1, 0.1, 0.1}, 4, 1e5, nu, 1000.0);
    const SoftBodyModel model = tet_model_for(scene);
    const bullet::TetElasticSplit split =
        bullet::tet_elastic_split(model, bullet::tet_edge_springs(model));
    EXPECT_NEAR(split.poisson_reached, nu, 1e-6);
    EXPECT_GT(split.volume_stiffness, 0.0);
  }
  // A lattice's links alone have ν ≈ 0.03: a smaller ν keeps E and adds no volume force.
  Scene scene = tet_box_scene({0.1, 0.1, 0.1}, 4, 1e5, 0.0, 1000.0);
  const SoftBodyModel model = tet_model_for(scene);
  const bullet::TetElasticSplit split =
      bullet::tet_elastic_split(model, bullet::tet_edge_springs(model));
  EXPECT_EQ(split.volume_stiffness, 0.0);
  EXPECT_GT(split.poisson_reached, 0.01);
  EXPECT_LT(split.poisson_reached, 0.05);
}

TEST(BulletTetBody, SnapshotRestoresBitExactly) {
  Scene scene = testing::plate_block_scene(0.1, 3, 1e5, 0.3, 1000.0);
  scene.world.gravity = {0, -9.81, 0};
  const SoftBodyModel model = tet_model_for(scene);
  const std::vector<Vec3> top = testing::face_traction(model, 1, -2e3, 1);
  auto sim = make_tet_bullet(scene, model);
  ASSERT_TRUE(sim);
  ASSERT_TRUE(testing::run_with_forces(*sim, top, scene.simulation.dt, 0.05));
  const SimSnapshot snap = sim->snapshot();
  ASSERT_TRUE(testing::run_with_forces(*sim, top, scene.simulation.dt, 0.05));
  const std::vector<Vec3> first(sim->positions().begin(), sim->positions().end());
  ASSERT_TRUE(sim->restore(snap).ok());
  ASSERT_TRUE(testing::run_with_forces(*sim, top, scene.simulation.dt, 0.05));
  ASSERT_EQ(first.size(), sim->positions().size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].x, sim->positions()[i].x);
    EXPECT_EQ(first[i].y, sim->positions()[i].y);
    EXPECT_EQ(first[i].z, sim->positions()[i].z);
  }
}

TEST(BulletTetBody, ReadsItsElementsLikeEveryBackend) {
  Scene scene = testing::plate_block_scene(0.1, 3, 1e5, 0.3, 1000.0);
  const SoftBodyModel model = tet_model_for(scene);
  const std::vector<Vec3> top = testing::face_traction(model, 1, -2e3, 1);
  auto sim = make_tet_bullet(scene, model);
  ASSERT_TRUE(sim);
  ASSERT_TRUE(testing::run_with_forces(*sim, top, scene.simulation.dt, 0.2));
  const MaterialReading* reading = sim->material_reading();
  ASSERT_NE(reading, nullptr);
  const ElementReading direct = measure_elements(sim->model(), sim->positions());
  EXPECT_EQ(reading->max_principal_strain, direct.max_principal_strain);
  EXPECT_EQ(reading->worst_element, direct.worst_element);
  EXPECT_EQ(reading->min_element_volume_ratio, direct.min_volume_ratio);
  // Squeezed by 2%: the elements are strained and have lost volume.
  EXPECT_GT(reading->max_principal_strain, 0.01);
  EXPECT_LT(reading->min_element_volume_ratio, 1.0);
  EXPECT_EQ(sim->last_stats().pressure, 0.0);
}

TEST(BulletTetBody, StatesItsLimitsAsWarnings) {
  Scene scene = tet_box_scene({0.1, 0.1, 0.1}, 4, 1e5, 0.45, 1000.0);
  scene.simulation.dt = 1e-3;  // too long a step for the volume force ν 0.45 needs
  scene.body.material->model = ElasticModel::kNeoHookean;
  Result<std::unique_ptr<Simulator>> made = make_bullet_simulator(scene, tet_model_for(scene));
  ASSERT_TRUE(made.ok());
  EXPECT_TRUE(has_warning(made.diagnostics(), "is capped at"));
  EXPECT_TRUE(has_warning(made.diagnostics(), "neo_hookean"));
  EXPECT_TRUE(has_warning(made.diagnostics(), "links along its tet edges"));
  EXPECT_FALSE(has_warning(made.diagnostics(), "a volume force can only raise it"));

  Scene low = tet_box_scene({0.1, 0.1, 0.1}, 4, 1e5, 0.0, 1000.0);
  low.simulation.dt = 2.5e-4;
  Result<std::unique_ptr<Simulator>> soft = make_bullet_simulator(low, tet_model_for(low));
  ASSERT_TRUE(soft.ok());
  EXPECT_TRUE(has_warning(soft.diagnostics(), "a volume force can only raise it"));
  EXPECT_FALSE(has_warning(soft.diagnostics(), "is capped at"));
}

}  // namespace
}  // namespace softplan
