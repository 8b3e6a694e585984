#include "sim/native/force_kernels.hpp"

#include <cmath>

#include "softplan/geometry/measures.hpp"

namespace softplan::native {

double exact_volume(std::span<const Vec3> positions, std::span<const Face> faces) {
  const Vec3* x = positions.data();
  double six_volume = 0.0;
  for (const Face& f : faces) six_volume += dot(x[f[0]], cross(x[f[1]], x[f[2]]));
  return six_volume / 6.0;
}

double model_volume(const SoftBodyModel& model, std::span<const Vec3> positions) {
  return model.volume_method == VolumeMethod::kExact ? exact_volume(positions, model.faces)
                                                     : bounding_ellipsoid_volume(positions);
}

void add_spring_forces(std::span<const Spring> springs, std::span<const Vec3> positions,
                       std::span<const Vec3> velocities, std::span<Vec3> forces) {
  const Vec3* x = positions.data();
  const Vec3* v = velocities.data();
  Vec3* f = forces.data();
  for (const Spring& s : springs) {
    const Vec3 d = x[s.i] - x[s.j];
    const double length_sq = dot(d, d);
    if (!(length_sq > 0.0)) continue;  // coincident nodes: no axis, no force
    const double length = std::sqrt(length_sq);
    const Vec3 axis = d * (1.0 / length);
    const double magnitude =
        s.stiffness * (length - s.rest_length) + s.damping * dot(v[s.i] - v[s.j], axis);
    const Vec3 force = axis * magnitude;
    f[s.i] -= force;
    f[s.j] += force;
  }
}

void add_pressure_forces(const SoftBodyModel& model, double pressure,
                         std::span<const Vec3> positions, std::span<Vec3> forces) {
  const Vec3* x = positions.data();
  Vec3* f = forces.data();
  if (model.pressure_distribution == PressureDistribution::kThirds) {
    // F_f / 3 = P · ½ (b − a) × (c − a) / 3.
    const double scale = pressure / 6.0;
    for (const Face& face : model.faces) {
      const Vec3& a = x[face[0]];
      const Vec3 share = cross(x[face[1]] - a, x[face[2]] - a) * scale;
      f[face[0]] += share;
      f[face[1]] += share;
      f[face[2]] += share;
    }
    return;
  }
  const std::int32_t* valence = model.incident_face_count.data();
  const double scale = pressure / 2.0;
  for (const Face& face : model.faces) {
    const Vec3& a = x[face[0]];
    const Vec3 face_force = cross(x[face[1]] - a, x[face[2]] - a) * scale;
    for (const std::int32_t vertex : face) {
      f[vertex] += face_force / static_cast<double>(valence[vertex]);
    }
  }
}

void add_gravity_and_drag(std::span<const double> masses, const Vec3& gravity, double drag,
                          std::span<const Vec3> velocities, std::span<Vec3> forces) {
  const std::size_t n = masses.size();
  const double* m = masses.data();
  const Vec3* v = velocities.data();
  Vec3* f = forces.data();
  if (drag == 0.0) {
    for (std::size_t i = 0; i < n; ++i) f[i] += gravity * m[i];
    return;
  }
  for (std::size_t i = 0; i < n; ++i) f[i] += (gravity - v[i] * drag) * m[i];
}

void volume_gradient(std::span<const Vec3> positions, std::span<const Face> faces,
                     std::span<Vec3> gradient) {
  const Vec3* x = positions.data();
  Vec3* g = gradient.data();
  for (std::size_t i = 0; i < gradient.size(); ++i) g[i] = Vec3{};
  for (const Face& face : faces) {
    const Vec3& a = x[face[0]];
    const Vec3 share = cross(x[face[1]] - a, x[face[2]] - a) * (1.0 / 6.0);
    g[face[0]] += share;
    g[face[1]] += share;
    g[face[2]] += share;
  }
}

}  // namespace softplan::native
