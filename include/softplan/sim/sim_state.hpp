#pragma once
// The mutable state of a simulation: flat arrays plus the clock. Kernels take
// (const SoftBodyModel&, SimState&).

#include <cstdint>
#include <memory>
#include <vector>

#include "softplan/geometry/vec3.hpp"

namespace softplan {

struct SimState {
  std::vector<Vec3> positions;   // #V, m
  std::vector<Vec3> velocities;  // #V, m/s
  double time = 0.0;             // s
  std::int64_t step = 0;
};

// Everything needed to continue a simulation bit-exactly from this point: the state plus whatever
// a backend keeps beside it (Bullet: previous positions, normals, forces). Opaque to callers.
struct SimSnapshot {
  SimState state;
  std::shared_ptr<const void> backend_data;
};

}  // namespace softplan
