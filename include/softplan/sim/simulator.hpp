#pragma once
/// @file
/// Simulator: the one interface both backends (native, bullet) implement. Followers and the
/// planning loop see only this. No backend header leaks through it.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "softplan/geometry/vec3.hpp"
#include "softplan/sim/sim_state.hpp"
#include "softplan/sim/step_stats.hpp"

namespace softplan {

/// The body model a simulator steps (opaque here: built and owned by the run).
struct SoftBodyModel;
/// A material reading of the body (opaque here: the run's monitor reads it).
struct MaterialReading;

/// Whether a snapshot fits a simulator; `message` says why not.
struct SnapshotCheck {
  std::string message;  ///< empty when it fits
  /// Whether the snapshot fits (message is empty).
  [[nodiscard]] bool ok() const { return message.empty(); }
};

/// A soft-body simulator: one body (a SoftBodyModel) among the scene's obstacles, stepped by a
/// time step, driven by external forces or a kinematic node, with bit-exact snapshots. A run
/// makes one (RunContext::simulator()); numerical trouble is a status (status()), never an
/// exception.
class Simulator {
 public:
  virtual ~Simulator() = default;                   ///< releases the backend's resources
  Simulator() = default;                            ///< for the backends' constructors
  Simulator(const Simulator&) = delete;             ///< not copyable (use snapshot())
  Simulator& operator=(const Simulator&) = delete;  ///< not copyable (use restore())

  /// The backend's name, as in simulator_backend_names() ("native", "bullet").
  [[nodiscard]] virtual std::string_view backend_name() const = 0;
  /// The constant body model this simulator steps (shared with the planner and the monitor).
  [[nodiscard]] virtual const SoftBodyModel& model() const = 0;

  /// Advances by dt seconds (one step). Returns the status after the step; an unstable simulator
  /// does nothing and returns its status again.
  virtual const SimStatus& step(double dt) = 0;

  [[nodiscard]] virtual std::span<const Vec3> positions() const = 0;   ///< #V node positions, m
  [[nodiscard]] virtual std::span<const Vec3> velocities() const = 0;  ///< #V node velocities, m/s
  /// The simulator's own clock, s (rewound by restore(), unlike the run's RunClock).
  [[nodiscard]] virtual double time() const = 0;
  /// Steps taken, as of the clock (rewound by restore()).
  [[nodiscard]] virtual std::int64_t step_count() const = 0;

  /// Per-node external forces (N) applied during the next step only; #V entries. Followers call
  /// this before every step.
  virtual void set_external_forces(std::span<const Vec3> forces) = 0;

  /// Drives `node` kinematically: from the next step on its position follows `target` (m) with
  /// velocity `velocity` (m/s) until released or driven elsewhere. The drag follower's lever.
  virtual void drive_node(std::int32_t node, const Vec3& target, const Vec3& velocity) = 0;
  /// Ends drive_node(): from the next step on the driven node moves freely again.
  virtual void release_driven_node() = 0;

  /// Everything needed to continue bit-exactly from here, tagged with this backend and model.
  [[nodiscard]] virtual SimSnapshot snapshot() const = 0;
  /// Restores a snapshot of this backend and model (check_snapshot); clears an unstable status.
  /// A foreign or mismatched snapshot changes nothing and comes back as an error.
  [[nodiscard]] virtual SnapshotCheck restore(const SimSnapshot& snapshot) = 0;

  /// What the last step measured (volume, pressure, strain, contacts, solver effort, stages).
  [[nodiscard]] virtual const StepStats& last_stats() const = 0;
  /// kOk, or the instability detected and where; stays unstable until restore().
  [[nodiscard]] virtual const SimStatus& status() const = 0;
  /// The material reading of the current positions when the backend made it anyway (Bullet
  /// judges a step's volume by it), else null; the run's monitor then measures itself.
  [[nodiscard]] virtual const MaterialReading* material_reading() const { return nullptr; }
  /// The threads one step uses (simulation.threads resolved for this body; 1 on a backend that
  /// steps on one thread). The result does not depend on it (docs/performance.md, "Threads").
  [[nodiscard]] virtual int threads() const { return 1; }

  // Soft obstacles: the scene's soft obstacles (scene.soft_obstacles, in file order), simulated in
  // the same step as the body, in contact with it and with each other; snapshot() and restore()
  // cover them too. A scene without soft obstacles has none.

  /// How many soft obstacles this simulator steps beside the body (0 without any).
  [[nodiscard]] virtual std::size_t soft_obstacle_count() const { return 0; }
  /// Obstacle i's constant model (null when i ≥ soft_obstacle_count()).
  [[nodiscard]] virtual const SoftBodyModel* soft_obstacle_model(std::size_t /*i*/) const {
    return nullptr;
  }
  /// Obstacle i's node positions, m (#V of its model; empty when i ≥ soft_obstacle_count()).
  [[nodiscard]] virtual std::span<const Vec3> soft_obstacle_positions(std::size_t /*i*/) const {
    return {};
  }
  /// Obstacle i's node velocities, m/s (#V of its model; empty when i ≥ soft_obstacle_count()).
  [[nodiscard]] virtual std::span<const Vec3> soft_obstacle_velocities(std::size_t /*i*/) const {
    return {};
  }
};

}  // namespace softplan
