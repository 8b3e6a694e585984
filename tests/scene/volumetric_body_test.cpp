// A volumetric body in the scene file: the tetrahedral mesh types, `body.material` and the
// element limits: what each reads into BodySettings (counts, centring, the surface over the same
// vertices, the mass from the density), the start-placement checks on its surface, and each
// refusal with its key (the messages and locations are pinned by bad/cases.txt).

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "geometry/measures.hpp"
#include "geometry/tet_generators.hpp"
#include "geometry/tet_topology.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

Result<Scene> load(const std::string& text) {
  return load_scene_from_string(text, "volumetric.yaml");
}

std::vector<Diagnostic> errors_of(const Result<Scene>& r) {
  std::vector<Diagnostic> out;
  for (const Diagnostic& d : r.diagnostics())
    if (d.severity == Severity::kError) out.push_back(d);
  return out;
}

Diagnostic only_error(const std::string& text) {
  const Result<Scene> r = load(text);
  EXPECT_FALSE(r.ok());
  const std::vector<Diagnostic> errors = errors_of(r);
  EXPECT_EQ(errors.size(), 1U);
  return errors.empty() ? Diagnostic{} : errors.front();
}

const std::string kWorld = "softplan: 1\nworld: {bounds: {min: [-2, -1, -1], max: [2, 1, 1]}}\n";

TEST(VolumetricBody, TetBoxReadsTheLatticeCentredWithItsSurfaceAndMaterial) {
  const Result<Scene> r = load(kWorld +
                               "body:\n"
                               "  position: [0.5, 0.1, 0]\n"
                               "  mesh: {type: tet_box, size: [0.4, 0.2, 0.2], resolution: 4}\n"
                               "  material: {model: neo_hookean, youngs_modulus: 3.0e4,\n"
                               "             poisson_ratio: 0.45, density: 800, damping: 0.01}\n"
                               "  friction: 0.2\n");
  ASSERT_TRUE(r.ok()) << r.diagnostics().front().to_string();
  const BodySettings& b = r->body;
  EXPECT_EQ(b.mesh_kind, BodyMeshKind::kTetBox);
  // 4 × 2 × 2 cells (resolution along the longest side), six tets each.
  EXPECT_EQ(b.tet_mesh.tets.size(), 6U * 4 * 2 * 2);
  EXPECT_EQ(b.tet_mesh.vertices.size(), 5U * 3 * 3);
  EXPECT_EQ(b.tet_resolution, 4);
  EXPECT_EQ(b.tet_size.x, 0.4);
  // The surface is over the same vertices: two triangles per boundary square.
  EXPECT_EQ(b.mesh.vertices.size(), b.tet_mesh.vertices.size());
  EXPECT_EQ(b.mesh.faces.size(), 2U * 2 * (4 * 2 + 4 * 2 + 2 * 2));
  const Vec3 c = vertex_centroid(b.tet_mesh.vertices);
  EXPECT_NEAR(norm(c), 0.0, 1e-12);
  EXPECT_NEAR(signed_volume(b.mesh.vertices, b.mesh.faces), 0.4 * 0.2 * 0.2, 1e-12);
  EXPECT_NEAR(tet_mesh_volume(b.tet_mesh), 0.4 * 0.2 * 0.2, 1e-12);
  ASSERT_TRUE(b.material.has_value());
  EXPECT_EQ(b.material->model, ElasticModel::kNeoHookean);
  EXPECT_EQ(b.material->youngs_modulus, 3.0e4);
  EXPECT_EQ(b.material->poisson_ratio, 0.45);
  EXPECT_EQ(b.material->density, 800.0);
  EXPECT_EQ(b.material->damping, 0.01);
  EXPECT_NEAR(b.mass, 800.0 * 0.4 * 0.2 * 0.2, 1e-12);
  EXPECT_EQ(b.friction, 0.2);
  EXPECT_EQ(b.position.x, 0.5);
}

TEST(VolumetricBody, MaterialDefaultsAndTetBall) {
  const Result<Scene> r =
      load(kWorld + "body: {mesh: {type: tet_ball, radius: 0.3, level: 1}, material: {}}\n");
  ASSERT_TRUE(r.ok()) << r.diagnostics().front().to_string();
  const BodySettings& b = r->body;
  EXPECT_EQ(b.mesh_kind, BodyMeshKind::kTetBall);
  EXPECT_EQ(b.tet_level, 1);
  EXPECT_EQ(b.radius, 0.3);
  const TetMesh expected = make_tet_ball(0.3, 1);
  EXPECT_EQ(b.tet_mesh.tets.size(), expected.tets.size());
  EXPECT_EQ(b.tet_mesh.vertices.size(), expected.vertices.size());
  EXPECT_NEAR(norm(vertex_centroid(b.tet_mesh.vertices)), 0.0, 1e-12);
  EXPECT_EQ(b.mesh.faces.size(), tet_boundary(b.tet_mesh).faces.size());
  const MaterialSettings defaults;
  ASSERT_TRUE(b.material.has_value());
  EXPECT_EQ(b.material->model, defaults.model);
  EXPECT_EQ(b.material->youngs_modulus, defaults.youngs_modulus);
  EXPECT_EQ(b.material->poisson_ratio, defaults.poisson_ratio);
  EXPECT_EQ(b.material->density, defaults.density);
  EXPECT_EQ(b.material->damping, defaults.damping);
}

