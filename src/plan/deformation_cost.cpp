// The deformation-cost estimate (deformation_cost.hpp; the derivation is in docs/planning.md,
// "Deformation cost").

#include "plan/deformation_cost.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "geometry/measures.hpp"

namespace softplan {
namespace {

// An edge longer than this many motion resolutions is sampled this many times (a bound on the
// work of one edge whatever the scene's numbers).
constexpr double kMaxEdgeSamples = 100000.0;
// The gas term's displaced volume is held below this fraction of the rest volume (the isothermal
// work diverges as the volume goes to zero).
constexpr double kMaxVolumeFraction = 0.9;

double segment_point_distance(const Vec3& p, const Vec3& q, const Vec3& c) {
  const Vec3 d = q - p;
  const double dd = squared_norm(d);
  const double t = dd > 0.0 ? std::clamp(dot(c - p, d) / dd, 0.0, 1.0) : 0.0;
  return norm(p + t * d - c);
}

// The membrane term: a triangular network of springs k is, for small strains, an isotropic sheet
// storing √3·k·ε² per unit area under an equibiaxial strain ε (whatever its mesh resolution).
// Pressed onto a ball of radius r to depth δ ≤ r, the flat disc of the contact (radius² 2rδ − δ²)
// becomes the ball's cap (area 2πrδ): area strain δ / (2r − δ), linear strain half that. An upper
// bound, scaled by the measured kMembraneCalibration.
double membrane_strain(double depth, double radius) {
  const double d = std::min(depth, radius);
  return 0.5 * d / (2.0 * radius - d);
}

double membrane_energy(double depth, double radius, double stiffness) {
  const double d = std::min(depth, radius);
  const double strain = membrane_strain(depth, radius);
  const double cap_area = 2.0 * std::numbers::pi * radius * d;
  return kMembraneCalibration * std::numbers::sqrt3 * stiffness * strain * strain * cap_area;
}

// The gas term: an isothermal gas of nRT = G pushed from V0 to V0 − ΔV stores G·ln(V0 / (V0 − ΔV)),
// ΔV the ball's cap of height δ ≤ 2r inside the obstacle.
double gas_energy(double depth, double radius, const SoftMaterial& m) {
  const double d = std::min(depth, 2.0 * radius);
  const double cap_volume = std::numbers::pi * d * d * (3.0 * radius - d) / 3.0;
  const double fraction = std::min(cap_volume / m.rest_volume, kMaxVolumeFraction);
  return -m.gas_amount * std::log1p(-fraction);
}

}  // namespace

bool pressurised(const SoftMaterial& material) {
  return material.gas_amount > 0.0 && material.rest_volume > 0.0;
}

double indentation_energy(double depth, double radius, const SoftMaterial& material) {
  if (!(depth > 0.0) || !(radius > 0.0) || !std::isfinite(depth) || !std::isfinite(radius))
    return 0.0;
  // A closed membrane can be dented without stretching (the dent turns the cap inside out); the
  // gas pays. Measured: the springs carry under a sixth of a pressurised blob's energy, sometimes
  // less than at rest (docs/planning.md, "Deformation cost").
  if (pressurised(material)) return gas_energy(depth, radius, material);
  const double k = std::isfinite(material.stiffness) ? std::max(material.stiffness, 0.0) : 0.0;
  return membrane_energy(depth, radius, k);
}

TriMesh placed_soft_obstacle_mesh(const SoftObstacle& obstacle) {
  TriMesh mesh = obstacle.body.mesh;
  for (Vec3& v : mesh.vertices) v = obstacle.rotation * v;
  translate_mesh(mesh, obstacle.body.position);
  return mesh;
}

double planning_body_radius(const Scene& scene) {
  double r = 0.0;
  for (const Vec3& v : scene.body.mesh.vertices) r = std::max(r, norm(v));
  return r > 0.0 ? r : scene.body.radius;
}

DeformationEstimate::DeformationEstimate(const Scene& scene)
    : DeformationEstimate(scene.soft_obstacles, planning_body_radius(scene)) {}

DeformationEstimate::DeformationEstimate(const std::vector<SoftObstacle>& obstacles,
                                         double body_radius)
    : radius_(body_radius) {
  for (const SoftObstacle& o : obstacles) {
    Obstacle mesh;
    mesh.kind = ObstacleKind::kMesh;
    mesh.name = o.name;
    mesh.mesh = placed_soft_obstacle_mesh(o);
    // A closed mesh is a solid (it has an inside), an open one a two-sided sheet: what
    // ObstacleField's own classification makes of a mesh built in code.
    mesh.sides = MeshSides::kAuto;
    Bound bound;
    for (const Vec3& v : mesh.mesh.vertices) bound.center += v;
    if (!mesh.mesh.vertices.empty())
      bound.center = bound.center / static_cast<double>(mesh.mesh.vertices.size());
    for (const Vec3& v : mesh.mesh.vertices)
      bound.radius = std::max(bound.radius, norm(v - bound.center));
    SoftMaterial material;
    material.stiffness = o.body.stiffness;
    material.gas_amount = o.body.gas_amount;
    material.rest_volume = std::abs(signed_volume(mesh.mesh));
    materials_.push_back(material);
    limits_.push_back(o.limits);
    bounds_.push_back(bound);
    fields_.emplace_back(std::vector<Obstacle>{std::move(mesh)});
  }
}

double DeformationEstimate::depth(std::size_t i, const Vec3& c) const {
  const ObstacleField& field = fields_[i];
  const std::optional<ObstacleHit> hit = field.nearest(c, radius_);
  double d = 0.0;
  if (hit)
    d = radius_ - hit->signed_distance;
  else if (field.inside_mesh_solid(c))
    d = 2.0 * radius_;  // deeper than the ball: the whole ball is inside
  return std::clamp(d, 0.0, 2.0 * radius_);
}

bool DeformationEstimate::within_limits(const Vec3& c) const {
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    const SoftObstacleLimits& limits = limits_[i];
    if (!limits.max_spring_strain && !limits.min_volume_ratio) continue;
    if (norm(c - bounds_[i].center) > bounds_[i].radius + radius_) continue;
    const double d = depth(i, c);
    if (!(d > 0.0)) continue;
    const double strain = std::sqrt(kMembraneCalibration) * membrane_strain(d, radius_);
    if (limits.max_spring_strain && strain > *limits.max_spring_strain) return false;
    if (limits.min_volume_ratio && materials_[i].rest_volume > 0.0) {
      const double cap = std::min(d, 2.0 * radius_);
      const double cap_volume = std::numbers::pi * cap * cap * (3.0 * radius_ - cap) / 3.0;
      if (1.0 - cap_volume / materials_[i].rest_volume < *limits.min_volume_ratio) return false;
    }
  }
  return true;
}

