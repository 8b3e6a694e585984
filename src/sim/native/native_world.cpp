#include "sim/native/native_world.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "sim/snapshot_check.hpp"

namespace softplan::native {
namespace {

using Clock = std::chrono::steady_clock;

// FNV-1a over the 64-bit fingerprints, in order.
std::uint64_t mix(std::uint64_t hash, std::uint64_t value) {
  constexpr std::uint64_t kPrime = 1099511628211ULL;
  for (int byte = 0; byte < 8; ++byte) {
    hash ^= (value >> (8 * byte)) & 0xffU;
    hash *= kPrime;
  }
  return hash;
}

std::vector<const SoftBodyModel*> models_of(
    const std::unique_ptr<NativeSimulator>& robot,
    const std::vector<std::unique_ptr<NativeSimulator>>& obstacles) {
  std::vector<const SoftBodyModel*> models{&robot->model()};
  for (const auto& o : obstacles) models.push_back(&o->model());
  return models;
}

}  // namespace

std::uint64_t world_fingerprint(std::uint64_t robot, std::span<const std::uint64_t> obstacles) {
  constexpr std::uint64_t kOffset = 14695981039346656037ULL;
  // A tag first, so that a world never shares a fingerprint with its robot alone.
  std::uint64_t hash = mix(kOffset, 0x776f726c64ULL);  // "world"
  hash = mix(hash, robot);
  for (const std::uint64_t o : obstacles) hash = mix(hash, o);
  return hash;
}

NativeWorld::NativeWorld(std::unique_ptr<NativeSimulator> body,
                         std::vector<std::unique_ptr<NativeSimulator>> obstacles,
                         std::vector<std::string> names, double margin, int threads)
    : names_(std::move(names)), soft_contacts_(models_of(body, obstacles), margin) {
  bodies_.push_back(std::move(body));
  for (auto& o : obstacles) bodies_.push_back(std::move(o));
  std::size_t nodes = 0;
  for (const auto& b : bodies_) nodes += b->model().node_count();
  // No more threads than bodies: one body is never split across this pool (its own stages are).
  const int wanted = resolve_threads(threads, nodes);
  pool_ = std::make_unique<WorkerPool>(std::min(wanted, static_cast<int>(bodies_.size())));
  std::vector<std::uint64_t> fingerprints;
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    fingerprints.push_back(bodies_[b]->fingerprint());
  }
  fingerprint_ = world_fingerprint(robot().fingerprint(), fingerprints);
  starts_.resize(bodies_.size());
  views_.resize(bodies_.size());
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    starts_[b].resize(bodies_[b]->model().node_count());
  }
  collect_stats(0.0);
}

const SoftBodyModel* NativeWorld::soft_obstacle_model(std::size_t i) const {
  return i + 1 < bodies_.size() ? &bodies_[i + 1]->model() : nullptr;
}

std::span<const Vec3> NativeWorld::soft_obstacle_positions(std::size_t i) const {
  return i + 1 < bodies_.size() ? bodies_[i + 1]->positions() : std::span<const Vec3>();
}

std::span<const Vec3> NativeWorld::soft_obstacle_velocities(std::size_t i) const {
  return i + 1 < bodies_.size() ? bodies_[i + 1]->velocities() : std::span<const Vec3>();
}

const NativeSimulator* NativeWorld::soft_obstacle(std::size_t i) const {
  return i + 1 < bodies_.size() ? bodies_[i + 1].get() : nullptr;
}

int NativeWorld::threads() const {
  int most = pool_->threads();
  for (const auto& b : bodies_) most = std::max(most, b->threads());
  return most;
}

const StepStats& NativeWorld::last_stats() const {
  // The robot evaluates its strain on first read; so does the world, through it.
  stats_.max_spring_strain = robot().last_stats().max_spring_strain;
  return stats_;
}

