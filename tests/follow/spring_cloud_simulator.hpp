#pragma once
// A test double for Simulator: the model's structural springs and nothing else (no pressure, no
// contacts, no gravity), semi-implicit Euler, with the driven-node semantics of the native
// backend. Small enough to reason about: a mass-proportional external force translates it
// rigidly (every node gets the same acceleration), so follower logic can be tested exactly.

#include <string>
#include <vector>

#include "sim/soft_body_model.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::testing {

class SpringCloudSimulator final : public Simulator {
 public:
  explicit SpringCloudSimulator(SoftBodyModel model) : model_(std::move(model)) {
    state_.positions = model_.rest_positions;
    state_.velocities.assign(model_.node_count(), Vec3{});
    forces_.assign(model_.node_count(), Vec3{});
    external_.assign(model_.node_count(), Vec3{});
  }

  // Test hook: the status turns unstable at this step count.
  std::int64_t fail_at_step = -1;
  // Global velocity drag (1/s): force −drag·m·v on every node, the damping a scene's contacts
  // and friction would otherwise provide.
  double drag = 0.0;

  [[nodiscard]] std::string_view backend_name() const override { return "spring_cloud"; }
  [[nodiscard]] const SoftBodyModel& model() const override { return model_; }

  const SimStatus& step(double dt) override {
    if (!status_.ok()) return status_;
    const std::size_t n = model_.node_count();
    for (std::size_t i = 0; i < n; ++i)
      forces_[i] = external_[i] - state_.velocities[i] * (drag * model_.masses[i]);
    if (driven_ >= 0) {
      state_.positions[driven_] = driven_target_;
      state_.velocities[driven_] = driven_velocity_;
    }
    for (const Spring& s : model_.springs) {
      const Vec3 d = state_.positions[s.i] - state_.positions[s.j];
      const double length = norm(d);
      if (!(length > 0.0)) continue;
      const Vec3 u = d / length;
      const double rel = dot(state_.velocities[s.i] - state_.velocities[s.j], u);
      const Vec3 f = -(s.stiffness * (length - s.rest_length) + s.damping * rel) * u;
      forces_[s.i] += f;
      forces_[s.j] -= f;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (static_cast<std::int32_t>(i) != driven_)
        state_.velocities[i] += forces_[i] * (model_.inverse_masses[i] * dt);
      state_.positions[i] += state_.velocities[i] * dt;
    }
    if (driven_ >= 0) driven_target_ = state_.positions[driven_];
    std::fill(external_.begin(), external_.end(), Vec3{});
    state_.time += dt;
    ++state_.step;
    if (state_.step == fail_at_step) {
      status_.code = SimStatusCode::kUnstable;
      status_.step = state_.step;
      status_.quantity = "test";
      status_.message = "unstable by request of the test";
    }
    return status_;
  }

  [[nodiscard]] std::span<const Vec3> positions() const override { return state_.positions; }
  [[nodiscard]] std::span<const Vec3> velocities() const override { return state_.velocities; }
  [[nodiscard]] double time() const override { return state_.time; }
  [[nodiscard]] std::int64_t step_count() const override { return state_.step; }
  void set_external_forces(std::span<const Vec3> forces) override {
    std::copy(forces.begin(), forces.end(), external_.begin());
  }
  void drive_node(std::int32_t node, const Vec3& target, const Vec3& velocity) override {
    driven_ = node;
    driven_target_ = target;
    driven_velocity_ = velocity;
  }
  void release_driven_node() override { driven_ = -1; }
  [[nodiscard]] SimSnapshot snapshot() const override {
    return {std::string(backend_name()), 0, state_, nullptr};
  }
  [[nodiscard]] SnapshotCheck restore(const SimSnapshot& snapshot) override {
    if (snapshot.backend != backend_name()) return {"not a spring-cloud snapshot"};
    state_ = snapshot.state;
    status_ = SimStatus{};
    driven_ = -1;
    return {};
  }
  [[nodiscard]] const StepStats& last_stats() const override { return stats_; }
  [[nodiscard]] const SimStatus& status() const override { return status_; }

  [[nodiscard]] std::int32_t driven_node() const { return driven_; }

 private:
  SoftBodyModel model_;
  SimState state_;
  std::vector<Vec3> forces_;
  std::vector<Vec3> external_;
  std::int32_t driven_ = -1;
  Vec3 driven_target_;
  Vec3 driven_velocity_;
  StepStats stats_;
  SimStatus status_;
};

}  // namespace softplan::testing
