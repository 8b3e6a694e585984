#pragma once
/// @file
/// The mutable state of a simulation: flat arrays plus the clock. Kernels take
/// (const SoftBodyModel&, SimState&).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "softplan/geometry/vec3.hpp"

namespace softplan {

struct SimState {
  std::vector<Vec3> positions;   ///< #V, m
  std::vector<Vec3> velocities;  ///< #V, m/s
  double time = 0.0;             ///< s
  std::int64_t step = 0;
};

/// What a backend keeps beside SimState to continue bit-exactly (Bullet: previous positions,
/// normals; both: the pending controls). Each backend derives its own type; restore() checks it.
class SnapshotPayload {
 public:
  virtual ~SnapshotPayload() = default;
};

/// Everything needed to continue a simulation bit-exactly from this point, tagged with what it
/// belongs to: the backend that took it and the model it was taken of (model_fingerprint). A
/// snapshot restores into any simulator of the same backend and model; anything else is refused.
struct SimSnapshot {
  std::string backend;                  ///< Simulator::backend_name() of the simulator that took it
  std::uint64_t model_fingerprint = 0;  ///< model_fingerprint() of its model
  SimState state;
  std::shared_ptr<const SnapshotPayload> backend_data;
};

}  // namespace softplan
