// Builds the constant model of a pressure soft body (docs/simulator.md, "Model and state").

#include "sim/soft_body_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>

#include "geometry/measures.hpp"
#include "geometry/tet_topology.hpp"
#include "geometry/topology.hpp"
#include "scene/soft_obstacle_placement.hpp"

namespace softplan {
namespace {

double model_volume(const SoftBodyModel& model, const std::vector<Vec3>& positions) {
  return model.volume_method == VolumeMethod::kExact ? signed_volume(positions, model.faces)
                                                     : bounding_ellipsoid_volume(positions);
}

std::vector<Spring> make_springs(const std::vector<Edge>& pairs, const std::vector<Vec3>& x,
                                 double stiffness, double damping) {
  std::vector<Spring> springs;
  springs.reserve(pairs.size());
  for (const Edge& e : pairs) {
    springs.push_back({e[0], e[1], norm(x[e[0]] - x[e[1]]), stiffness, damping});
  }
  return springs;
}

// The inverse of a 3×3 matrix by its adjugate; the caller has checked det ≠ 0.
Mat3 inverse(const Mat3& m) {
  const Vec3& a = m.rows[0];
  const Vec3& b = m.rows[1];
  const Vec3& c = m.rows[2];
  const double det = dot(a, cross(b, c));
  // Columns of the inverse are the cross products of the rows, over det (Cramer's rule).
  const Vec3 c0 = cross(b, c) / det;
  const Vec3 c1 = cross(c, a) / det;
  const Vec3 c2 = cross(a, b) / det;
  return Mat3{{Vec3{c0.x, c1.x, c2.x}, Vec3{c0.y, c1.y, c2.y}, Vec3{c0.z, c1.z, c2.z}}};
}

// Dm = [x1 − x0, x2 − x0, x3 − x0] as columns (Sifakis & Barbič 2012, "FEM simulation of 3D
// deformable solids", §4.1).
Mat3 shape_matrix(const std::vector<Vec3>& x, const Tet& t) {
  const Vec3 e1 = x[static_cast<std::size_t>(t[1])] - x[static_cast<std::size_t>(t[0])];
  const Vec3 e2 = x[static_cast<std::size_t>(t[2])] - x[static_cast<std::size_t>(t[0])];
  const Vec3 e3 = x[static_cast<std::size_t>(t[3])] - x[static_cast<std::size_t>(t[0])];
  return Mat3{{Vec3{e1.x, e2.x, e3.x}, Vec3{e1.y, e2.y, e3.y}, Vec3{e1.z, e2.z, e3.z}}};
}

}  // namespace

SoftBodyModel build_volumetric_model(const TetMesh& rest, const BodySettings& body) {
  const MaterialSettings material = body.material.value_or(MaterialSettings{});
  SoftBodyModel model;
  model.rest_positions = rest.vertices;
  const TetBoundary boundary = tet_boundary(rest);
  model.faces = boundary.faces;
  model.face_tets = boundary.face_tets;
  model.tets = rest.tets;
  const std::size_t n = model.rest_positions.size();
  model.masses.assign(n, 0.0);
  model.rest_shape_inverse.reserve(rest.tets.size());
  model.rest_tet_volumes.reserve(rest.tets.size());
  for (const Tet& t : rest.tets) {
    const Mat3 dm = shape_matrix(model.rest_positions, t);
    const double volume =
        dot(dm.transposed().rows[0], cross(dm.transposed().rows[1], dm.transposed().rows[2])) / 6.0;
    model.rest_tet_volumes.push_back(volume);
    model.rest_shape_inverse.push_back(inverse(dm));
    // Lumped mass: a quarter of each element's ρV to each of its corners.
    for (const std::int32_t v : t)
      model.masses[static_cast<std::size_t>(v)] += material.density * volume / 4.0;
  }
  model.inverse_masses.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    model.inverse_masses[i] = model.masses[i] > 0.0 ? 1.0 / model.masses[i] : 0.0;
    model.total_mass += model.masses[i];
  }
  model.incident_face_count.assign(n, 0);
  for (const Face& f : model.faces) {
    for (const std::int32_t v : f) ++model.incident_face_count[static_cast<std::size_t>(v)];
  }
  model.gas_amount = 0.0;
  model.volume_method = VolumeMethod::kExact;
  model.friction = body.friction;
  model.restitution = body.restitution;
  model.rest_volume = signed_volume(model.rest_positions, model.faces);
  model.elastic_model = material.model;
  model.youngs_modulus = material.youngs_modulus;
  model.poisson_ratio = material.poisson_ratio;
  model.density = material.density;
  model.elastic_damping = material.damping;
  const double e = material.youngs_modulus;
  const double nu = material.poisson_ratio;
  model.lame_mu = e / (2.0 * (1.0 + nu));
  model.lame_lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const Vec3 centre = vertex_centroid(model.rest_positions);
  for (const Vec3& p : model.rest_positions) {
    model.bounding_radius = std::max(model.bounding_radius, norm(p - centre));
  }
  return model;
}

