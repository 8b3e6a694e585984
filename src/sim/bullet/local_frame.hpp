#pragma once
// The Bullet backend's floating origin. Bullet builds its world in coordinates relative to one
// fixed point per scene: far from the origin (survey or CAD coordinates, 1e4–1e6 m out) every
// Bullet operation would otherwise round at ~1e-10 m instead of ~1e-13 m (a drop onto a box at
// 1e6 m drifted 1.6e-6 m from the run at the origin within 175 steps; 4e-8 m in this frame).
// Everything that crosses the Simulator interface stays in world coordinates; the conversion
// happens at the backend's edges (bullet_simulator.cpp, mesh_contacts.cpp).
//
// The origin is the world bounds' centre rounded to a multiple of 1024 m: a whole number, so
// world − origin is exact wherever the world coordinate is, and (0, 0, 0) for every scene whose
// bounds centre lies within 512 m of the origin on each axis (every shipped scene), whose runs
// are then bit-identical to a backend without a floating origin (no conversion is applied).

#include <cmath>

#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/geometry/vec3.hpp"

namespace softplan::bullet {

inline constexpr double kOriginGrid = 1024.0;  // m

class LocalFrame {
 public:
  LocalFrame() = default;
  explicit LocalFrame(const Vec3& origin)
      : origin_(origin), shifted_(origin.x != 0.0 || origin.y != 0.0 || origin.z != 0.0) {}

  // The frame for a scene with these world bounds (non-finite bounds keep the world's origin).
  static LocalFrame for_bounds(const Aabb& bounds) {
    const auto snap = [](double lo, double hi) {
      const double centre = 0.5 * lo + 0.5 * hi;
      return std::isfinite(centre) ? std::round(centre / kOriginGrid) * kOriginGrid : 0.0;
    };
    return LocalFrame(Vec3{snap(bounds.min.x, bounds.max.x), snap(bounds.min.y, bounds.max.y),
                           snap(bounds.min.z, bounds.max.z)});
  }

  [[nodiscard]] const Vec3& origin() const { return origin_; }
  [[nodiscard]] bool shifted() const { return shifted_; }

  // A world point in Bullet's coordinates, and back. Unshifted, both are the plain copy (not
  // x − 0, which would turn −0.0 into +0.0).
  [[nodiscard]] Vec3 to_local(const Vec3& world) const {
    return shifted_ ? world - origin_ : world;
  }
  [[nodiscard]] Vec3 to_world(const Vec3& local) const {
    return shifted_ ? local + origin_ : local;
  }
  // A plane n̂·x = offset (world) as n̂·x = offset' in Bullet's coordinates.
  [[nodiscard]] double plane_offset(const Vec3& unit_normal, double world_offset) const {
    return shifted_ ? world_offset - dot(unit_normal, origin_) : world_offset;
  }

 private:
  Vec3 origin_{0, 0, 0};
  bool shifted_ = false;
};

}  // namespace softplan::bullet
