#include "scene/goal_region.hpp"

#include <algorithm>
#include <cmath>

namespace softplan {

double distance_outside(const GoalRegion& region, const Vec3& p) {
  const Vec3 d = p - region.center;
  switch (region.kind) {
    case GoalRegionKind::kBox: {
      const Vec3 out{std::max(std::abs(d.x) - region.half_extents.x, 0.0),
                     std::max(std::abs(d.y) - region.half_extents.y, 0.0),
                     std::max(std::abs(d.z) - region.half_extents.z, 0.0)};
      return norm(out);
    }
    case GoalRegionKind::kSphere:
      return std::max(norm(d) - region.radius, 0.0);
    case GoalRegionKind::kNone:
      break;
  }
  return 0.0;
}

}  // namespace softplan
