#pragma once
// Internal: the native backend's entry point for the factory.

#include <memory>

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

// `model`, `field` and `moving` are the run's shared constant model, obstacle field and moving
// obstacles.
Result<std::unique_ptr<Simulator>> make_native_simulator(
    const Scene& scene, std::shared_ptr<const SoftBodyModel> model,
    std::shared_ptr<const ObstacleField> field, std::shared_ptr<const MovingObstacles> moving);

// The same with a model of its own and the scene's obstacles (tests, benchmarks).
inline Result<std::unique_ptr<Simulator>> make_native_simulator(const Scene& scene,
                                                                SoftBodyModel model) {
  return make_native_simulator(scene, std::make_shared<const SoftBodyModel>(std::move(model)),
                               std::make_shared<const ObstacleField>(scene.obstacles),
                               std::make_shared<const MovingObstacles>(scene.obstacles));
}

}  // namespace softplan