bool NativeWorld::step_bodies(double dt) {
  // One block per body: it writes only that body's state and start. Every body steps, even after
  // another became unstable, so that which bodies moved never depends on the thread count.
  pool_->run(bodies_.size(), [&](std::size_t b) {
    const std::span<const Vec3> x = bodies_[b]->positions();
    std::copy(x.begin(), x.end(), starts_[b].begin());
    bodies_[b]->step(dt);
  });
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const SimStatus& s = bodies_[b]->status();
    if (s.ok()) continue;
    status_ = s;
    if (b > 0) {
      // The obstacle's node numbers are its own: the message names it, `node` means no robot node.
      status_.node = -1;
      status_.message = "soft obstacle `" + names_[b - 1] + "`: " + status_.message;
    }
    return false;
  }
  return true;
}

void NativeWorld::couple() {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    NativeSimulator& body = *bodies_[b];
    views_[b] = SoftBodyView{&body.model(), starts_[b], body.coupled_positions(),
                             body.coupled_velocities(), body.driven_node()};
  }
  soft_contacts_.resolve(views_);
  for (auto& body : bodies_) body->coupled_changed();
  soft_contact_count_ = soft_contacts_.node_contacts(0);
}

const SimStatus& NativeWorld::step(double dt) {
  if (!status_.ok()) return status_;
  if (!step_bodies(dt)) {
    collect_stats(0.0);
    return status_;
  }
  const Clock::time_point start = Clock::now();
  couple();
  collect_stats(std::chrono::duration<double>(Clock::now() - start).count());
  return status_;
}

void NativeWorld::collect_stats(double soft_seconds) {
  const StepStats& robot_stats = robot().last_stats();
  stats_ = robot_stats;
  // Each stage's time summed over the bodies, then the coupling.
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    const std::vector<StageTime>& stages = bodies_[b]->last_stats().stages;
    for (std::size_t s = 0; s < stages.size() && s < stats_.stages.size(); ++s) {
      stats_.stages[s].seconds += stages[s].seconds;
    }
  }
  stats_.stages.push_back({kSoftContactStage, soft_seconds});
  stats_.contact_count += soft_contact_count_;
  stats_.soft_contact_count = soft_contact_count_;
}

SimSnapshot NativeWorld::snapshot() const {
  SimSnapshot robot_snapshot = robot().snapshot();
  auto payload = std::make_shared<WorldSnapshotPayload>();
  payload->robot = std::move(robot_snapshot.backend_data);
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    payload->obstacles.push_back(bodies_[b]->snapshot());
  }
  return SimSnapshot{std::string(backend_name()), fingerprint_, std::move(robot_snapshot.state),
                     std::move(payload)};
}

SnapshotCheck NativeWorld::restore(const SimSnapshot& snapshot) {
  const auto* payload = dynamic_cast<const WorldSnapshotPayload*>(snapshot.backend_data.get());
  if (snapshot.backend == backend_name() && payload == nullptr) {
    return {"a snapshot of the body alone cannot restore into a world with " +
            std::to_string(soft_obstacle_count()) + " soft obstacles"};
  }
  SnapshotCheck check =
      check_snapshot(snapshot, backend_name(), fingerprint_, robot().model().node_count());
  if (!check.ok()) return check;
  if (payload->obstacles.size() != soft_obstacle_count()) {
    return {"the snapshot holds " + std::to_string(payload->obstacles.size()) +
            " soft obstacles for a world of " + std::to_string(soft_obstacle_count())};
  }
  // Every part is checked before anything changes: a refused snapshot leaves the world as it was.
  const SimSnapshot robot_snapshot{snapshot.backend, robot().fingerprint(), snapshot.state,
                                   payload->robot};
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    const SimSnapshot& o = payload->obstacles[b - 1];
    check = check_snapshot(o, backend_name(), bodies_[b]->fingerprint(),
                           bodies_[b]->model().node_count());
    if (!check.ok()) return {"soft obstacle `" + names_[b - 1] + "`: " + check.message};
  }
  check = robot().restore(robot_snapshot);
  if (!check.ok()) return check;
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    check = bodies_[b]->restore(payload->obstacles[b - 1]);
    if (!check.ok()) return {"soft obstacle `" + names_[b - 1] + "`: " + check.message};
  }
  status_ = SimStatus{};
  soft_contact_count_ = 0;
  collect_stats(0.0);
  return {};
}

}  // namespace softplan::native
