#pragma once
// Scenes and models for the Bullet backend's tests: small icospheres (162 / 642 nodes), built
// with the shared SoftBodyModel builder, so that each test runs in well under a second.

#include <cmath>
#include <memory>
#include <utility>

#include "geometry/generators.hpp"
#include "sim/bullet/bullet_simulator.hpp"
#include "sim/material_monitor.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::testing {

// A scene with no obstacles and zero gravity; tests add what they need.
inline Scene empty_scene(int level = 2, double radius = 0.5) {
  Scene scene;
  scene.source_path = "test.yaml";
  scene.world.gravity = {0, 0, 0};
  scene.body.subdivision_level = level;
  scene.body.radius = radius;
  scene.body.mesh = make_icosphere(level, radius);
  scene.body.mass = 1.0;
  scene.body.stiffness = 1000.0;
  scene.body.gas_amount = 10.0;
  scene.simulation.dt = 1.0 / 600.0;
  return scene;
}

inline SoftBodyModel model_for(const Scene& scene) {
  TriMesh mesh = scene.body.mesh;
  translate_mesh(mesh, scene.body.position);
  return build_soft_body_model(mesh, scene.body);
}

inline std::unique_ptr<Simulator> make_bullet(const Scene& scene) {
  Result<std::unique_ptr<Simulator>> sim = make_bullet_simulator(scene, model_for(scene));
  return sim.ok() ? std::move(sim.value()) : nullptr;
}

inline Vec3 centroid(const Simulator& sim) { return mass_centroid(sim.model(), sim.positions()); }
inline Vec3 centroid_of(const std::vector<Vec3>& points, const Simulator& sim) {
  return mass_centroid(sim.model(), points);
}

// Σ L0² over the structural springs: the uniform-scaling estimate (docs/simulator.md) of the
// settled inflation is s(s − 1) = 3 nRT / (k Σ L0²), V/V0 ≈ s³.
inline double uniform_scaling_volume_ratio(const SoftBodyModel& model, double stiffness) {
  double sum = 0.0;
  for (const Spring& s : model.springs) sum += s.rest_length * s.rest_length;
  const double c = 3.0 * model.gas_amount / (stiffness * sum);
  const double s = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * c));
  return s * s * s;
}

}  // namespace softplan::testing
