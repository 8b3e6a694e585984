// The backend registry.

#include <array>
#include <string>

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/backend_parts.hpp"
#include "sim/bullet/bullet_simulator.hpp"
#include "sim/native/native_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

using Maker = Result<std::unique_ptr<Simulator>> (*)(const Scene&,
                                                     std::shared_ptr<const SoftBodyModel>,
                                                     std::shared_ptr<const ObstacleField>,
                                                     std::shared_ptr<const MovingObstacles>);

struct BackendEntry {
  std::string_view name;
  Maker make;
};

// Registration: a new backend is its library (src/sim/<name>/, linked in src/sim/CMakeLists.txt)
// plus one line here and one in kBackendParts (simulator.hpp, its traits). The scene loader
// accepts any name; check_backend_name (run by `validate` and by every run before anything is
// built) is the one place that judges it, against this list.
constexpr std::array<BackendEntry, 2> kBackends{{
    {"native", &make_native_simulator},
    {"bullet", &make_bullet_simulator},
}};

constexpr bool same_names_as_parts() {
  if (kBackends.size() != std::size(kBackendParts)) return false;
  for (std::size_t i = 0; i < kBackends.size(); ++i)
    if (kBackends[i].name != kBackendParts[i].name) return false;
  return true;
}
static_assert(same_names_as_parts(), "kBackends and kBackendParts list different backends");

constexpr auto kBackendNames = [] {
  std::array<std::string_view, kBackends.size()> names{};
  for (std::size_t i = 0; i < kBackends.size(); ++i) names[i] = kBackends[i].name;
  return names;
}();

}  // namespace

std::span<const std::string_view> simulator_backend_names() { return kBackendNames; }

std::optional<Diagnostic> check_backend_name(std::string_view backend, const SourceLocation& where,
                                             const std::string& key) {
  for (const std::string_view name : kBackendNames) {
    if (name == backend) return std::nullopt;
  }
  std::string known;
  for (const std::string_view name : kBackendNames) {
    if (!known.empty()) known += ", ";
    known += name;
  }
  return make_error(where, key,
                    "unknown backend `" + std::string(backend) + "`; expected one of: " + known);
}

Result<std::unique_ptr<Simulator>> make_simulator(std::string_view backend, const Scene& scene,
                                                  std::shared_ptr<const SoftBodyModel> model,
                                                  std::shared_ptr<const ObstacleField> field,
                                                  std::shared_ptr<const MovingObstacles> moving) {
  for (const BackendEntry& entry : kBackends) {
    if (entry.name == backend)
      return entry.make(scene, std::move(model), std::move(field), std::move(moving));
  }
  return *check_backend_name(backend, scene.simulation.backend_location, "simulation.backend");
}

Result<std::unique_ptr<Simulator>> make_simulator(std::string_view backend, const Scene& scene,
                                                  SoftBodyModel model) {
  return make_simulator(backend, scene, std::make_shared<const SoftBodyModel>(std::move(model)),
                        std::make_shared<const ObstacleField>(scene.obstacles),
                        std::make_shared<const MovingObstacles>(scene.obstacles));
}

Result<std::unique_ptr<Simulator>> make_scene_simulator(std::string_view backend,
                                                        const Scene& scene) {
  Result<SoftBodyModel> model = build_soft_body_model(scene);
  if (!model.ok()) return Result<std::unique_ptr<Simulator>>::failure(model.diagnostics());
  std::vector<Diagnostic> notices = model.diagnostics();
  Result<std::unique_ptr<Simulator>> sim = make_simulator(backend, scene, std::move(model).value());
  sim.diagnostics().insert(sim.diagnostics().begin(), notices.begin(), notices.end());
  return sim;
}

}  // namespace softplan
