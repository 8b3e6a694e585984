#pragma once
// Simulator: the one interface both backends (native, bullet) implement. Followers and the
// planning loop see only this. No backend header leaks through it.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "softplan/base/result.hpp"
#include "softplan/scene/obstacle_field.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/sim_state.hpp"
#include "softplan/sim/soft_body_model.hpp"
#include "softplan/sim/step_stats.hpp"

namespace softplan {

// Whether a snapshot fits a simulator; `message` says why not.
struct SnapshotCheck {
  std::string message;  // empty when it fits
  [[nodiscard]] bool ok() const { return message.empty(); }
};

// The one check every backend's restore() makes first: same backend, same model (fingerprint),
// #V positions and velocities, a finite clock.
[[nodiscard]] SnapshotCheck check_snapshot(const SimSnapshot& snapshot, std::string_view backend,
                                           std::uint64_t model_fingerprint, std::size_t nodes);

class Simulator {
 public:
  virtual ~Simulator() = default;
  Simulator() = default;
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  [[nodiscard]] virtual std::string_view backend_name() const = 0;
  [[nodiscard]] virtual const SoftBodyModel& model() const = 0;

  // Advances by dt seconds (one step). Returns the status after the step; an unstable simulator
  // does nothing and returns its status again.
  virtual const SimStatus& step(double dt) = 0;

  [[nodiscard]] virtual std::span<const Vec3> positions() const = 0;   // #V
  [[nodiscard]] virtual std::span<const Vec3> velocities() const = 0;  // #V
  [[nodiscard]] virtual double time() const = 0;
  [[nodiscard]] virtual std::int64_t step_count() const = 0;

  // Per-node external forces (N) applied during the next step only; #V entries. Followers call
  // this before every step.
  virtual void set_external_forces(std::span<const Vec3> forces) = 0;

  // Drives `node` kinematically: from the next step on its position follows `target` (m) with
  // velocity `velocity` (m/s) until released or driven elsewhere. The drag follower's lever.
  virtual void drive_node(std::int32_t node, const Vec3& target, const Vec3& velocity) = 0;
  virtual void release_driven_node() = 0;

  [[nodiscard]] virtual SimSnapshot snapshot() const = 0;
  // Restores a snapshot of this backend and model (check_snapshot); clears an unstable status.
  // A foreign or mismatched snapshot changes nothing and comes back as an error.
  [[nodiscard]] virtual SnapshotCheck restore(const SimSnapshot& snapshot) = 0;

  [[nodiscard]] virtual const StepStats& last_stats() const = 0;
  [[nodiscard]] virtual const SimStatus& status() const = 0;
};

// The backends as parts: what a backend is, for the code that must treat backends differently
// (the stable-step estimate, the run's warnings). The factories are zipped to this table in
// src/sim/simulator_factory.cpp, which checks at compile time that both list the same names in
// the same order; a backend is its library (src/sim/<name>/) plus one line in each.
struct BackendTraits {
  // Steps with simulation.integrator; false: like semi-implicit Euler whatever it says (Bullet).
  bool honours_integrator = true;
  // Splits a step into sub-steps so that nodes do not pass through thin obstacles (reported).
  bool substeps_thin_obstacles = false;
};
struct BackendPart {
  std::string_view name;  // simulation.backend, as the scene file spells it
  BackendTraits traits;
};
inline constexpr BackendPart kBackendParts[] = {
    {"native", {}},
    {"bullet", {.honours_integrator = false, .substeps_thin_obstacles = true}},
};
// The traits of `backend` (a default BackendTraits for a name the table does not hold).
[[nodiscard]] constexpr BackendTraits backend_traits(std::string_view backend) {
  for (const BackendPart& part : kBackendParts)
    if (part.name == backend) return part.traits;
  return {};
}

// The backends this build knows, by name ("native", "bullet").
std::span<const std::string_view> simulator_backend_names();

// Whether `backend` names a backend of this build; the error lists the known ones, located at
// `where` (the scene's simulation.backend key, or a command-line flag as `key`).
[[nodiscard]] std::optional<Diagnostic> check_backend_name(std::string_view backend,
                                                           const SourceLocation& where,
                                                           const std::string& key);

// Makes a backend by name for the scene (its simulation settings) and the shared, constant model
// and obstacle field (built once per run and shared with the planner and the monitor). An
// unknown name is an error listing the known ones.
Result<std::unique_ptr<Simulator>> make_simulator(std::string_view backend, const Scene& scene,
                                                  std::shared_ptr<const SoftBodyModel> model,
                                                  std::shared_ptr<const ObstacleField> field);
// The same, building the field from scene.obstacles (tests, benchmarks).
Result<std::unique_ptr<Simulator>> make_simulator(std::string_view backend, const Scene& scene,
                                                  SoftBodyModel model);

// build_soft_body_model(scene) then make_simulator: the body of scene.body at its start. The
// model's notices (a flipped mesh) come first among the diagnostics.
Result<std::unique_ptr<Simulator>> make_scene_simulator(std::string_view backend,
                                                        const Scene& scene);

}  // namespace softplan
