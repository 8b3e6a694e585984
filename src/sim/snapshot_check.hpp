#pragma once
// The one check every backend's restore() makes before it changes anything.

#include <cstdint>
#include <string>
#include <string_view>

#include "softplan/sim/sim_state.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

// The one check every backend's restore() makes first: same backend, same model (fingerprint),
// #V positions and velocities, a finite clock.
[[nodiscard]] SnapshotCheck check_snapshot(const SimSnapshot& snapshot, std::string_view backend,
                                           std::uint64_t model_fingerprint, std::size_t nodes);

}  // namespace softplan
