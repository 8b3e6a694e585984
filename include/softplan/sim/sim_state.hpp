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

/// The body's node positions and velocities and the simulator's clock.
struct SimState {
  std::vector<Vec3> positions;   ///< node positions: #V, m
  std::vector<Vec3> velocities;  ///< node velocities: #V, m/s
  double time = 0.0;             ///< simulated time, s
  std::int64_t step = 0;         ///< steps taken so far (Simulator::step_count)
};

/// What a backend keeps beside SimState to continue bit-exactly (Bullet: previous positions,
/// normals; both: the pending controls). Each backend derives its own type; restore() checks it.
class SnapshotPayload {
 public:
  virtual ~SnapshotPayload() = default;  ///< destroys the backend's derived payload
};

/// Everything needed to continue a simulation bit-exactly from this point, tagged with what it
/// belongs to: the backend that took it and the model it was taken of (model_fingerprint). A
/// snapshot restores into any simulator of the same backend and model; anything else is refused.
struct SimSnapshot {
  std::string backend;                  ///< Simulator::backend_name() of the simulator that took it
  std::uint64_t model_fingerprint = 0;  ///< model_fingerprint() of its model
  SimState state;                       ///< positions, velocities and clock at the snapshot
  std::shared_ptr<const SnapshotPayload> backend_data;  ///< the backend's own extra state
};

}  // namespace softplan
