#pragma once
// Internal: the Bullet backend's entry point for the factory. No Bullet header here.

#include <memory>

#include "softplan/base/result.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

Result<std::unique_ptr<Simulator>> make_bullet_simulator(const Scene& scene, SoftBodyModel model);

}  // namespace softplan
