#pragma once
// Backend-independent material monitor: judges every backend by the same code, from positions and
// the model only.

#include <cstdint>
#include <span>

#include "softplan/scene/obstacle_field.hpp"
#include "softplan/sim/soft_body_model.hpp"

namespace softplan {

struct MaterialReading {
  double max_spring_strain = 0.0;  // max over structural springs of (L − L0)/L0 (tension > 0)
  std::int32_t worst_spring = -1;  // index into model.springs
  double volume = 0.0;             // m³, by the model's volume method
  double volume_ratio = 1.0;       // V / V0
};

MaterialReading measure_material(const SoftBodyModel& model, std::span<const Vec3> positions);

struct MaterialLimits {
  double max_spring_strain = 0.5;
  double min_volume_ratio = 0.5;
};

enum class MaterialViolation { kNone, kSpringStrain, kVolumeLoss };

MaterialViolation check_material(const MaterialReading& reading, const MaterialLimits& limits);

// Deepest node inside an obstacle (m, ≥ 0): max over nodes of −signed_distance for every obstacle
// that contains it (solids; one-sided meshes: behind a face). The same measure for every backend.
double max_penetration(const ObstacleField& field, std::span<const Vec3> positions);

// Mass-weighted centroid, kg-weighted mean of positions (m).
Vec3 mass_centroid(const SoftBodyModel& model, std::span<const Vec3> positions);

}  // namespace softplan
