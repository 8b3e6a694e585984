#pragma once
// The native backend's soft world: the robot and the scene's soft obstacles stepped together
// (docs/simulator.md, "Soft worlds"). Each body is a NativeSimulator of its own (the same dt,
// integrator, gravity, drag, rigid obstacles and contacts, its own pressure, springs, bending,
// pinned nodes and dt: auto sub-steps); after all of them have stepped, the `soft_contacts` stage
// couples them (SoftContactStage). The bodies step at the same time over the world's own pool
// (simulation.threads resolved for all their nodes together): each writes only its own state, and
// the first body in order that became unstable is the world's status, so the result is the same
// at any thread count. The Simulator interface speaks of the robot (body 0); the
// obstacles are reached through soft_obstacle_*. A scene without soft obstacles never builds a
// world: the single-body simulator and its results stay as they were.

#include <memory>
#include <string>
#include <vector>

#include "sim/native/native_simulator.hpp"
#include "sim/native/soft_contacts.hpp"
#include "sim/worker_pool.hpp"

namespace softplan::native {

// A world snapshot's payload: the robot's own payload and each obstacle's snapshot.
struct WorldSnapshotPayload final : SnapshotPayload {
  std::shared_ptr<const SnapshotPayload> robot;
  std::vector<SimSnapshot> obstacles;
};

// The fingerprint of a world: the robot's and each obstacle's model fingerprint, combined in order.
[[nodiscard]] std::uint64_t world_fingerprint(std::uint64_t robot,
                                              std::span<const std::uint64_t> obstacles);

class NativeWorld final : public Simulator {
 public:
  // `body` (the robot) and every element of `obstacles` are built; `names` are the obstacles' names
  // (for messages); `margin` is the contact margin of the soft contacts (m); `threads` is
  // simulation.threads (0: auto, resolved for the bodies' nodes together).
  NativeWorld(std::unique_ptr<NativeSimulator> body,
              std::vector<std::unique_ptr<NativeSimulator>> obstacles,
              std::vector<std::string> names, double margin, int threads);

  [[nodiscard]] std::string_view backend_name() const override { return "native"; }
  [[nodiscard]] const SoftBodyModel& model() const override { return robot().model(); }
  const SimStatus& step(double dt) override;
  [[nodiscard]] std::span<const Vec3> positions() const override { return robot().positions(); }
  [[nodiscard]] std::span<const Vec3> velocities() const override { return robot().velocities(); }
  [[nodiscard]] double time() const override { return robot().time(); }
  [[nodiscard]] std::int64_t step_count() const override { return robot().step_count(); }
  void set_external_forces(std::span<const Vec3> forces) override {
    robot().set_external_forces(forces);
  }
  void drive_node(std::int32_t node, const Vec3& target, const Vec3& velocity) override {
    robot().drive_node(node, target, velocity);
  }
  void release_driven_node() override { robot().release_driven_node(); }
  [[nodiscard]] SimSnapshot snapshot() const override;
  [[nodiscard]] SnapshotCheck restore(const SimSnapshot& snapshot) override;
  [[nodiscard]] const StepStats& last_stats() const override;
  [[nodiscard]] const SimStatus& status() const override { return status_; }
  // The most threads a step uses: the bodies stepped at once, or one body's own stages.
  [[nodiscard]] int threads() const override;

  [[nodiscard]] std::size_t soft_obstacle_count() const override { return bodies_.size() - 1; }
  [[nodiscard]] const SoftBodyModel* soft_obstacle_model(std::size_t i) const override;
  [[nodiscard]] std::span<const Vec3> soft_obstacle_positions(std::size_t i) const override;
  [[nodiscard]] std::span<const Vec3> soft_obstacle_velocities(std::size_t i) const override;

  // Obstacle i's simulator (its own stats, status); null when i ≥ soft_obstacle_count().
  [[nodiscard]] const NativeSimulator* soft_obstacle(std::size_t i) const;

 private:
  static constexpr std::string_view kSoftContactStage = "soft_contacts";

  [[nodiscard]] NativeSimulator& robot() { return *bodies_.front(); }
  [[nodiscard]] const NativeSimulator& robot() const { return *bodies_.front(); }
  // Steps every body by dt; false (status_ set) when one of them became unstable.
  bool step_bodies(double dt);
  void couple();
  void collect_stats(double soft_seconds);

  std::vector<std::unique_ptr<NativeSimulator>> bodies_;  // the robot first
  std::unique_ptr<WorkerPool> pool_;                      // steps the bodies at once
  std::vector<std::string> names_;                        // the obstacles'
  std::uint64_t fingerprint_ = 0;
  SoftContactStage soft_contacts_;
  std::vector<std::vector<Vec3>> starts_;  // each body's positions at the step's start
  std::vector<SoftBodyView> views_;
  mutable StepStats stats_;
  std::int32_t soft_contact_count_ = 0;  // of the robot's nodes, the last step
  SimStatus status_;
};

}  // namespace softplan::native
