#pragma once
// Making a simulator: the backends of this build by name.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

// The backends this build knows, by name ("native", "bullet").
std::span<const std::string_view> simulator_backend_names();

// Whether `backend` names a backend of this build; the error lists the known ones, located at
// `where` (the scene's simulation.backend key, or a command-line flag as `key`).
[[nodiscard]] std::optional<Diagnostic> check_backend_name(std::string_view backend,
                                                           const SourceLocation& where,
                                                           const std::string& key);

// Makes a backend by name for the scene (its simulation settings) and the shared, constant model,
// obstacle field and moving obstacles (built once per run and shared with the planner and the
// monitor). An unknown name is an error listing the known ones.
Result<std::unique_ptr<Simulator>> make_simulator(std::string_view backend, const Scene& scene,
                                                  std::shared_ptr<const SoftBodyModel> model,
                                                  std::shared_ptr<const ObstacleField> field,
                                                  std::shared_ptr<const MovingObstacles> moving);
// The same, building the field and the moving obstacles from scene.obstacles (tests, benchmarks).
Result<std::unique_ptr<Simulator>> make_simulator(std::string_view backend, const Scene& scene,
                                                  SoftBodyModel model);

// build_soft_body_model(scene) then make_simulator: the body of scene.body at its start. The
// model's notices (a flipped mesh) come first among the diagnostics.
Result<std::unique_ptr<Simulator>> make_scene_simulator(std::string_view backend,
                                                        const Scene& scene);

}  // namespace softplan
