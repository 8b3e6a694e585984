#include "sim/native/native_factory.hpp"

#include <memory>
#include <utility>

#include "scene/obstacle_field.hpp"
#include "sim/native/native_simulator.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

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
  return std::unique_ptr<Simulator>(std::make_unique<native::NativeSimulator>(
      std::move(shared_model), settings, std::move(field)));
}

}  // namespace softplan
