// bullet_calibrate_links: measures the Hooke stiffness equivalent to Bullet's position-based links
// (docs/backends.md, "Calibration") and prints it beside the fitted law in bullet_parameters.hpp.
//   cmake --build build --target bullet_calibrate_links && build/bin/bullet_calibrate_links
// For each icosphere (R = 1 m, M = 1 kg), kLST and piterations it inflates the body in zero
// gravity with kPR chosen for a ~2% volume rise, lets it settle (kDP 0.04), and inverts the
// uniform-scaling equilibrium s(s − 1) = 3 nRT / (k Σ L0²) for k_eff (docs/simulator.md,
// "Reference derivations and figures"). Bullet is driven exactly as the backend drives it: links
// from the mesh edges, current-area pressure.

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <BulletSoftBody/btDefaultSoftBodySolver.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>
#pragma GCC diagnostic pop

#include <cmath>
#include <cstdio>
#include <vector>

#include "geometry/generators.hpp"
#include "geometry/measures.hpp"
#include "geometry/topology.hpp"
#include "sim/bullet/bullet_parameters.hpp"

namespace {

using softplan::Edge;
using softplan::Face;

struct Measurement {
  double volume_ratio = 1.0;
  double equivalent_stiffness = 0.0;  // N/m
};

Measurement measure(const softplan::TriMesh& mesh, double link_stiffness, int iterations, double dt,
                    double gas, int steps) {
  const softplan::MeshTopology topology = softplan::build_topology(mesh);
  btSoftBodyRigidBodyCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDefaultSoftBodySolver soft_solver;
  btSoftRigidDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration, &soft_solver);
  world.setGravity(btVector3(0, 0, 0));
  world.getWorldInfo().m_gravity = btVector3(0, 0, 0);
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<btVector3> x;
  for (const softplan::Vec3& p : mesh.vertices) x.emplace_back(p.x, p.y, p.z);
  std::vector<btScalar> m(static_cast<std::size_t>(n), 1.0 / n);
  auto* body = new btSoftBody(&world.getWorldInfo(), n, x.data(), m.data());
  body->m_materials[0]->m_kLST = link_stiffness;
  double sum_l2 = 0.0;
  for (const Edge& e : topology.edges) {
    body->appendLink(e[0], e[1], body->m_materials[0], false);
    const softplan::Vec3 d = mesh.vertices[static_cast<std::size_t>(e[0])] -
                             mesh.vertices[static_cast<std::size_t>(e[1])];
    sum_l2 += softplan::squared_norm(d);
  }
  for (const Face& f : mesh.faces) body->appendFace(f[0], f[1], f[2]);
  body->m_cfg.piterations = iterations;
  body->m_cfg.kDP = 0.04;
  body->m_cfg.kPR = gas;
  body->updateConstants();
  body->m_bUpdateRtCst = false;
  body->updateNormals();
  world.addSoftBody(body);
  const double v0 = softplan::signed_volume(mesh.vertices, mesh.faces);
  for (int s = 0; s < steps; ++s) {
    body->updateArea();
    world.stepSimulation(dt, 0, dt);
  }
  Measurement result;
  result.volume_ratio = body->getVolume() / v0;
  const double scale = std::cbrt(result.volume_ratio);
  result.equivalent_stiffness = 3.0 * gas / (scale * (scale - 1.0) * sum_l2);
  world.removeSoftBody(body);
  delete body;
  return result;
}

}  // namespace

int main() {
  const double dt = 1.0 / 600.0;
  std::printf("%6s %5s %4s %9s %10s %10s %10s %7s\n", "nodes", "kLST", "n", "V/V0", "k_eff N/m",
              "fit N/m", "C meas", "fit/meas");
  for (const int level : {2, 3, 4}) {
    const softplan::TriMesh mesh = softplan::make_icosphere(level, 1.0);
    const std::size_t nodes = mesh.vertices.size();
    const double node_mass = 1.0 / static_cast<double>(nodes);
    for (const int iterations : {1, 2, 4, 8}) {
      for (const double link : {0.1, 0.2, 0.4, 0.6, 0.8}) {
        // kPR ∝ the expected stiffness keeps the inflation near 2% (the small-strain regime).
        const double predicted =
            softplan::bullet::equivalent_link_stiffness(link, iterations, node_mass, nodes, dt);
        const double gas = 0.08 * predicted;
        const Measurement r = measure(mesh, link, iterations, dt, gas, 3000);
        const double c = r.equivalent_stiffness * 2.0 * dt * dt / (node_mass * iterations * link);
        std::printf("%6zu %5.2f %4d %9.5f %10.4g %10.4g %10.4f %7.3f\n", nodes, link, iterations,
                    r.volume_ratio, r.equivalent_stiffness, predicted, c,
                    predicted / r.equivalent_stiffness);
      }
    }
  }
  return 0;
}
