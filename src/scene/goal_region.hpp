#pragma once
// The geometry of a task's goal region (scene.hpp, GoalRegion).

#include "softplan/scene/scene.hpp"

namespace softplan {

// How far a point is outside the region (m, 0 inside; 0 for GoalRegionKind::kNone).
[[nodiscard]] double distance_outside(const GoalRegion& region, const Vec3& p);

}  // namespace softplan
