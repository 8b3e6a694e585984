#pragma once
// A test double for Simulator: the model's structural springs and nothing else (no pressure, no
// contacts, no gravity), semi-implicit Euler, with the driven-node semantics of the native
// backend. Small enough to reason about: a mass-proportional external force translates it
// rigidly (every node gets the same acceleration), so follower logic can be tested exactly.
//
// Soft obstacles (add_soft_obstacle): more spring clouds stepped beside the body, pinned nodes
// held. Their only contact with the body is a kinematic push: after each step, an obstacle node
// closer than `push_radius` to the body's centroid is moved out radially to that distance (its
// velocity zeroed), so a body that passes through an obstacle deforms it and the run layer's
// world monitor can be tested without a real backend. Snapshots cover every body.

#include <memory>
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
  // m: the body's reach into the soft obstacles (0: no contact).
  double push_radius = 0.0;

  // Adds a soft obstacle stepped like the body (its own springs, its pinned nodes held).
  void add_soft_obstacle(SoftBodyModel model) {
    Cloud cloud;
    cloud.positions = model.rest_positions;
    cloud.velocities.assign(model.node_count(), Vec3{});
    cloud.model = std::make_shared<const SoftBodyModel>(std::move(model));
    clouds_.push_back(std::move(cloud));
  }
  [[nodiscard]] std::size_t soft_obstacle_count() const override { return clouds_.size(); }
  [[nodiscard]] const SoftBodyModel* soft_obstacle_model(std::size_t i) const override {
    return i < clouds_.size() ? clouds_[i].model.get() : nullptr;
  }
  [[nodiscard]] std::span<const Vec3> soft_obstacle_positions(std::size_t i) const override {
    return i < clouds_.size() ? std::span<const Vec3>(clouds_[i].positions)
                              : std::span<const Vec3>{};
  }
  [[nodiscard]] std::span<const Vec3> soft_obstacle_velocities(std::size_t i) const override {
    return i < clouds_.size() ? std::span<const Vec3>(clouds_[i].velocities)
                              : std::span<const Vec3>{};
  }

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
    for (Cloud& cloud : clouds_) step_cloud(cloud, dt);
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
    std::shared_ptr<const SnapshotPayload> payload;
    if (!clouds_.empty()) {
      auto world = std::make_shared<WorldPayload>();
      for (const Cloud& c : clouds_) world->states.push_back({c.positions, c.velocities});
      payload = std::move(world);
    }
    return {std::string(backend_name()), 0, state_, std::move(payload)};
  }
  [[nodiscard]] SnapshotCheck restore(const SimSnapshot& snapshot) override {
    if (snapshot.backend != backend_name()) return {"not a spring-cloud snapshot"};
    const auto* world = dynamic_cast<const WorldPayload*>(snapshot.backend_data.get());
    if (world == nullptr && !clouds_.empty()) return {"the snapshot has no soft obstacles"};
    if (world != nullptr) {
      if (world->states.size() != clouds_.size())
        return {"the snapshot's soft obstacles are not this simulator's"};
      for (std::size_t i = 0; i < clouds_.size(); ++i) {
        clouds_[i].positions = world->states[i].positions;
        clouds_[i].velocities = world->states[i].velocities;
      }
    }
    state_ = snapshot.state;
    status_ = SimStatus{};
    driven_ = -1;
    return {};
  }
  [[nodiscard]] const StepStats& last_stats() const override { return stats_; }
  [[nodiscard]] const SimStatus& status() const override { return status_; }

  [[nodiscard]] std::int32_t driven_node() const { return driven_; }

 private:
  struct Cloud {
    std::shared_ptr<const SoftBodyModel> model;
    std::vector<Vec3> positions;
    std::vector<Vec3> velocities;
  };
  struct CloudState {
    std::vector<Vec3> positions;
    std::vector<Vec3> velocities;
  };
  struct WorldPayload final : SnapshotPayload {
    std::vector<CloudState> states;
  };

  // Springs and drag, semi-implicit Euler, pinned nodes held; then the body's push.
  void step_cloud(Cloud& cloud, double dt) {
    const SoftBodyModel& m = *cloud.model;
    std::vector<Vec3> f(m.node_count());
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = -cloud.velocities[i] * (drag * m.masses[i]);
    for (const Spring& s : m.springs) {
      const Vec3 d = cloud.positions[s.i] - cloud.positions[s.j];
      const double length = norm(d);
      if (!(length > 0.0)) continue;
      const Vec3 u = d / length;
      const double rel = dot(cloud.velocities[s.i] - cloud.velocities[s.j], u);
      const Vec3 fs = -(s.stiffness * (length - s.rest_length) + s.damping * rel) * u;
      f[s.i] += fs;
      f[s.j] -= fs;
    }
    const Vec3 centre = mass_centroid_of_body();
    for (std::size_t i = 0; i < f.size(); ++i) {
      cloud.velocities[i] += f[i] * (m.inverse_masses[i] * dt);
      cloud.positions[i] += cloud.velocities[i] * dt;
      const bool pinned = !m.pinned.empty() && m.pinned[i] != 0;
      const Vec3 out = cloud.positions[i] - centre;
      const double r = norm(out);
      if (pinned || !(push_radius > 0.0) || !(r < push_radius) || !(r > 0.0)) continue;
      cloud.positions[i] = centre + out * (push_radius / r);
      cloud.velocities[i] = Vec3{};
    }
  }
  [[nodiscard]] Vec3 mass_centroid_of_body() const {
    Vec3 sum;
    for (std::size_t i = 0; i < state_.positions.size(); ++i)
      sum += state_.positions[i] * model_.masses[i];
    return model_.total_mass > 0.0 ? sum / model_.total_mass : Vec3{};
  }

  std::vector<Cloud> clouds_;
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
