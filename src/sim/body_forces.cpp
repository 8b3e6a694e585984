#include "sim/body_forces.hpp"

#include <cmath>

namespace softplan {
double isotropic_inertia(const SoftBodyModel& model, std::span<const Vec3> positions,
                         const Vec3& centroid) {
  double sum = 0.0;
  for (std::size_t i = 0; i < positions.size(); ++i)
    sum += model.masses[i] * squared_norm(positions[i] - centroid);
  return 2.0 / 3.0 * sum;
}

void add_uniform_force(const SoftBodyModel& model, const Vec3& total, std::span<Vec3> forces) {
  if (!(model.total_mass > 0.0)) return;
  for (std::size_t i = 0; i < forces.size(); ++i)
    forces[i] += total * (model.masses[i] / model.total_mass);
}

void add_torque(const SoftBodyModel& model, std::span<const Vec3> positions, const Vec3& centroid,
                const Vec3& torque, std::span<Vec3> forces) {
  const double inertia = isotropic_inertia(model, positions, centroid);
  if (!(inertia > 0.0)) return;
  const Vec3 alpha = torque / inertia;
  for (std::size_t i = 0; i < forces.size(); ++i)
    forces[i] += model.masses[i] * cross(alpha, positions[i] - centroid);
}

void add_squeeze(const SoftBodyModel& model, std::span<const Vec3> positions, const Vec3& centroid,
                 const Vec3& axis, double strength, std::span<Vec3> forces) {
  if (!(strength > 0.0) || !(model.total_mass > 0.0)) return;
  double mean_radius = 0.0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Vec3 r = positions[i] - centroid;
    mean_radius += model.masses[i] * norm(r - dot(r, axis) * axis);
  }
  mean_radius /= model.total_mass;
  if (!(mean_radius > 0.0)) return;
  for (std::size_t i = 0; i < forces.size(); ++i) {
    const Vec3 r = positions[i] - centroid;
    forces[i] -=
        (strength * model.masses[i] / (model.total_mass * mean_radius)) * (r - dot(r, axis) * axis);
  }
}

Vec3 angular_velocity(const SoftBodyModel& model, std::span<const Vec3> positions,
                      std::span<const Vec3> velocities, const Vec3& centroid) {
  const double inertia = isotropic_inertia(model, positions, centroid);
  if (!(inertia > 0.0)) return {};
  Vec3 momentum;
  for (std::size_t i = 0; i < positions.size(); ++i)
    momentum += model.masses[i] * cross(positions[i] - centroid, velocities[i]);
  return momentum / inertia;
}

}  // namespace softplan
