#pragma once
// The volumetric checks both backends run (bullet_tet_test.cpp, tet_parity_test.cpp): a block
// squeezed by equal and opposite tractions on two faces and a cantilever sagging under its own
// weight, built in code, with the measures their analytic values are compared with. Any
// Simulator steps them, so the same scene is judged the same way on each backend.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry/tet_generators.hpp"
#include "geometry/tet_topology.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::testing {

// A scene whose body is a tet_box of `size` (m) and `resolution`, centred at `centre`, of the
// given material (corotated, ρ kg/m³); zero gravity, no obstacles, drag to settle.
inline Scene tet_box_scene(const Vec3& size, int resolution, double youngs_modulus,
                           double poisson_ratio, double density, const Vec3& centre = {}) {
  Scene scene;
  scene.source_path = "test.yaml";
  scene.world.gravity = {0, 0, 0};
  MaterialSettings material;
  material.model = ElasticModel::kCorotated;
  material.youngs_modulus = youngs_modulus;
  material.poisson_ratio = poisson_ratio;
  material.density = density;
  scene.body.material = material;
  scene.body.tet_size = size;
  scene.body.tet_resolution = resolution;
  scene.body.tet_mesh = make_tet_box(size, resolution);
  scene.body.mesh = tet_surface_mesh(scene.body.tet_mesh);
  scene.body.position = centre;
  scene.body.friction = 0.0;
  scene.simulation.dt = 1e-3;
  scene.simulation.drag = 40.0;
  return scene;
}

// A cube of side `side` (m) resting on a frictionless plate (the plane y = 0), which a traction
// on its top face squeezes against it: uniaxial stress, the sides free to expand.
inline Scene plate_block_scene(double side, int resolution, double youngs_modulus,
                               double poisson_ratio, double density) {
  Scene scene = tet_box_scene({side, side, side}, resolution, youngs_modulus, poisson_ratio,
                              density, {0.0, 0.5 * side + 1e-3, 0.0});
  Obstacle plate;
  plate.kind = ObstacleKind::kPlane;
  plate.normal = {0, 1, 0};
  plate.offset = 0.0;
  plate.friction = 0.0;
  scene.obstacles.push_back(plate);
  scene.simulation.contact_margin = 1e-3;
  return scene;
}

// The scene's volumetric model, moved to body.position.
inline SoftBodyModel tet_model_for(const Scene& scene) {
  TetMesh mesh = scene.body.tet_mesh;
  for (Vec3& v : mesh.vertices) v += scene.body.position;
  return build_volumetric_model(mesh, scene.body);
}

// The nodes on the model's face where coordinate `axis` (0 x, 1 y, 2 z) is extreme: its maximum
// (`high`) or minimum, within 1e-9 of the box's extent.
inline std::vector<std::int32_t> face_nodes(const SoftBodyModel& model, int axis, bool high) {
  const auto coordinate = [axis](const Vec3& p) { return axis == 0 ? p.x : axis == 1 ? p.y : p.z; };
  double extreme = high ? -1e300 : 1e300;
  for (const Vec3& p : model.rest_positions)
    extreme = high ? std::max(extreme, coordinate(p)) : std::min(extreme, coordinate(p));
  std::vector<std::int32_t> nodes;
  for (std::size_t i = 0; i < model.rest_positions.size(); ++i) {
    if (std::fabs(coordinate(model.rest_positions[i]) - extreme) < 1e-9)
      nodes.push_back(static_cast<std::int32_t>(i));
  }
  return nodes;
}

// Mean coordinate `axis` of `nodes` at `positions`.
inline double mean_coordinate(std::span<const Vec3> positions,
                              const std::vector<std::int32_t>& nodes, int axis) {
  double sum = 0.0;
  for (const std::int32_t i : nodes) {
    const Vec3& p = positions[static_cast<std::size_t>(i)];
    sum += axis == 0 ? p.x : axis == 1 ? p.y : p.z;
  }
  return nodes.empty() ? 0.0 : sum / static_cast<double>(nodes.size());
}