double DeformationEstimate::point_energy(const Vec3& c) const {
  double e = 0.0;
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    if (norm(c - bounds_[i].center) > bounds_[i].radius + radius_) continue;
    e += indentation_energy(depth(i, c), radius_, materials_[i]);
  }
  return e;
}

double DeformationEstimate::edge_energy(const Vec3& p, const Vec3& q, double resolution) const {
  const double length = norm(q - p);
  if (!(length > 0.0) || !(radius_ > 0.0) || !(resolution > 0.0)) return 0.0;
  const double pieces = std::min(std::ceil(length / resolution), kMaxEdgeSamples);
  const auto n = static_cast<int>(std::max(pieces, 1.0));
  const double h = length / n;
  double sum = 0.0;
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    const double reach = bounds_[i].radius + radius_;
    if (segment_point_distance(p, q, bounds_[i].center) > reach) continue;
    for (int k = 0; k < n; ++k) {
      const Vec3 c = p + ((k + 0.5) / n) * (q - p);
      if (squared_norm(c - bounds_[i].center) > reach * reach) continue;  // no triangle query
      sum += indentation_energy(depth(i, c), radius_, materials_[i]);
    }
  }
  // Moving one body diameter presses a fresh stretch of the obstacle: the energy per diameter.
  return sum * h / (2.0 * radius_);
}

bool DeformationEstimate::is_clear(const Vec3& p, double clearance) const {
  for (const ObstacleField& field : fields_)
    if (!field.is_clear(p, clearance)) return false;
  return true;
}

double DeformationEstimate::distance(const Vec3& p, double horizon) const {
  double best = horizon;
  for (const ObstacleField& field : fields_) {
    const std::optional<ObstacleHit> hit = field.nearest(p, horizon);
    if (hit)
      best = std::min(best, hit->signed_distance);
    else if (field.inside_mesh_solid(p))
      best = std::min(best, -horizon);
  }
  return best;
}

}  // namespace softplan
