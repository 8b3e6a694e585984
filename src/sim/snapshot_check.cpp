// The snapshot check every backend's restore() makes first (simulator.hpp).

#include <cmath>
#include <string>

#include "softplan/sim/simulator.hpp"

namespace softplan {

SnapshotCheck check_snapshot(const SimSnapshot& snapshot, std::string_view backend,
                             std::uint64_t model_fingerprint, std::size_t nodes) {
  if (snapshot.backend != backend) {
    return {"a snapshot of the `" + snapshot.backend + "` backend cannot restore into `" +
            std::string(backend) + "`"};
  }
  if (snapshot.model_fingerprint != model_fingerprint) {
    return {"the snapshot was taken of another body model (fingerprint differs)"};
  }
  if (snapshot.state.positions.size() != nodes || snapshot.state.velocities.size() != nodes) {
    return {"the snapshot holds " + std::to_string(snapshot.state.positions.size()) +
            " positions and " + std::to_string(snapshot.state.velocities.size()) +
            " velocities for a body of " + std::to_string(nodes) + " nodes"};
  }
  if (!std::isfinite(snapshot.state.time) || snapshot.state.step < 0) {
    return {"the snapshot's clock is not valid"};
  }
  return {};
}

}  // namespace softplan