SoftBodyModel build_soft_body_model(const TriMesh& rest_mesh, const BodySettings& body) {
  SoftBodyModel model;
  model.rest_positions = rest_mesh.vertices;
  model.faces = rest_mesh.faces;
  const MeshTopology topology = build_topology(rest_mesh);
  model.springs = make_springs(topology.edges, model.rest_positions, body.stiffness, body.damping);
  if (body.bending_stiffness > 0.0) {
    model.bending_springs = make_springs(topology.bending_pairs, model.rest_positions,
                                         body.bending_stiffness, body.damping);
  }
  const std::size_t n = model.rest_positions.size();
  // "Spread evenly over the nodes" (scene-format): equal lumped masses, which also keeps the
  // implicit solver's momentum balance exact (native/implicit_euler.cpp).
  const double node_mass = n > 0 ? body.mass / static_cast<double>(n) : 0.0;
  model.masses.assign(n, node_mass);
  model.inverse_masses.assign(n, node_mass > 0.0 ? 1.0 / node_mass : 0.0);
  model.total_mass = node_mass * static_cast<double>(n);
  model.incident_face_count = topology.incident_face_count;
  model.gas_amount = body.gas_amount;
  model.volume_method = body.volume_method;
  model.pressure_distribution = body.pressure_distribution;
  model.friction = body.friction;
  model.restitution = body.restitution;
  model.rest_volume = model_volume(model, model.rest_positions);
  const Vec3 centre = vertex_centroid(model.rest_positions);
  for (const Vec3& p : model.rest_positions) {
    model.bounding_radius = std::max(model.bounding_radius, norm(p - centre));
  }
  return model;
}

Result<SoftBodyModel> build_soft_body_model(const Scene& scene) {
  const BodySettings& body = scene.body;
  const SourceLocation where{scene.source_path, 0, 0};
  if (body.mesh.vertices.empty() || body.mesh.faces.empty()) {
    return make_error(where, "body.mesh", "the body mesh is empty");
  }
  if (!(body.mass > 0.0) || !std::isfinite(body.mass)) {
    return make_error(where, "body.mass", "must be a positive finite mass in kg");
  }
  if (!(body.stiffness >= 0.0) || !std::isfinite(body.stiffness)) {
    return make_error(where, "body.stiffness", "must be a finite stiffness >= 0 N/m");
  }
  if (body.material.has_value()) {
    if (body.tet_mesh.tets.empty()) {
      return make_error(where, "body.mesh", "a body with a material needs a tetrahedral mesh");
    }
    TetMesh tets = body.tet_mesh;
    for (Vec3& p : tets.vertices) p = p + body.position;
    return build_volumetric_model(tets, body);
  }
  TriMesh mesh = body.mesh;
  translate_mesh(mesh, body.position);
  SoftBodyModel model = build_soft_body_model(mesh, body);
  if (!(model.rest_volume > 0.0)) {
    return make_error(where, "body.mesh",
                      "the body mesh encloses no positive volume (" +
                          std::to_string(model.rest_volume) + " m^3); is it wound inward?");
  }
  return model;
}

