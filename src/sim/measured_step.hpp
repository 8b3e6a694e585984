#pragma once
// One simulator step and the measurement every stepping loop makes of it (the followers, the
// kinodynamic propagation and replay, the planning loop's holds): the material reading of the new
// positions and, when obstacles are watched, the step's honest penetration against the static and
// the moving ones (material_monitor.hpp).

#include <vector>

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/material_monitor.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

struct StepWatch {
  const ObstacleField* obstacles = nullptr;  // null: no penetration is measured
  const MovingObstacles* moving = nullptr;   // may be null
  double margin = 0.0;                       // m, measure_penetration's margin
};

// Buffers kept between steps (nothing is allocated once they have grown).
struct StepScratch {
  std::vector<Vec3> before;  // #V, the positions at the step's start
  PenetrationScratch penetration;
};

// measure_material of the simulator's current positions, measured once per state: the
// backend's own reading when it made one (Simulator::material_reading).
[[nodiscard]] MaterialReading current_material(const Simulator& sim);

// Steps `sim` by dt (its external forces already set) and measures the new state into
// `reading`. False when the step failed (sim.status() says why); `reading` is then untouched.
bool measured_step(Simulator& sim, double dt, const StepWatch& watch, MaterialReading& reading,
                   StepScratch& scratch);

}  // namespace softplan
