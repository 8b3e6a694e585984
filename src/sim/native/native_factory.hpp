#pragma once
// Internal: the native backend's entry point for the factory.

#include <memory>

#include "softplan/base/result.hpp"
#include "softplan/sim/simulator.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

// `model` and `field` are the run's shared constant model and obstacle field.
Result<std::unique_ptr<Simulator>> make_native_simulator(
    const Scene& scene, std::shared_ptr<const SoftBodyModel> model,
    std::shared_ptr<const ObstacleField> field);

// The same with a model of its own and the scene's obstacles (tests, benchmarks).
inline Result<std::unique_ptr<Simulator>> make_native_simulator(const Scene& scene,
                                                                SoftBodyModel model) {
  return make_native_simulator(scene, std::make_shared<const SoftBodyModel>(std::move(model)),
                               std::make_shared<const ObstacleField>(scene.obstacles));
}

}  // namespace softplan