namespace {

// Pins the rest nodes inside any anchor box (the loader's rule, soft_obstacle_placement.hpp):
// inverse mass 0, the lumped mass kept.
void pin_anchored_nodes(const std::vector<AnchorBox>& anchors, SoftBodyModel& model) {
  model.pinned = anchored_nodes(model.rest_positions, anchors);
  for (std::size_t i = 0; i < model.pinned.size(); ++i) {
    if (model.pinned[i] != 0) model.inverse_masses[i] = 0.0;
  }
}

}  // namespace

Result<SoftBodyModel> build_soft_obstacle_model(const Scene& scene, std::size_t index) {
  const SoftObstacle& obstacle = scene.soft_obstacles.at(index);
  const BodySettings& body = obstacle.body;
  const std::string key = "soft_obstacles[" + std::to_string(index) + "]";
  if (body.mesh.vertices.empty() || body.mesh.faces.empty()) {
    return make_error(obstacle.location, key + ".mesh", "the soft obstacle's mesh is empty");
  }
  if (!(body.mass > 0.0) || !std::isfinite(body.mass)) {
    return make_error(obstacle.location, key + ".mass", "must be a positive finite mass in kg");
  }
  const TriMesh mesh = placed_rest_mesh(obstacle);
  SoftBodyModel model = build_soft_body_model(mesh, body);
  if (model.gas_amount != 0.0 && !(model.rest_volume > 0.0)) {
    return make_error(obstacle.location, key + ".mesh",
                      "a pressurised soft obstacle needs a closed mesh of positive volume (" +
                          std::to_string(model.rest_volume) + " m^3)");
  }
  // An open mesh (a sheet: some edge has one face, so 2E > 3F) encloses nothing; the signed
  // volume of its rotated rest shape is round-off, and a volume ratio against it is meaningless.
  if (2 * model.springs.size() != 3 * model.faces.size()) model.rest_volume = 0.0;
  pin_anchored_nodes(obstacle.anchors, model);
  return model;
}

}  // namespace softplan

namespace softplan {
namespace {

// FNV-1a, 64 bit, over the object representation of each value.
class Fnv1a {
 public:
  template <class T>
  void add(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    for (const unsigned char b : bytes) hash_ = (hash_ ^ b) * 0x100000001b3ULL;
  }
  void add(const Vec3& v) {
    add(v.x);
    add(v.y);
    add(v.z);
  }
  void add(const Spring& s) {
    add(s.i);
    add(s.j);
    add(s.rest_length);
    add(s.stiffness);
    add(s.damping);
  }
  template <class T>
  void add_all(const std::vector<T>& values) {
    add(values.size());
    for (const T& v : values) add(v);
  }
  [[nodiscard]] std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace

std::uint64_t model_fingerprint(const SoftBodyModel& model) {
  Fnv1a h;
  h.add_all(model.rest_positions);
  h.add(model.faces.size());
  for (const Face& f : model.faces) h.add(f);
  h.add_all(model.springs);
  h.add_all(model.bending_springs);
  h.add_all(model.masses);
  h.add_all(model.inverse_masses);
  h.add_all(model.pinned);
  h.add(model.gas_amount);
  h.add(model.rest_volume);
  h.add(static_cast<int>(model.volume_method));
  h.add(static_cast<int>(model.pressure_distribution));
  h.add(model.friction);
  h.add(model.restitution);
  // Volumetric bodies only, so a pressure body's fingerprint is what it always was.
  if (model.volumetric()) {
    h.add(model.tets.size());
    for (const Tet& t : model.tets) h.add(t);
    h.add_all(model.rest_tet_volumes);
    h.add_all(model.face_tets);
    h.add(static_cast<int>(model.elastic_model));
    h.add(model.lame_mu);
    h.add(model.lame_lambda);
    h.add(model.density);
    h.add(model.elastic_damping);
  }
  return h.value();
}

}  // namespace softplan
