#include "sim/measured_step.hpp"

namespace softplan {

MaterialReading current_material(const Simulator& sim) {
  const MaterialReading* made = sim.material_reading();
  return made != nullptr ? *made : measure_material(sim.model(), sim.positions());
}

bool measured_step(Simulator& sim, double dt, const StepWatch& watch, MaterialReading& reading,
                   StepScratch& scratch) {
  if (watch.obstacles != nullptr) {
    const std::span<const Vec3> now = sim.positions();
    scratch.before.assign(now.begin(), now.end());
  }
  const double t0 = sim.time();
  if (!sim.step(dt).ok()) return false;
  reading = current_material(sim);
  if (watch.obstacles != nullptr) {
    measure_penetration(*watch.obstacles, scratch.before, sim.positions(), watch.margin,
                        reading.penetration, scratch.penetration, {watch.moving, t0, sim.time()});
  }
  return true;
}

}  // namespace softplan