// Nodal forces of a uniform traction `stress` (Pa, along the face's outward normal: negative
// pushes in) on the model's boundary faces whose outward normal is +`axis` (side > 0), −`axis`
// (side < 0) or either (side 0): each face's force shared equally by its corners (exact for
// linear elements).
inline std::vector<Vec3> face_traction(const SoftBodyModel& model, int axis, double stress,
                                       int side = 0) {
  std::vector<Vec3> forces(model.node_count());
  for (const Face& f : model.faces) {
    const Vec3& a = model.rest_positions[static_cast<std::size_t>(f[0])];
    const Vec3 area = 0.5 * cross(model.rest_positions[static_cast<std::size_t>(f[1])] - a,
                                  model.rest_positions[static_cast<std::size_t>(f[2])] - a);
    const double along = axis == 0 ? area.x : axis == 1 ? area.y : area.z;
    const double total = norm(area);
    if (!(total > 0.0) || std::fabs(std::fabs(along) - total) > 1e-9 * total) continue;
    if (side * along < 0.0) continue;
    for (const std::int32_t v : f) forces[static_cast<std::size_t>(v)] += area * (stress / 3.0);
  }
  return forces;
}

// What the block settles to: axial strain along `axis` and lateral strain across it (both
// engineering strains between the two face pairs' mean positions).
struct BlockStrain {
  double axial = 0.0;
  double lateral = 0.0;
};

inline BlockStrain block_strain(const SoftBodyModel& model, std::span<const Vec3> positions,
                                int axis, int across) {
  const std::vector<std::int32_t> hi = face_nodes(model, axis, true);
  const std::vector<std::int32_t> lo = face_nodes(model, axis, false);
  const std::vector<std::int32_t> side_hi = face_nodes(model, across, true);
  const std::vector<std::int32_t> side_lo = face_nodes(model, across, false);
  const std::span<const Vec3> rest = model.rest_positions;
  const double length0 = mean_coordinate(rest, hi, axis) - mean_coordinate(rest, lo, axis);
  const double width0 =
      mean_coordinate(rest, side_hi, across) - mean_coordinate(rest, side_lo, across);
  BlockStrain s;
  s.axial =
      (mean_coordinate(positions, hi, axis) - mean_coordinate(positions, lo, axis)) / length0 - 1.0;
  s.lateral =
      (mean_coordinate(positions, side_hi, across) - mean_coordinate(positions, side_lo, across)) /
          width0 -
      1.0;
  return s;
}

// Steps `sim` for `seconds` applying `forces` every step (forces are cleared after each).
inline bool run_with_forces(Simulator& sim, const std::vector<Vec3>& forces, double dt,
                            double seconds) {
  const auto steps = static_cast<std::int64_t>(std::llround(seconds / dt));
  for (std::int64_t k = 0; k < steps; ++k) {
    sim.set_external_forces(forces);
    if (!sim.step(dt).ok()) return false;
  }
  return true;
}

// A cantilever along x of `length` and square section `height` (m), `resolution` cells along
// its length, the nodes of its x = min end pinned, under gravity −y.
inline SoftBodyModel cantilever_model(const Scene& scene) {
  SoftBodyModel model = tet_model_for(scene);
  const std::vector<std::int32_t> root = face_nodes(model, 0, false);
  model.pinned.assign(model.node_count(), 0);
  for (const std::int32_t i : root) {
    model.pinned[static_cast<std::size_t>(i)] = 1;
    model.inverse_masses[static_cast<std::size_t>(i)] = 0.0;
  }
  return model;
}

inline Scene cantilever_scene(double length, double height, int resolution, double youngs_modulus,
                              double density) {
  Scene scene = tet_box_scene({length, height, height}, resolution, youngs_modulus, 0.3, density);
  scene.world.gravity = {0, -9.81, 0};
  return scene;
}

// Euler–Bernoulli tip deflection of a cantilever under its own weight: q L⁴ / (8 E I) with
// q = ρ g A and I = h⁴/12 for a square section of side h.
inline double euler_bernoulli_tip(double length, double height, double youngs_modulus,
                                  double density, double gravity) {
  const double q = density * gravity * height * height;
  const double inertia = std::pow(height, 4) / 12.0;
  return q * std::pow(length, 4) / (8.0 * youngs_modulus * inertia);
}

// The mean downward (−y) displacement of the nodes of the free end (x = max).
inline double tip_deflection(const SoftBodyModel& model, std::span<const Vec3> positions) {
  const std::vector<std::int32_t> tip = face_nodes(model, 0, true);
  return mean_coordinate(model.rest_positions, tip, 1) - mean_coordinate(positions, tip, 1);
}

}  // namespace softplan::testing