TEST(VolumetricBody, PressureBodyHasNoMaterialOrTets) {
  const Result<Scene> r = load(kWorld + "body: {mesh: {type: icosphere, level: 1}}\n");
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->body.material.has_value());
  EXPECT_TRUE(r->body.tet_mesh.tets.empty());
}

TEST(VolumetricBody, ElementLimitsAreReadWithDefaults) {
  const Result<Scene> r =
      load(kWorld + "constraints: {max_principal_strain: 0.25, min_element_volume_ratio: 0.4}\n");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->constraints.max_principal_strain, 0.25);
  EXPECT_EQ(r->constraints.min_element_volume_ratio, 0.4);
  const Result<Scene> d = load(kWorld);
  ASSERT_TRUE(d.ok());
  const ConstraintSettings defaults;
  EXPECT_EQ(d->constraints.max_principal_strain, defaults.max_principal_strain);
  EXPECT_EQ(d->constraints.min_element_volume_ratio, defaults.min_element_volume_ratio);
}

TEST(VolumetricBody, RefusalsNameTheirKeys) {
  const std::string tet_box = "mesh: {type: tet_box, size: [0.2, 0.2, 0.2], resolution: 2}";
  EXPECT_EQ(only_error(kWorld + "body: {" + tet_box + "}\n").key, "body.material");
  const Diagnostic mass = only_error(kWorld + "body: {" + tet_box + ", material: {}, mass: 1}\n");
  EXPECT_EQ(mass.key, "body.mass");
  EXPECT_NE(mass.message.find("mass comes from material.density"), std::string::npos);
  for (const std::string key : {"stiffness", "damping", "bending_stiffness", "gas_amount"}) {
    const Diagnostic d =
        only_error(kWorld + "body: {" + tet_box + ", material: {}, " + key + ": 1}\n");
    EXPECT_EQ(d.key, "body." + key);
    EXPECT_NE(d.message.find("not of a volumetric one"), std::string::npos) << d.message;
  }
  EXPECT_EQ(only_error(kWorld + "body: {mesh: {type: ellipsoid}, material: {}}\n").key,
            "body.material");
  EXPECT_EQ(only_error(kWorld + "body: {" + tet_box + ", material: {poisson_ratio: 0.5}}\n").key,
            "body.material.poisson_ratio");
  EXPECT_EQ(only_error(kWorld + "body: {" + tet_box + ", material: {poisson_ratio: -0.01}}\n").key,
            "body.material.poisson_ratio");
  EXPECT_TRUE(load(kWorld + "body: {" + tet_box + ", material: {poisson_ratio: 0.0}}\n").ok());
  EXPECT_EQ(only_error(kWorld + "body: {" + tet_box + ", material: {youngs_modulus: 0}}\n").key,
            "body.material.youngs_modulus");
  EXPECT_EQ(
      only_error(kWorld + "soft_obstacles: [{name: s, position: [1, 0, 0], " + tet_box + "}]\n")
          .key,
      "soft_obstacles[0].mesh.type");
  EXPECT_EQ(only_error(kWorld + "constraints: {min_element_volume_ratio: 0}\n").key,
            "constraints.min_element_volume_ratio");
}

// The surface is what the start-placement checks test: outside the bounds, overlapping a soft
// obstacle at the start (the checks a pressure body gets).
TEST(VolumetricBody, PlacementChecksTestItsSurface) {
  const std::string body =
      "body:\n  mesh: {type: tet_box, size: [0.4, 0.4, 0.4], resolution: 2}\n  material: {}\n";
  EXPECT_TRUE(load(kWorld + body + "  position: [0, 0, 0]\n").ok());
  EXPECT_EQ(only_error(kWorld + body + "  position: [1.9, 0, 0]\n").key, "body.position");
  const std::string soft =
      "soft_obstacles: [{name: blob, position: [0.3, 0, 0], mesh: {type: icosphere, level: 1, "
      "radius: 0.2}}]\n";
  const Diagnostic overlap = only_error(kWorld + body + "  position: [0, 0, 0]\n" + soft);
  EXPECT_NE(overlap.message.find("overlaps the body at its start"), std::string::npos)
      << overlap.message;
  EXPECT_TRUE(load(kWorld + body + "  position: [-0.5, 0, 0]\n" + soft).ok());
}

}  // namespace
}  // namespace softplan
