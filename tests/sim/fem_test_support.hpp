#pragma once
// Shared set-up for the native FEM tests: tet boxes with a material, states set through
// snapshots, energies.

#include <gtest/gtest.h>

#include <memory>
#include <span>
#include <vector>

#include "geometry/tet_generators.hpp"
#include "geometry/tet_topology.hpp"
#include "sim/native/elastic_kernels.hpp"
#include "sim/native/native_factory.hpp"
#include "sim/native/stable_step.hpp"
#include "sim/sim_test_support.hpp"
#include "sim/soft_body_model.hpp"

namespace softplan::test {

inline BodySettings tet_body(const Vec3& size, int resolution, ElasticModel model, double youngs,
                             double poisson, double density, double damping = 0.0) {
  BodySettings body;
  body.material = MaterialSettings{model, youngs, poisson, density, damping};
  body.tet_mesh = make_tet_box(size, resolution);
  body.mesh = tet_surface_mesh(body.tet_mesh);
  return body;
}

inline SoftBodyModel tet_box_model(const Vec3& size, int resolution, ElasticModel model,
                                   double youngs, double poisson, double density,
                                   double damping = 0.0) {
  const BodySettings body = tet_body(size, resolution, model, youngs, poisson, density, damping);
  return build_volumetric_model(body.tet_mesh, body);
}

// The semi-implicit stable step of the model at rest (s), without damping or drag.
inline double semi_implicit_stable_dt(const SoftBodyModel& model) {
  SimulationSettings simulation;
  simulation.drag = 0.0;
  std::vector<Vec3> mode(model.node_count());
  return estimate_stable_step(model, simulation, model.rest_positions, mode, 80).semi_implicit_dt;
}

// Puts the simulator at (x, v) through a snapshot of its own.
inline void set_state(Simulator& sim, std::span<const Vec3> x, std::span<const Vec3> v) {
  SimSnapshot snap = sim.snapshot();
  snap.state.positions.assign(x.begin(), x.end());
  snap.state.velocities.assign(v.begin(), v.end());
  ASSERT_TRUE(sim.restore(snap).ok());
}

inline double kinetic_energy(const Simulator& sim) {
  double e = 0.0;
  for (std::size_t i = 0; i < sim.velocities().size(); ++i) {
    e += 0.5 * sim.model().masses[i] * squared_norm(sim.velocities()[i]);
  }
  return e;
}

inline double total_energy(const Simulator& sim) {
  return kinetic_energy(sim) + native::elastic_energy(sim.model(), sim.positions());
}

}  // namespace softplan::test
