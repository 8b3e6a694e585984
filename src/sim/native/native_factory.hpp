#pragma once
// Internal: the native backend's entry point for the factory.

#include <memory>

#include "softplan/base/result.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

Result<std::unique_ptr<Simulator>> make_native_simulator(const Scene& scene, SoftBodyModel model);

}  // namespace softplan
