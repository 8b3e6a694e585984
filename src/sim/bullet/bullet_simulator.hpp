#pragma once
// Internal: the Bullet backend's entry point for the factory. No Bullet header here.

#include <memory>

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

// `model` and `field` are the run's shared constant model and obstacle field. The moving
// obstacles are Bullet rigid bodies of the backend's own (built from scene.obstacles), so the
// run's shared set is not used.
Result<std::unique_ptr<Simulator>> make_bullet_simulator(
    const Scene& scene, std::shared_ptr<const SoftBodyModel> model,
    std::shared_ptr<const ObstacleField> field,
    std::shared_ptr<const MovingObstacles> moving = nullptr);

// The same with a model of its own and the scene's obstacles (tests, benchmarks).
inline Result<std::unique_ptr<Simulator>> make_bullet_simulator(const Scene& scene,
                                                                SoftBodyModel model) {
  return make_bullet_simulator(scene, std::make_shared<const SoftBodyModel>(std::move(model)),
                               std::make_shared<const ObstacleField>(scene.obstacles));
}

}  // namespace softplan
