#include "sim/native/native_factory.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "scene/obstacle_field.hpp"
#include "sim/native/native_simulator.hpp"
#include "sim/native/native_world.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {
namespace {

// The robot beside one native simulator per soft obstacle, all with the scene's settings; each
// obstacle starts at rest (or at its body.velocity) with its own model.
Result<std::unique_ptr<Simulator>> make_native_world(const Scene& scene,
                                                     std::shared_ptr<const SoftBodyModel> robot,
                                                     const native::NativeSettings& settings,
                                                     std::shared_ptr<const ObstacleField> field) {
  std::vector<std::unique_ptr<native::NativeSimulator>> obstacles;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < scene.soft_obstacles.size(); ++i) {
    Result<SoftBodyModel> model = build_soft_obstacle_model(scene, i);
    if (!model.ok()) return Result<std::unique_ptr<Simulator>>::failure(model.diagnostics());
    native::NativeSettings own = settings;
    own.initial_velocity = scene.soft_obstacles[i].body.velocity;
    obstacles.push_back(std::make_unique<native::NativeSimulator>(
        std::make_shared<const SoftBodyModel>(std::move(model).value()), own, field));
    names.push_back(scene.soft_obstacles[i].name);
  }
  auto body =
      std::make_unique<native::NativeSimulator>(std::move(robot), settings, std::move(field));
  return std::unique_ptr<Simulator>(
      std::make_unique<native::NativeWorld>(std::move(body), std::move(obstacles), std::move(names),
                                            settings.contacts.margin, settings.threads));
}

}  // namespace

Result<std::unique_ptr<Simulator>> make_native_simulator(
    const Scene& scene, std::shared_ptr<const SoftBodyModel> shared_model,
    std::shared_ptr<const ObstacleField> field, std::shared_ptr<const MovingObstacles> moving) {
  const SoftBodyModel& model = *shared_model;
  const SourceLocation where{scene.source_path, 0, 0};
  const std::size_t n = model.node_count();
  if (n == 0 || model.faces.empty()) return make_error(where, "body.mesh", "the body has no nodes");
  if (model.masses.size() != n || model.inverse_masses.size() != n ||
      model.incident_face_count.size() != n) {
    return make_error(where, "body",
                      "inconsistent soft-body model (per-node arrays differ in size)");
  }
  for (const Vec3& p : model.rest_positions) {
    if (!is_finite(p)) return make_error(where, "body.mesh", "a body node is not finite");
  }
  if (model.gas_amount != 0.0 && !(model.rest_volume > 0.0)) {
    return make_error(where, "body.mesh", "a pressurised body needs a positive rest volume");
  }
  native::NativeSettings settings = native::NativeSettings::from_scene(scene);
  settings.moving = std::move(moving);
  if (scene.soft_obstacles.empty()) {
    return std::unique_ptr<Simulator>(std::make_unique<native::NativeSimulator>(
        std::move(shared_model), settings, std::move(field)));
  }
  return make_native_world(scene, std::move(shared_model), settings, std::move(field));
}

}  // namespace softplan
