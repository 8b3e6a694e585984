#pragma once
// FNV-1a (64 bit) over the bytes of a simulator's positions then velocities, then each soft
// obstacle's (a world without soft obstacles hashes as the body alone): any change of any bit
// shows. Used by the golden-hash and determinism tests.

#include <cstdint>
#include <span>

#include "softplan/sim/simulator.hpp"

namespace softplan::test_support {

inline std::uint64_t state_hash(const Simulator& sim) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&](std::span<const Vec3> values) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
    for (std::size_t b = 0; b < values.size_bytes(); ++b) {
      h ^= bytes[b];
      h *= 1099511628211ULL;
    }
  };
  mix(sim.positions());
  mix(sim.velocities());
  for (std::size_t i = 0; i < sim.soft_obstacle_count(); ++i) {
    mix(sim.soft_obstacle_positions(i));
    mix(sim.soft_obstacle_velocities(i));
  }
  return h;
}

}  // namespace softplan::test_support
