// The material monitor: the same strain and volume measures for every backend.

#include "softplan/sim/material_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "softplan/geometry/measures.hpp"

namespace softplan {

MaterialReading measure_material(const SoftBodyModel& model, std::span<const Vec3> positions) {
  MaterialReading reading;
  reading.max_spring_strain = -1.0;  // any real strain is > -1
  for (std::size_t s = 0; s < model.springs.size(); ++s) {
    const Spring& spring = model.springs[s];
    if (!(spring.rest_length > 0.0)) continue;
    const double length = norm(positions[spring.i] - positions[spring.j]);
    const double strain = (length - spring.rest_length) / spring.rest_length;
    // `!(a <= b)` so that a NaN strain is reported rather than hidden.
    if (!(strain <= reading.max_spring_strain)) {
      reading.max_spring_strain = strain;
      reading.worst_spring = static_cast<std::int32_t>(s);
    }
  }
  if (reading.worst_spring < 0) reading.max_spring_strain = 0.0;
  reading.volume = model.volume_method == VolumeMethod::kExact
                       ? signed_volume(positions, model.faces)
                       : bounding_ellipsoid_volume(positions);
  reading.volume_ratio = model.rest_volume != 0.0 ? reading.volume / model.rest_volume : 0.0;
  return reading;
}

MaterialViolation check_material(const MaterialReading& reading, const MaterialLimits& limits) {
  if (!(reading.max_spring_strain <= limits.max_spring_strain)) {
    return MaterialViolation::kSpringStrain;
  }
  if (!(reading.volume_ratio >= limits.min_volume_ratio)) return MaterialViolation::kVolumeLoss;
  return MaterialViolation::kNone;
}

double max_penetration(const ObstacleField& field, std::span<const Vec3> positions) {
  double deepest = 0.0;
  std::vector<ObstacleHit> hits;
  for (const Vec3& p : positions) {
    hits.clear();
    field.contacts(p, 0.0, hits);
    for (const ObstacleHit& hit : hits) deepest = std::max(deepest, -hit.signed_distance);
  }
  return deepest;
}

Vec3 mass_centroid(const SoftBodyModel& model, std::span<const Vec3> positions) {
  Vec3 sum;
  for (std::size_t i = 0; i < positions.size(); ++i) sum += positions[i] * model.masses[i];
  return model.total_mass > 0.0 ? sum / model.total_mass : Vec3{};
}

}  // namespace softplan
