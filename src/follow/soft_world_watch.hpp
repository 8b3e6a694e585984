#pragma once
// The soft obstacles' part of every step's measure: each obstacle's material reading against its
// own limits (SoftObstacle::limits) and the robot's crossings of each soft surface
// (soft_penetration.hpp), added to the robot's reading. Only a simulator with soft obstacles is
// watched: a world without any costs nothing and changes nothing.

#include <cstdint>
#include <span>
#include <vector>

#include "sim/material_monitor.hpp"
#include "sim/measured_step.hpp"
#include "sim/soft_penetration.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

class SoftWorldWatch {
 public:
  // `obstacles`: the scene's, whose limits judge the simulator's obstacles of the same index (an
  // obstacle beyond the span has no limits); `slack`: m, the crossings' slack (the run passes
  // simulation.contact_margin).
  SoftWorldWatch(std::span<const SoftObstacle> obstacles, double slack)
      : obstacles_(obstacles), slack_(slack) {}

  // Whether `sim` has anything to watch.
  [[nodiscard]] static bool applies(const Simulator& sim) { return sim.soft_obstacle_count() > 0; }

  // Remembers the world as it is: the start of the next step (a world moved since the last
  // measure(), by a restore, forgets which robot nodes were inside or behind a soft surface).
  void remember(const Simulator& sim);

  // Measures the world now into reading.soft_obstacles and judges it by the limits
  // (reading.broken_obstacle: the first obstacle that broke one, -1 none); when `stepped` (one
  // step since the state remember() or the last measure() saw), adds the step's crossings of
  // each soft surface to reading.penetration. Remembers the new state. Returns the first broken
  // limit's violation (kNone when none).
  MaterialViolation measure(const Simulator& sim, MaterialReading& reading, bool stepped);

  // From now on each obstacle is held to its limits, except one already beyond a limit in
  // `start` (still ringing from an earlier push, or pressed by a body that stopped there): that
  // one is held to not getting worse than `start` (a segment answers for the damage it does,
  // not for the damage it found).
  void hold_from(std::span<const SoftObstacleReading> start);

 private:
  std::span<const SoftObstacle> obstacles_;
  std::vector<SoftObstacleLimits> held_;  // hold_from's limits; empty: the obstacles' own
  double slack_ = 0.0;
  bool remembered_ = false;
  std::vector<Vec3> robot_;                      // the robot's positions remembered
  std::vector<std::vector<Vec3>> bodies_;        // each obstacle's positions remembered
  std::vector<std::uint8_t> closed_;             // per obstacle: its surface encloses a volume
  std::vector<SoftPenetrationScratch> scratch_;  // per obstacle: its remembered entries
  bool continues_ = false;  // the remembered state is where the last measure() left the world
};

// measured_step, then (when `world` is not null and the simulator has soft obstacles) the soft
// world's measure of the step into `reading`; `violation` gets the soft obstacles' verdict.
bool watched_step(Simulator& sim, double dt, const StepWatch& watch, SoftWorldWatch* world,
                  MaterialReading& reading, StepScratch& scratch, MaterialViolation& violation);

}  // namespace softplan
