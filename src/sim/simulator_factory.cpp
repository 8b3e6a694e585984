#include <array>
#include <string>

#include "sim/bullet/bullet_factory.hpp"
#include "sim/native/native_factory.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

using Maker = Result<std::unique_ptr<Simulator>> (*)(const Scene&, SoftBodyModel);

struct BackendEntry {
  std::string_view name;
  Maker make;
};

// Registration: a new backend is one line here plus its library in src/sim/CMakeLists.txt.
constexpr std::array<BackendEntry, 2> kBackends{{
    {"native", &make_native_simulator},
    {"bullet", &make_bullet_simulator},
}};

constexpr std::array<std::string_view, kBackends.size()> kBackendNames{kBackends[0].name,
                                                                       kBackends[1].name};

}  // namespace

std::span<const std::string_view> simulator_backend_names() { return kBackendNames; }

Result<std::unique_ptr<Simulator>> make_simulator(std::string_view backend, const Scene& scene,
                                                  SoftBodyModel model) {
  for (const BackendEntry& entry : kBackends) {
    if (entry.name == backend) return entry.make(scene, std::move(model));
  }
  std::string known;
  for (const BackendEntry& entry : kBackends) {
    if (!known.empty()) known += ", ";
    known += entry.name;
  }
  return make_error({scene.source_path, 0, 0}, "simulation.backend",
                    "unknown backend `" + std::string(backend) + "`; expected one of: " + known);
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
