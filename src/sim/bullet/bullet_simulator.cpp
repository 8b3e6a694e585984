// The Bullet backend: one btSoftBody with pressure (kPR) in a btSoftRigidDynamicsWorld with the
// classic solver, built node by node from the SoftBodyModel. Bullet's pipeline per step
// (btSoftBody.cpp @3.24): v += g·dt; f += pressure; q = x; v += f·w·dt; x += v·dt; detect
// contacts; `piterations` Gauss–Seidel passes over contacts and links; v = (x − q)/dt·(1 − kDP);
// refresh normals. See docs/backends.md.

// Copying btSoftBody::RContact (sorting contacts below) trips -Wmaybe-uninitialized on members
// Bullet leaves unset (t1, t2, unused by the classic solver). GCC judges the pragma state at the
// header line the warning points to, so the suppression wraps the includes.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <BulletSoftBody/btDefaultSoftBodySolver.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "geometry/measures.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/bullet/bullet_parameters.hpp"
#include "sim/bullet/bullet_simulator.hpp"
#include "sim/bullet/impact_contacts.hpp"
#include "sim/bullet/local_frame.hpp"
#include "sim/bullet/mesh_contacts.hpp"
#include "sim/bullet/soft_contacts.hpp"
#include "sim/material_monitor.hpp"
#include "sim/snapshot_check.hpp"
#include "sim/unstable_status.hpp"

namespace softplan {
namespace {

static_assert(sizeof(btScalar) == sizeof(double),
              "the Bullet backend needs bullet-float64 (BT_USE_DOUBLE_PRECISION)");

btVector3 to_bt(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 from_bt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btMatrix3x3 to_bt(const Mat3& m) {
  return {m.rows[0].x, m.rows[0].y, m.rows[0].z, m.rows[1].x, m.rows[1].y,
          m.rows[1].z, m.rows[2].x, m.rows[2].y, m.rows[2].z};
}

// Rotation taking the local +y axis onto the unit vector n (Rodrigues about y × n).
btMatrix3x3 rotation_from_y_to(const Vec3& n) {
  const Vec3 y{0, 1, 0};
  const Vec3 axis = cross(y, n);
  const double s = norm(axis);
  const double c = dot(y, n);
  if (s < 1e-12) {
    return c > 0 ? btMatrix3x3::getIdentity() : btMatrix3x3(1, 0, 0, 0, -1, 0, 0, 0, -1);
  }
  btQuaternion q(to_bt(axis / s), std::atan2(s, c));
  return btMatrix3x3(q);
}

// Contacts are found by walking Bullet's node tree, whose shape depends on the history of the
// body; sorting them by node makes the Gauss–Seidel order, and so the result, depend on the state
// alone (a restored snapshot continues bit-exactly). Mesh obstacles' contacts are added here,
// after Bullet's own detection (mesh_contacts.hpp says why Bullet's are not used), and impacts
// are made inelastic (impact_contacts.hpp says why).
class OrderedSoftBodySolver final : public btDefaultSoftBodySolver {
 public:
  explicit OrderedSoftBodySolver(btSoftBody** body) : body_(body) {}
  void set_mesh_contacts(const bullet::MeshContacts* contacts) { mesh_contacts_ = contacts; }
  void set_impact_speed(double speed) { impact_speed_ = speed; }
  // A soft obstacle solved with the body: the same rigid-contact treatment, its own threshold.
  void add_obstacle(btSoftBody* body, double impact_speed) {
    obstacles_.push_back({body, impact_speed, {}});
  }
  void solveConstraints(btScalar solverdt) override {
    if (*body_ != nullptr) {
      if (mesh_contacts_ != nullptr) mesh_contacts_->add_contacts(**body_);
      sort_contacts(**body_);
      bullet::soften_impacts(**body_, impact_speed_, impacts_);
    }
    if (obstacles_.empty()) {
      btDefaultSoftBodySolver::solveConstraints(solverdt);
      return;
    }
    solve_world(solverdt);
  }
  // The contacts of the last solve that soften_impacts changed (indices into m_rcontacts).
  [[nodiscard]] std::span<const int> impacts() const { return impacts_; }
  [[nodiscard]] std::span<const int> obstacle_impacts(std::size_t i) const {
    return obstacles_[i].impacts;
  }
  // Every soft body of the world, the robot first (Bullet's solve order: the order added).
  [[nodiscard]] std::span<btSoftBody* const> world_bodies() const { return world_bodies_; }
  // How many node–face contacts the robot's nodes made in the last solve.
  [[nodiscard]] int robot_soft_contacts() const {
    return *body_ != nullptr ? (*body_)->m_scontacts.size() : 0;
  }

 private:
  // By node, then obstacle (its index, kept in the rigid body's user index: pointers differ from
  // run to run), then the contact plane (a node can touch several triangles of one mesh); the
  // sort is not stable, so the key must be total.
  static void sort_contacts(btSoftBody& body) {
    const btSoftBody::Node* base = &body.m_nodes[0];
    body.m_rcontacts.quickSort(
        [base](const btSoftBody::RContact& a, const btSoftBody::RContact& b) {
          const auto key = [base](const btSoftBody::RContact& c) {
            const btVector3& n = c.m_cti.m_normal;
            return std::make_tuple(c.m_node - base, c.m_cti.m_colObj->getUserIndex(), n.x(), n.y(),
                                   n.z(), c.m_cti.m_offset);
          };
          return key(a) < key(b);
        });
  }

  // The soft world's solve: each obstacle's rigid contacts as the robot's, the node–face contacts
  // in an order of the state alone, and velocities refreshed once every body has been solved
  // (soft_contacts.hpp says why).
  void solve_world(btScalar solverdt) {
    for (SolvedObstacle& o : obstacles_) {
      if (mesh_contacts_ != nullptr) mesh_contacts_->add_contacts(*o.body);
      sort_contacts(*o.body);
      bullet::soften_impacts(*o.body, o.impact_speed, o.impacts);
    }
    world_bodies_.clear();
    world_bodies_.push_back(*body_);
    for (const SolvedObstacle& o : obstacles_) world_bodies_.push_back(o.body);
    bullet::sort_soft_contacts(world_bodies_);
    btDefaultSoftBodySolver::solveConstraints(solverdt);
    bullet::refresh_velocities(world_bodies_);
  }

  struct SolvedObstacle {
    btSoftBody* body;
    double impact_speed;  // m/s
    std::vector<int> impacts;
  };

  btSoftBody** body_;
  const bullet::MeshContacts* mesh_contacts_ = nullptr;
  double impact_speed_ = 0.0;  // m/s
  std::vector<int> impacts_;
  std::vector<SolvedObstacle> obstacles_;
  std::vector<btSoftBody*> world_bodies_;
};

// What a snapshot keeps besides SimState: Bullet's previous positions and pressure normals, and
// the levers in force (as the native backend does): the driven node and pending forces.
struct BulletSnapshotData final : SnapshotPayload {
  std::vector<btVector3> current;   // m_x, in Bullet's frame: world − origin rounds
  std::vector<btVector3> previous;  // m_q
  std::vector<btVector3> normals;   // m_n
  std::int32_t driven_node = -1;
  Vec3 drive_position;
  Vec3 drive_velocity;
  std::vector<Vec3> pending_forces;
  // One per soft obstacle, in scene order: the same per node, plus the velocities (SimState
  // holds the robot's only); empty for a scene without soft obstacles.
  struct Obstacle {
    std::uint64_t fingerprint = 0;
    std::vector<btVector3> current, previous, normals, velocities;
    bullet::TreeVolumes trees;
  };
  std::vector<Obstacle> obstacles;
  bullet::TreeVolumes robot_trees;  // the robot's leaves (soft_contacts.hpp); in a soft world only
};

// The snapshot fingerprint of a soft world: the robot's model and each obstacle's, in order (a
// scene without soft obstacles keeps the robot's own, as before).
std::uint64_t world_fingerprint(std::uint64_t robot, std::span<const std::uint64_t> obstacles) {
  std::uint64_t h = robot;
  for (const std::uint64_t f : obstacles) h = (h ^ f) * 0x100000001b3ULL;
  return h;
}

constexpr double kBoxMargin = 0.005;  // m

// One node as a step may have to be undone to.
struct NodeState {
  btVector3 x, v, q, n;
};

constexpr std::string_view kStageSolve = "bullet_step";
constexpr std::string_view kStageMonitor = "monitor";

class BulletSimulator final : public Simulator {
 public:
  // One soft obstacle: its constant model and the Bullet parameters mapped from it.
  struct ObstacleSetup {
    std::shared_ptr<const SoftBodyModel> model;
    bullet::BulletParameters params;
    Vec3 velocity;  // m/s, of every free node at t = 0
  };

  BulletSimulator(const Scene& scene, std::shared_ptr<const SoftBodyModel> model,
                  std::shared_ptr<const ObstacleField> field, bullet::BulletParameters params,
                  std::vector<ObstacleSetup> soft = {})
      : shared_model_(std::move(model)),
        model_(*shared_model_),
        model_fingerprint_(model_fingerprint(model_)),
        params_(std::move(params)),
        settings_(scene.simulation),
        field_(std::move(field)),
        obstacles_(*field_),
        frame_(bullet::LocalFrame::for_bounds(scene.world.bounds)) {
    build_world(scene);
    build_body(scene);
    build_obstacles(std::move(soft));
    read_back();
    update_stats(std::chrono::steady_clock::duration{}, 0);
  }

  ~BulletSimulator() override {
    // Bullet's teardown order: soft body, rigid bodies, shapes, world, solvers, broadphase,
    // dispatcher, configuration.
    for (SoftObstacleBody& o : soft_) {
      world_->removeSoftBody(o.body);
      delete o.body;
      o.body = nullptr;
    }
    if (body_ != nullptr) {
      world_->removeSoftBody(body_);
      delete body_;
      body_ = nullptr;
    }
    for (auto& rigid : statics_) {
      if (rigid->getBroadphaseHandle() != nullptr) world_->removeRigidBody(rigid.get());
    }
    statics_.clear();
    shapes_.clear();
    mesh_contacts_.reset();
    world_.reset();
    soft_solver_.reset();
    solver_.reset();
    broadphase_.reset();
    dispatcher_.reset();
    configuration_.reset();
  }

  [[nodiscard]] std::string_view backend_name() const override { return "bullet"; }
  [[nodiscard]] const SoftBodyModel& model() const override { return model_; }

  const SimStatus& step(double dt) override {
    if (!status_.ok()) return status_;
    const auto start = std::chrono::steady_clock::now();
    const std::int64_t step_number = step_count_ + 1;
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      flag_unstable(step_number, -1, "dt", dt, "the time step must be positive and finite");
      return status_;
    }
    save_rollback();
    const int substeps = choose_substeps(dt);
    use_parameters_for(dt, substeps);
    const double h = dt / substeps;
    int most_contacts = 0;  // over the sub-steps: the impact may fall in any of them
    for (int k = 0; k < substeps; ++k) {
      if (model_.volumetric()) {
        // No gas: the tet links and the volume force hold the body.
        add_tet_volume_forces(*body_, model_, volume_stiffness_);
      } else if (thirds_pressure_) {
        add_thirds_pressure(*body_, model_);
      } else {
        // kPR from the current face areas (Bullet keeps the rest areas otherwise), so that the
        // force is P·A like the native backend's.
        body_->updateArea();
      }
      for (std::size_t i = 0; i < pending_forces_.size(); ++i) {
        if (body_->m_nodes[static_cast<int>(i)].m_im > 0) {
          body_->addForce(to_bt(pending_forces_[i]), static_cast<int>(i));
        }
      }
      if (driven_node_ >= 0) {
        // The driven node has zero inverse mass: it starts the (sub-)step on its trajectory and
        // Bullet's integration moves it by v·h; links and contacts leave it alone (as natively).
        btSoftBody::Node& n = body_->m_nodes[driven_node_];
        n.m_x = in_frame(drive_position_ + drive_velocity_ * (h * k));
        n.m_v = to_bt(drive_velocity_);
      }
      if (!soft_.empty()) add_obstacle_pressure();
      place_movers(time_ + h * k, h);
      world_->stepSimulation(h, 0, h);
      world_->getWorldInfo().m_sparsesdf.GarbageCollect();
      most_contacts = std::max(most_contacts, body_->m_rcontacts.size());
      bullet::land_impacts(*body_, soft_solver_->impacts());
      if (!mesh_contacts_->empty()) mesh_contacts_->undo_crossings(*body_, h);
      if (!soft_.empty()) {
        most_contacts = std::max(most_contacts,
                                 body_->m_rcontacts.size() + soft_solver_->robot_soft_contacts());
        finish_obstacle_substep(h);
      }
    }
    if (driven_node_ >= 0) {
      // Exactly on the trajectory, whatever gravity or kDP did to it inside Bullet.
      btSoftBody::Node& n = body_->m_nodes[driven_node_];
      n.m_x = in_frame(drive_position_ + drive_velocity_ * dt);
      n.m_v = to_bt(drive_velocity_);
    }
    const auto solved = std::chrono::steady_clock::now();
    read_back();
    update_stats(solved - start, most_contacts);
    stats_.substeps = substeps;
    if (!check_stability(step_number)) {
      // As natively: the failed step is rolled back, so the state stays finite and restorable
      // and time does not advance; the status keeps the offending values.
      undo_step();
      return status_;
    }
    if (driven_node_ >= 0) drive_position_ += drive_velocity_ * dt;
    pending_forces_.clear();
    time_ += dt;
    step_count_ = step_number;
    return status_;
  }

  [[nodiscard]] std::span<const Vec3> positions() const override { return positions_; }
  [[nodiscard]] std::span<const Vec3> velocities() const override { return velocities_; }
  [[nodiscard]] double time() const override { return time_; }
  [[nodiscard]] std::int64_t step_count() const override { return step_count_; }

  void set_external_forces(std::span<const Vec3> forces) override {
    pending_forces_.assign(forces.begin(), forces.end());
    pending_forces_.resize(std::min(pending_forces_.size(), model_.node_count()));
  }

  void drive_node(std::int32_t node, const Vec3& target, const Vec3& velocity) override {
    if (node < 0 || static_cast<std::size_t>(node) >= model_.node_count()) return;
    if (driven_node_ != node) {
      release_driven_node();
      driven_node_ = node;
      set_inverse_mass(node, 0.0);
    }
    drive_position_ = target;
    drive_velocity_ = velocity;
  }

  void release_driven_node() override {
    if (driven_node_ < 0) return;
    set_inverse_mass(driven_node_, model_.inverse_masses[static_cast<std::size_t>(driven_node_)]);
    driven_node_ = -1;
  }

  [[nodiscard]] SimSnapshot snapshot() const override {
    auto data = std::make_shared<BulletSnapshotData>();
    const int n = body_->m_nodes.size();
    data->current.resize(static_cast<std::size_t>(n));
    data->previous.resize(static_cast<std::size_t>(n));
    data->normals.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      data->current[static_cast<std::size_t>(i)] = body_->m_nodes[i].m_x;
      data->previous[static_cast<std::size_t>(i)] = body_->m_nodes[i].m_q;
      data->normals[static_cast<std::size_t>(i)] = body_->m_nodes[i].m_n;
    }
    data->driven_node = driven_node_;
    data->drive_position = drive_position_;
    data->drive_velocity = drive_velocity_;
    data->pending_forces = pending_forces_;
    for (const SoftObstacleBody& o : soft_) data->obstacles.push_back(obstacle_snapshot(o));
    if (!soft_.empty()) data->robot_trees = bullet::save_tree_volumes(*body_);
    SimSnapshot snap;
    snap.backend = std::string(backend_name());
    snap.model_fingerprint = model_fingerprint_;
    snap.state.positions = positions_;
    snap.state.velocities = velocities_;
    snap.state.time = time_;
    snap.state.step = step_count_;
    snap.backend_data = std::move(data);
    return snap;
  }

  [[nodiscard]] SnapshotCheck restore(const SimSnapshot& snap) override {
    const std::size_t n = model_.node_count();
    const auto* data = dynamic_cast<const BulletSnapshotData*>(snap.backend_data.get());
    if (data != nullptr && data->obstacles.size() != soft_.size()) {
      return {"the snapshot holds " + std::to_string(data->obstacles.size()) +
              " soft obstacle(s), this simulator steps " + std::to_string(soft_.size())};
    }
    SnapshotCheck check = check_snapshot(snap, backend_name(), model_fingerprint_, n);
    if (!check.ok()) return check;
    if (data == nullptr || data->current.size() != n || data->previous.size() != n ||
        data->normals.size() != n || data->pending_forces.size() > n)
      return {"the snapshot's bullet payload is missing or malformed"};
    if (!soft_.empty() && !bullet::tree_volumes_fit(*body_, data->robot_trees))
      return {"the snapshot's bullet payload is missing or malformed"};
    for (std::size_t k = 0; k < soft_.size(); ++k) {
      if (!obstacle_fits(data->obstacles[k], soft_[k]))
        return {"the snapshot's soft obstacle " + std::to_string(k) +
                " is of another model or malformed"};
    }
    for (std::size_t i = 0; i < n; ++i) {
      btSoftBody::Node& node = body_->m_nodes[static_cast<int>(i)];
      node.m_x = local_position(snap.state.positions[i], data->current[i]);
      node.m_v = to_bt(snap.state.velocities[i]);
      node.m_f.setZero();
      node.m_q = data->previous[i];
      node.m_n = data->normals[i];
    }
    body_->updateBounds();
    body_->m_rcontacts.resize(0);
    for (std::size_t k = 0; k < soft_.size(); ++k) {
      restore_obstacle(data->obstacles[k], soft_[k]);
    }
    if (!soft_.empty()) {
      bullet::restore_tree_volumes(*body_, data->robot_trees);
      body_->updateBounds();
      body_->m_scontacts.resize(0);
    }
    time_ = snap.state.time;
    step_count_ = snap.state.step;
    pending_forces_.clear();
    release_driven_node();
    pending_forces_ = data->pending_forces;
    if (data->driven_node >= 0) {
      drive_node(data->driven_node, data->drive_position, data->drive_velocity);
    }
    status_ = SimStatus{};
    read_back();
    update_stats(std::chrono::steady_clock::duration{}, 0);
    return check;
  }

  // The deepest node is searched for only when the stats are read: the run measures its own
  // (measured_step's swept penetration) and reads no other field that needs it.
  [[nodiscard]] const StepStats& last_stats() const override {
    if (penetration_pending_) {
      stats_.max_penetration = max_penetration();
      penetration_pending_ = false;
    }
    return stats_;
  }
  [[nodiscard]] const SimStatus& status() const override { return status_; }
  // The reading update_stats judged the step by: measured_step takes it instead of measuring
  // the same positions again.
  [[nodiscard]] const MaterialReading* material_reading() const override { return &reading_; }

  [[nodiscard]] std::size_t soft_obstacle_count() const override { return soft_.size(); }
  [[nodiscard]] const SoftBodyModel* soft_obstacle_model(std::size_t i) const override {
    return i < soft_.size() ? soft_[i].model.get() : nullptr;
  }
  [[nodiscard]] std::span<const Vec3> soft_obstacle_positions(std::size_t i) const override {
    return i < soft_.size() ? std::span<const Vec3>(soft_[i].positions) : std::span<const Vec3>{};
  }
  [[nodiscard]] std::span<const Vec3> soft_obstacle_velocities(std::size_t i) const override {
    return i < soft_.size() ? std::span<const Vec3>(soft_[i].velocities) : std::span<const Vec3>{};
  }

 private:
  struct SoftObstacleBody;

  // An obstacle's nodes as Bullet holds them (its frame): restored, they continue bit-exactly.
  static BulletSnapshotData::Obstacle obstacle_snapshot(const SoftObstacleBody& o) {
    BulletSnapshotData::Obstacle saved;
    saved.fingerprint = o.fingerprint;
    const int n = o.body->m_nodes.size();
    for (int i = 0; i < n; ++i) {
      const btSoftBody::Node& node = o.body->m_nodes[i];
      saved.current.push_back(node.m_x);
      saved.previous.push_back(node.m_q);
      saved.normals.push_back(node.m_n);
      saved.velocities.push_back(node.m_v);
    }
    saved.trees = bullet::save_tree_volumes(*o.body);
    return saved;
  }

  static bool obstacle_fits(const BulletSnapshotData::Obstacle& saved, const SoftObstacleBody& o) {
    const std::size_t n = o.model->node_count();
    return saved.fingerprint == o.fingerprint && saved.current.size() == n &&
           saved.previous.size() == n && saved.normals.size() == n &&
           saved.velocities.size() == n && bullet::tree_volumes_fit(*o.body, saved.trees);
  }

  static void restore_obstacle(const BulletSnapshotData::Obstacle& saved, SoftObstacleBody& o) {
    for (int i = 0; i < o.body->m_nodes.size(); ++i) {
      btSoftBody::Node& node = o.body->m_nodes[i];
      const auto k = static_cast<std::size_t>(i);
      node.m_x = saved.current[k];
      node.m_v = saved.velocities[k];
      node.m_f.setZero();
      node.m_q = saved.previous[k];
      node.m_n = saved.normals[k];
    }
    bullet::restore_tree_volumes(*o.body, saved.trees);
    o.body->updateBounds();
    o.body->m_rcontacts.resize(0);
    o.body->m_scontacts.resize(0);
  }

  // A world point in Bullet's frame, and back (local_frame.hpp).
  [[nodiscard]] btVector3 in_frame(const Vec3& world) const {
    return to_bt(frame_.to_local(world));
  }
  [[nodiscard]] Vec3 in_world(const btVector3& local) const {
    return frame_.to_world(from_bt(local));
  }

  // A snapshot's world position in Bullet's frame: the frame position it was read from when it
  // is still the same point (world → frame → world rounds off the frame's last bits far from the
  // origin, and a restored run must continue bit-exactly), else the world one converted.
  btVector3 local_position(const Vec3& world, const btVector3& saved) const {
    const Vec3 from_saved = in_world(saved);
    const bool same = from_saved.x == world.x && from_saved.y == world.y && from_saved.z == world.z;
    return same ? saved : in_frame(world);
  }

  // Bullet finds a contact with a plane, box or sphere only while the node is within its margin
  // or inside the shape: a node that crosses a 2 cm box in one step is never seen (at 50 m/s and
  // dt 1/600 every node went through). Sub-steps keep each node's travel within half the
  // thinnest such obstacle. (Mesh obstacles need none: their contacts are swept.)
  int choose_substeps(double dt) const {
    if (!std::isfinite(max_travel_)) return 1;
    double fastest = 0.0;
    for (const Vec3& v : velocities_) fastest = std::max(fastest, norm(v));
    for (const SoftObstacleBody& o : soft_) {
      for (const Vec3& v : o.velocities) fastest = std::max(fastest, norm(v));
    }
    // A moving obstacle closes on a node at up to its own speed over the step as well.
    double mover = 0.0;
    for (const Mover& m : movers_) {
      const OffsetRange r = motion_range(m.motion, time_, time_ + dt);
      mover = std::max(mover, norm(r.hi - r.lo) / dt);
    }
    fastest += mover;
    double acceleration = norm(settings_gravity_);
    for (std::size_t i = 0; i < pending_forces_.size(); ++i) {
      acceleration = std::max(acceleration, norm(settings_gravity_) + norm(pending_forces_[i]) *
                                                                          model_.inverse_masses[i]);
    }
    return bullet::substeps_for(dt, fastest, acceleration, max_travel_, bullet::kMaxSubsteps);
  }

  // Bullet's links and damping are mapped for one step length (k_eff ∝ kLST/dt², kDP per step:
  // bullet_parameters.hpp); a sub-step of dt/n needs its own mapping to keep the same physics.
  // A whole step keeps the scene's mapping, so runs without sub-steps are unchanged.
  void use_parameters_for(double dt, int substeps) {
    if (substeps == applied_substeps_ && (substeps == 1 || dt == applied_dt_)) return;
    bullet::BulletParameters mapped = params_;
    if (substeps > 1) {
      SimulationSettings sub = settings_;
      sub.dt = dt / substeps;
      mapped = bullet::map_parameters(sub, model_);
    }
    apply_mapping(*body_, mapped);
    volume_stiffness_ = mapped.volume_stiffness;
    for (SoftObstacleBody& o : soft_) {
      bullet::BulletParameters own = o.params;
      if (substeps > 1) {
        SimulationSettings sub = settings_;
        sub.dt = dt / substeps;
        own = bullet::map_parameters(sub, *o.model);
      }
      apply_mapping(*o.body, own);
    }
    applied_substeps_ = substeps;
    applied_dt_ = dt;
  }

  // `bullet.pressure: thirds`: f_i += (P/3)·Σ_{f ∋ i} A_f n̂_f with P = nRT/V, the exact gradient
  // P·∂V/∂x_i of the enclosed volume (docs/simulator.md, "Pressure"). Over a closed surface the
  // face area vectors sum to zero and V is invariant under rotation, so the forces carry no net
  // force or torque: momentum is conserved to rounding, which kPR's per-node normals are not.
  static void add_thirds_pressure(btSoftBody& body, const SoftBodyModel& model) {
    const btSoftBody::tNodeArray& nodes = body.m_nodes;
    double six_volume = 0.0;
    for (const Face& f : model.faces) {
      const btVector3& a = nodes[f[0]].m_x;
      six_volume += a.dot((nodes[f[1]].m_x - a).cross(nodes[f[2]].m_x - a));
    }
    if (!(std::fabs(six_volume) > 0.0)) return;
    // P/6 per face corner of (b − a)×(c − a) = P·A·n̂/3; the sign follows the winding, so an
    // inward-wound model still pushes outward.
    const double scale = model.gas_amount / (six_volume / 6.0) / 6.0;
    for (const Face& f : model.faces) {
      const btVector3& a = nodes[f[0]].m_x;
      const btVector3 share = (nodes[f[1]].m_x - a).cross(nodes[f[2]].m_x - a) * scale;
      for (const std::int32_t corner : f) body.addForce(share, corner);
    }
  }

  // A tet body's bulk stiffness κ (bullet_parameters.hpp, tet_elastic_split): per tet the force
  // −κ (J − 1) ∂V/∂x_i, J = V/V0, the gradient of ½ κ V0 (J − 1)². Each tet's forces sum to
  // zero and carry no torque (V is invariant under rigid motion), so momentum is kept; read from
  // Bullet's positions alone, so a restored snapshot continues bit-exactly.
  static void add_tet_volume_forces(btSoftBody& body, const SoftBodyModel& model, double kappa) {
    if (!(kappa > 0.0)) return;
    const btSoftBody::tNodeArray& nodes = body.m_nodes;
    for (std::size_t t = 0; t < model.tets.size(); ++t) {
      const Tet& tet = model.tets[t];
      const btVector3& a = nodes[tet[0]].m_x;
      const btVector3 b = nodes[tet[1]].m_x - a;
      const btVector3 c = nodes[tet[2]].m_x - a;
      const btVector3 d = nodes[tet[3]].m_x - a;
      const btVector3 gb = c.cross(d) / 6.0;
      const btVector3 gc = d.cross(b) / 6.0;
      const btVector3 gd = b.cross(c) / 6.0;
      const double rest = model.rest_tet_volumes[t];
      const double scale = -kappa * (b.dot(gb) / rest - 1.0);
      body.addForce(-(gb + gc + gd) * scale, tet[0]);
      body.addForce(gb * scale, tet[1]);
      body.addForce(gc * scale, tet[2]);
      body.addForce(gd * scale, tet[3]);
    }
  }

  void build_world(const Scene& scene) {
    configuration_ = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(configuration_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
    soft_solver_ = std::make_unique<OrderedSoftBodySolver>(&body_);
    world_ = std::make_unique<btSoftRigidDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                        solver_.get(), configuration_.get(),
                                                        soft_solver_.get());
    // Gravity lives in two places: the world moves rigid bodies, the world info soft bodies.
    world_->setGravity(to_bt(scene.world.gravity));
    btSoftBodyWorldInfo& info = world_->getWorldInfo();
    info.m_gravity = to_bt(scene.world.gravity);
    settings_gravity_ = scene.world.gravity;
    soft_solver_->set_impact_speed(bullet::impact_speed(
        norm(scene.world.gravity), model_.bounding_radius, model_.gas_amount, model_.total_mass));
    info.air_density = 0;
    info.water_density = 0;
    // Contacts read a sparse signed-distance field sampled on a voxel grid (0.25 m by default)
    // and interpolated trilinearly; on curved obstacles that error is ~h²/(8R) into the surface.
    // A voxel a fifth of the body's radius keeps it below 1% of the radius.
    info.m_sparsesdf.setDefaultVoxelsz(std::clamp(model_.bounding_radius / 5.0, 0.02, 0.25));
    info.m_sparsesdf.Reset();

    const Aabb& bounds = scene.world.bounds;
    const double world_size = norm(bounds.max - bounds.min) + 10.0;
    std::vector<const btCollisionObject*> mesh_objects;
    const Vec3 centre = 0.5 * (bounds.min + bounds.max) - frame_.origin();
    for (const Obstacle& obstacle : scene.obstacles) {
      mesh_objects.push_back(add_obstacle(obstacle, world_size, centre));
    }
    mesh_contacts_ =
        std::make_unique<bullet::MeshContacts>(obstacles_, std::move(mesh_objects), frame_);
    soft_solver_->set_mesh_contacts(mesh_contacts_->empty() ? nullptr : mesh_contacts_.get());
  }

  // The static body standing for the obstacle; a mesh obstacle's is returned (its contacts come
  // from MeshContacts, so it stays out of the world), nullptr for the others. `centre`: the
  // world bounds' centre in Bullet's frame.
  const btCollisionObject* add_obstacle(const Obstacle& obstacle, double world_size,
                                        const Vec3& centre) {
    btTransform transform;
    transform.setIdentity();
    std::unique_ptr<btCollisionShape> shape;
    switch (obstacle.kind) {
      case ObstacleKind::kPlane: {
        // A large static box whose top face is the plane: Bullet's soft bodies sink through
        // btStaticPlaneShape (bullet3#129).
        const double thickness = 0.5 * world_size;
        shape = std::make_unique<btBoxShape>(btVector3(world_size, thickness, world_size));
        const Vec3 n = normalized(obstacle.normal);
        transform.setBasis(rotation_from_y_to(n));
        transform.setOrigin(
            to_bt(plane_box_centre(n, frame_.plane_offset(n, obstacle.offset), thickness, centre)));
        break;
      }
      case ObstacleKind::kBox: {
        auto box = std::make_unique<btBoxShape>(to_bt(obstacle.half_extents));
        // A box's collision margin rounds its edges and corners (0.04 m by default) inside the
        // same outer size; 5 mm keeps edges nearly as sharp as the native backend's exact box.
        const Vec3& h = obstacle.half_extents;
        box->setMargin(std::min(kBoxMargin, 0.5 * std::min({h.x, h.y, h.z})));
        max_travel_ = std::min(max_travel_, std::min({h.x, h.y, h.z}));
        shape = std::move(box);
        transform.setBasis(to_bt(obstacle.rotation));
        transform.setOrigin(in_frame(obstacle.center));
        break;
      }
      case ObstacleKind::kSphere:
        shape = std::make_unique<btSphereShape>(obstacle.radius);
        max_travel_ = std::min(max_travel_, obstacle.radius);
        transform.setOrigin(in_frame(obstacle.center));
        break;
      case ObstacleKind::kMesh:
        shape = std::make_unique<btEmptyShape>();
        break;
    }
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get());
    info.m_startWorldTransform = transform;
    info.m_friction = obstacle.friction;
    auto rigid = std::make_unique<btRigidBody>(info);
    rigid->setUserIndex(static_cast<int>(statics_.size()));
    if (obstacle.motion.moving() && obstacle.kind != ObstacleKind::kMesh) {
      // Kinematic: Bullet takes its velocity from the transform change over each step
      // (btRigidBody::saveKinematicState), and soft-body contacts use that velocity.
      rigid->setCollisionFlags(rigid->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      rigid->setActivationState(DISABLE_DEACTIVATION);
      movers_.push_back({rigid.get(), transform, obstacle.motion});
    }
    const bool own_contacts = obstacle.kind == ObstacleKind::kMesh;
    if (!own_contacts) world_->addRigidBody(rigid.get());
    const btCollisionObject* object = rigid.get();
    shapes_.push_back(std::move(shape));
    statics_.push_back(std::move(rigid));
    return own_contacts ? object : nullptr;
  }

  // The centre of the box standing for the plane n̂·x = offset (Bullet's frame): under the
  // frame's origin, or under the bounds' centre when that lies so far along the plane that the
  // box (half-width world_size, the bounds' diagonal + 10 m) would miss part of the bounds — a
  // scene hundreds of metres out used to fall off the plane's edge. Scenes near the origin keep
  // the box they always had.
  static Vec3 plane_box_centre(const Vec3& n, double offset, double thickness, const Vec3& centre) {
    const Vec3 under = n * (offset - thickness);
    const Vec3 along = centre - n * dot(n, centre);
    constexpr double kSlack = 5.0;  // m: half of the 10 m world_size adds to the diagonal
    return norm(along) <= kSlack ? under : under + along;
  }

  // Each moving obstacle where it is at t + h, coming from where it was at t: the interpolation
  // transform is set too, so the velocity Bullet derives is (offset(t + h) − offset(t)) / h
  // whatever came before (a restored snapshot continues the same way).
  void place_movers(double t, double h) {
    for (const Mover& m : movers_) {
      btTransform from = m.base;
      from.setOrigin(m.base.getOrigin() + to_bt(motion_offset(m.motion, t)));
      btTransform to = m.base;
      to.setOrigin(m.base.getOrigin() + to_bt(motion_offset(m.motion, t + h)));
      m.body->setInterpolationWorldTransform(from);
      m.body->setWorldTransform(to);
    }
  }

  // A btSoftBody of `model` in the world, with the mapped parameters: links from the springs,
  // faces, pressure, contacts with the rigid obstacles, pinned nodes of zero mass, every free
  // node starting at `velocity`.
  btSoftBody* add_soft_body(const SoftBodyModel& model, const bullet::BulletParameters& params,
                            const Vec3& velocity) {
    const std::size_t n = model.node_count();
    std::vector<btVector3> x(n);
    std::vector<btScalar> m(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = in_frame(model.rest_positions[i]);
      m[i] = model.masses[i];
    }
    auto* body = new btSoftBody(&world_->getWorldInfo(), static_cast<int>(n), x.data(), m.data());
    btSoftBody::Material* structural = body->m_materials[0];
    structural->m_kLST = params.links.link_stiffness;
    structural->m_kAST = 0;
    structural->m_kVST = 0;
    // Bullet's pressure points along its face normals: faces must be wound so that the volume is
    // positive (an inward mesh collapses). The model promises outward faces; check anyway.
    const bool flip = signed_volume(model.rest_positions, model.faces) < 0.0;
    if (model.volumetric()) add_tet_links(*body, model, params);
    for (const Spring& s : model.springs) body->appendLink(s.i, s.j, structural, false);
    if (!model.bending_springs.empty() && params.bending_link_stiffness > 0.0) {
      btSoftBody::Material* bending = body->appendMaterial();
      bending->m_kLST = params.bending_link_stiffness;
      bending->m_kAST = 0;
      bending->m_kVST = 0;
      for (const Spring& s : model.bending_springs) body->appendLink(s.i, s.j, bending, false);
    }
    for (const Face& f : model.faces) {
      if (flip) {
        body->appendFace(f[0], f[2], f[1], structural);
      } else {
        body->appendFace(f[0], f[1], f[2], structural);
      }
    }
    btSoftBody::Config& cfg = body->m_cfg;
    cfg.piterations = params.links.iterations;
    cfg.viterations = 0;
    cfg.diterations = 0;
    cfg.citerations = 0;
    cfg.kDP = params.damping;
    // Both laws are Matyka's nRT/V; `thirds` applies it itself (add_thirds_pressure).
    cfg.kPR = thirds_pressure_ ? 0.0 : params.pressure;
    cfg.kVC = 0;
    cfg.kDF = params.body_friction;
    cfg.kMT = 0;
    cfg.kCHR = 1;
    cfg.kKHR = 1;
    cfg.collisions = btSoftBody::fCollision::SDF_RS;
    body->getCollisionShape()->setMargin(params.collision_margin);
    body->setActivationState(DISABLE_DEACTIVATION);
    // Anchored nodes: zero mass is Bullet's fixed node (gravity, forces, links and contacts
    // leave it where it is).
    for (std::size_t i = 0; i < model.pinned.size(); ++i) {
      if (model.pinned[i] != 0) body->setMass(static_cast<int>(i), 0);
    }

    // Freeze the constants now (rest lengths from the model, not from wherever the body is when
    // Bullet would capture them lazily) so that a restored state continues the same physics.
    body->updateConstants();
    body->m_bUpdateRtCst = false;
    for (int i = 0; i < body->m_links.size(); ++i) {
      btSoftBody::Link& link = body->m_links[i];
      const std::size_t s = static_cast<std::size_t>(i);
      const Spring& spring = model.volumetric() ? params.tet_links[s]
                             : s < model.springs.size()
                                 ? model.springs[s]
                                 : model.bending_springs[s - model.springs.size()];
      link.m_rl = spring.rest_length;
      link.m_c1 = spring.rest_length * spring.rest_length;
    }
    // Normals are otherwise zero until the end of the first step: no pressure in step 1.
    body->updateNormals();
    for (std::size_t i = 0; i < n; ++i) {
      btSoftBody::Node& node = body->m_nodes[static_cast<int>(i)];
      if (model.pinned.empty() || model.pinned[i] == 0) node.m_v = to_bt(velocity);
    }
    world_->addSoftBody(body);
    return body;
  }

  // A tet body's elements and links: one link per tet edge, each with a material of its own
  // (its kLST from its stiffness and node masses: bullet_parameters.hpp), and the tetras, which
  // the classic solver carries for the body's topology only (it solves no tetra constraint).
  static void add_tet_links(btSoftBody& body, const SoftBodyModel& model,
                            const bullet::BulletParameters& params) {
    for (std::size_t e = 0; e < params.tet_links.size(); ++e) {
      btSoftBody::Material* own = body.appendMaterial();
      own->m_kLST = params.tet_link_stiffness[e];
      own->m_kAST = 0;
      own->m_kVST = 0;
      body.appendLink(params.tet_links[e].i, params.tet_links[e].j, own, false);
    }
    for (const Tet& t : model.tets) body.appendTetra(t[0], t[1], t[2], t[3], body.m_materials[0]);
  }

  void build_body(const Scene& scene) {
    const std::size_t n = model_.node_count();
    volume_stiffness_ = params_.volume_stiffness;
    // One pressure law for every body of the scene.
    thirds_pressure_ = scene.bullet.pressure == BulletPressure::kThirds;
    body_ = add_soft_body(model_, params_, scene.body.velocity);
    node_links_.assign(n, {});
    for (int i = 0; i < body_->m_links.size(); ++i) {
      const btSoftBody::Link& link = body_->m_links[i];
      node_links_[static_cast<std::size_t>(link.m_n[0] - &body_->m_nodes[0])].push_back(i);
      node_links_[static_cast<std::size_t>(link.m_n[1] - &body_->m_nodes[0])].push_back(i);
    }
    positions_.resize(n);
    velocities_.resize(n);
  }

  // The soft obstacles, each a body of its own in the same world, in contact with the robot and
  // with each other through VF_SS (soft_contacts.hpp); a scene without them builds nothing.
  void build_obstacles(std::vector<ObstacleSetup> setups) {
    if (setups.empty()) return;
    const double gravity = norm(settings_gravity_);
    std::vector<std::uint64_t> fingerprints;
    for (ObstacleSetup& setup : setups) {
      SoftObstacleBody o;
      o.model = std::move(setup.model);
      o.params = std::move(setup.params);
      o.fingerprint = model_fingerprint(*o.model);
      o.body = add_soft_body(*o.model, o.params, setup.velocity);
      bullet::enable_soft_contacts(*o.body);
      soft_solver_->add_obstacle(
          o.body, bullet::impact_speed(gravity, o.model->bounding_radius, o.model->gas_amount,
                                       o.model->total_mass));
      o.positions.resize(o.model->node_count());
      o.velocities.resize(o.model->node_count());
      fingerprints.push_back(o.fingerprint);
      soft_.push_back(std::move(o));
    }
    bullet::enable_soft_contacts(*body_);
    model_fingerprint_ = world_fingerprint(model_fingerprint_, fingerprints);
  }

  // Each soft obstacle's pressure for the coming (sub-)step, by the scene's law; a sheet (no
  // gas) has none.
  void add_obstacle_pressure() {
    for (SoftObstacleBody& o : soft_) {
      if (o.model->gas_amount == 0.0) continue;
      if (thirds_pressure_) {
        add_thirds_pressure(*o.body, *o.model);
      } else {
        o.body->updateArea();
      }
    }
  }

  // After Bullet's (sub-)step: the obstacles' impacts landed and mesh crossings undone, as the
  // robot's.
  void finish_obstacle_substep(double h) {
    for (std::size_t i = 0; i < soft_.size(); ++i) {
      bullet::land_impacts(*soft_[i].body, soft_solver_->obstacle_impacts(i));
      if (!mesh_contacts_->empty()) mesh_contacts_->undo_crossings(*soft_[i].body, h);
    }
  }

  // A body's links and damping for a step length's mapping (use_parameters_for).
  // A tet body's links each hold a material of their own (add_tet_links).
  static void apply_mapping(btSoftBody& body, const bullet::BulletParameters& mapped) {
    if (!mapped.tet_links.empty()) {
      for (int i = 0; i < body.m_links.size(); ++i) {
        body.m_links[i].m_material->m_kLST = mapped.tet_link_stiffness[static_cast<std::size_t>(i)];
      }
    } else {
      body.m_materials[0]->m_kLST = mapped.links.link_stiffness;
      if (body.m_materials.size() > 1) body.m_materials[1]->m_kLST = mapped.bending_link_stiffness;
    }
    body.m_cfg.piterations = mapped.links.iterations;
    body.m_cfg.kDP = mapped.damping;
    body.updateLinkConstants();
  }

  void set_inverse_mass(std::int32_t node, double inverse_mass) {
    body_->m_nodes[node].m_im = inverse_mass;
    // Link constants hold (w_a + w_b)/kLST (btSoftBody::updateLinkConstants); refresh only the
    // links of this node: updateConstants would also re-capture every rest length.
    for (int li : node_links_[static_cast<std::size_t>(node)]) {
      btSoftBody::Link& link = body_->m_links[li];
      link.m_c0 = (link.m_n[0]->m_im + link.m_n[1]->m_im) / link.m_material->m_kLST;
    }
  }

  void read_back() {
    const std::size_t n = model_.node_count();
    for (std::size_t i = 0; i < n; ++i) {
      const btSoftBody::Node& node = body_->m_nodes[static_cast<int>(i)];
      positions_[i] = in_world(node.m_x);
      velocities_[i] = from_bt(node.m_v);
    }
    for (SoftObstacleBody& o : soft_) {
      for (std::size_t i = 0; i < o.positions.size(); ++i) {
        const btSoftBody::Node& node = o.body->m_nodes[static_cast<int>(i)];
        o.positions[i] = in_world(node.m_x);
        o.velocities[i] = from_bt(node.m_v);
      }
    }
  }

  void update_stats(std::chrono::steady_clock::duration solve_time, std::int32_t contacts) {
    const auto start = std::chrono::steady_clock::now();
    StepStats stats;
    reading_ = measure_material(model_, positions_);
    const MaterialReading& reading = reading_;
    stats.volume = reading.volume;
    stats.volume_ratio = reading.volume_ratio;
    stats.max_spring_strain = reading.max_spring_strain;
    stats.pressure = std::fabs(reading.volume) > 0 ? model_.gas_amount / std::fabs(reading.volume)
                                                   : std::numeric_limits<double>::infinity();
    double kinetic = 0.0;
    for (std::size_t i = 0; i < positions_.size(); ++i) {
      kinetic += 0.5 * model_.masses[i] * squared_norm(velocities_[i]);
    }
    stats.kinetic_energy = kinetic;
    stats.contact_count = contacts;
    stats.edge_contact_count = 0;
    penetration_pending_ = true;
    const auto end = std::chrono::steady_clock::now();
    const auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
    stats.stages = {{kStageSolve, seconds(solve_time)}, {kStageMonitor, seconds(end - start)}};
    stats_ = std::move(stats);
  }

  // Deepest node inside an obstacle, measured by the same ObstacleField the native backend uses:
  // the nearest surface decides (for a mesh, its nearest triangle's side).
  double max_penetration() const {
    double deepest = 0.0;
    if (obstacles_.obstacles().empty()) return deepest;
    for (const Vec3& p : positions_) {
      if (!is_finite(p)) continue;
      const std::optional<ObstacleHit> hit = obstacles_.nearest(p, 0.0);
      if (hit) deepest = std::max(deepest, -hit->signed_distance);
    }
    return deepest;
  }

  // Bullet reports no trouble: judge the step from the state it left. False when unstable.
  bool check_stability(std::int64_t step_number) {
    std::int32_t worst = -1;
    double fastest = 0.0;
    for (std::size_t i = 0; i < positions_.size(); ++i) {
      const auto node = static_cast<std::int32_t>(i);
      if (!is_finite(positions_[i])) {
        flag_unstable(step_number, node, "position", norm(positions_[i]), "non-finite position");
        return false;
      }
      if (!is_finite(velocities_[i])) {
        flag_unstable(step_number, node, "velocity", norm(velocities_[i]), "non-finite velocity");
        return false;
      }
      const double speed = norm(velocities_[i]);
      if (speed > fastest) {
        fastest = speed;
        worst = node;
      }
    }
    if (!soft_.empty() && !obstacles_stable(step_number)) return false;
    if (fastest > settings_.max_speed) {
      flag_unstable(step_number, worst, "speed", fastest,
                    "node speed " + format(fastest) + " m/s exceeds simulation.max_speed " +
                        format(settings_.max_speed) + " m/s");
      return false;
    }
    const double ratio = stats_.volume_ratio;
    if (!std::isfinite(ratio) || ratio > settings_.max_volume_ratio || ratio <= 0.0) {
      flag_unstable(step_number, -1, "volume_ratio", ratio,
                    "volume ratio V/V0 = " + format(ratio) + " is outside (0, " +
                        format(settings_.max_volume_ratio) + "]");
      return false;
    }
    return true;
  }

  // The soft obstacles' nodes: finite and within simulation.max_speed (the node index is the
  // obstacle's own; the message names the obstacle). False when unstable.
  bool obstacles_stable(std::int64_t step_number) {
    for (std::size_t k = 0; k < soft_.size(); ++k) {
      const SoftObstacleBody& o = soft_[k];
      const std::string which = " of soft obstacle " + std::to_string(k);
      for (std::size_t i = 0; i < o.positions.size(); ++i) {
        const auto node = static_cast<std::int32_t>(i);
        if (!is_finite(o.positions[i]) || !is_finite(o.velocities[i])) {
          flag_unstable(step_number, node, "position", norm(o.positions[i]),
                        "non-finite state" + which);
          return false;
        }
        const double speed = norm(o.velocities[i]);
        if (speed > settings_.max_speed) {
          flag_unstable(step_number, node, "speed", speed,
                        "node speed " + format(speed) + " m/s" + which +
                            " exceeds simulation.max_speed " + format(settings_.max_speed) +
                            " m/s");
          return false;
        }
      }
    }
    return true;
  }

  static std::string format(double value) { return status_number(value); }

  void flag_unstable(std::int64_t step_number, std::int32_t node, std::string quantity,
                     double value, const std::string& what) {
    status_ =
        unstable_status(step_number, node, std::move(quantity), value, what + " (Bullet backend)");
  }

  // The node state a step may have to be undone to (preallocated: no allocation per step).
  void save_rollback() {
    const int n = body_->m_nodes.size();
    rollback_.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const btSoftBody::Node& node = body_->m_nodes[i];
      rollback_[static_cast<std::size_t>(i)] = {node.m_x, node.m_v, node.m_q, node.m_n};
    }
    for (SoftObstacleBody& o : soft_) save_nodes(*o.body, o.rollback);
  }

  static void save_nodes(const btSoftBody& body, std::vector<NodeState>& saved) {
    saved.resize(static_cast<std::size_t>(body.m_nodes.size()));
    for (int i = 0; i < body.m_nodes.size(); ++i) {
      const btSoftBody::Node& node = body.m_nodes[i];
      saved[static_cast<std::size_t>(i)] = {node.m_x, node.m_v, node.m_q, node.m_n};
    }
  }

  static void load_nodes(btSoftBody& body, const std::vector<NodeState>& saved) {
    for (int i = 0; i < body.m_nodes.size(); ++i) {
      btSoftBody::Node& node = body.m_nodes[i];
      const NodeState& state = saved[static_cast<std::size_t>(i)];
      node.m_x = state.x;
      node.m_v = state.v;
      node.m_q = state.q;
      node.m_n = state.n;
      node.m_f.setZero();
    }
    body.updateBounds();
    body.m_rcontacts.resize(0);
    body.m_scontacts.resize(0);
  }

  void undo_step() {
    const int n = body_->m_nodes.size();
    for (int i = 0; i < n; ++i) {
      btSoftBody::Node& node = body_->m_nodes[i];
      const NodeState& saved = rollback_[static_cast<std::size_t>(i)];
      node.m_x = saved.x;
      node.m_v = saved.v;
      node.m_q = saved.q;
      node.m_n = saved.n;
      node.m_f.setZero();
    }
    body_->updateBounds();
    body_->m_rcontacts.resize(0);
    for (SoftObstacleBody& o : soft_) load_nodes(*o.body, o.rollback);
    read_back();
    const StepStats failed = stats_;
    update_stats(std::chrono::steady_clock::duration{}, 0);
    stats_.stages = failed.stages;
  }

  std::shared_ptr<const SoftBodyModel> shared_model_;  // the run's constant model, not a copy
  const SoftBodyModel& model_;
  std::uint64_t model_fingerprint_;
  bullet::BulletParameters params_;
  SimulationSettings settings_;
  std::shared_ptr<const ObstacleField> field_;  // the run's one field (monitor)
  const ObstacleField& obstacles_;
  bullet::LocalFrame frame_;  // Bullet's world is built relative to frame_.origin()

  std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<OrderedSoftBodySolver> soft_solver_;
  std::unique_ptr<btSoftRigidDynamicsWorld> world_;
  std::unique_ptr<bullet::MeshContacts> mesh_contacts_;
  Vec3 settings_gravity_;                                        // m/s², the world's
  double max_travel_ = std::numeric_limits<double>::infinity();  // m per sub-step
  bool thirds_pressure_ = false;
  double volume_stiffness_ = 0.0;  // Pa, a tet body's κ for the current (sub-)step length
  int applied_substeps_ = 1;       // the sub-step count whose link mapping the body holds
  double applied_dt_ = 0.0;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> statics_;
  btSoftBody* body_ = nullptr;  // owned; deleted in the destructor after leaving the world
  std::vector<std::vector<int>> node_links_;  // #V lists of link indices

  std::vector<NodeState> rollback_;  // #V, the state before the current step
  // A soft obstacle as the simulator steps it (the robot's counterparts: model_, body_, ...).
  struct SoftObstacleBody {
    std::shared_ptr<const SoftBodyModel> model;
    std::uint64_t fingerprint = 0;  // model_fingerprint(*model)
    bullet::BulletParameters params;
    btSoftBody* body = nullptr;  // owned; deleted in the destructor after leaving the world
    std::vector<Vec3> positions;
    std::vector<Vec3> velocities;
    std::vector<NodeState> rollback;
  };
  std::vector<SoftObstacleBody> soft_;  // scene order; empty: the single-body path
  std::vector<Vec3> positions_;
  std::vector<Vec3> velocities_;
  std::vector<Vec3> pending_forces_;
  std::int32_t driven_node_ = -1;
  Vec3 drive_position_;  // where the driven node starts the next step, m
  Vec3 drive_velocity_;
  double time_ = 0.0;
  std::int64_t step_count_ = 0;
  mutable StepStats stats_;  // max_penetration filled in when read (last_stats)
  mutable bool penetration_pending_ = false;
  MaterialReading reading_;  // of positions_
  SimStatus status_;
  struct Mover {
    btRigidBody* body;  // owned by statics_
    btTransform base;   // the file's pose
    ObstacleMotion motion;
  };
  std::vector<Mover> movers_;
};

// Each soft obstacle's model (build_soft_obstacle_model) and the parameters mapped from it as
// for the robot; what Bullet does only roughly for an obstacle is added to `notices`, named.
Result<std::vector<BulletSimulator::ObstacleSetup>> soft_obstacle_setups(
    const Scene& scene, std::vector<Diagnostic>& notices) {
  std::vector<BulletSimulator::ObstacleSetup> setups;
  for (std::size_t i = 0; i < scene.soft_obstacles.size(); ++i) {
    const SoftObstacle& obstacle = scene.soft_obstacles[i];
    const std::string key = "soft_obstacles[" + std::to_string(i) + "]";
    Result<SoftBodyModel> built = build_soft_obstacle_model(scene, i);
    if (!built.ok())
      return Result<std::vector<BulletSimulator::ObstacleSetup>>::failure(built.diagnostics());
    const SoftBodyModel& model = built.value();
    if (model.node_count() < 3 || model.faces.empty() || model.masses.size() != model.node_count())
      return make_error(obstacle.location, key + ".mesh",
                        "the Bullet backend needs a mesh with faces and node masses");
    for (const double mass : model.masses) {
      if (!(mass > 0.0))
        return make_error(obstacle.location, key + ".mass", "every node needs a positive mass");
    }
    bullet::BulletParameters params = bullet::map_parameters(scene.simulation, model);
    for (const std::string& text : params.notices) {
      notices.push_back(make_warning(obstacle.location, key,
                                     "bullet: soft obstacle `" + obstacle.name + "`: " + text));
    }
    setups.push_back({std::make_shared<const SoftBodyModel>(std::move(built).value()),
                      std::move(params), obstacle.body.velocity});
  }
  return setups;
}

}  // namespace

Result<std::unique_ptr<Simulator>> make_bullet_simulator(
    const Scene& scene, std::shared_ptr<const SoftBodyModel> shared_model,
    std::shared_ptr<const ObstacleField> field,
    // The factory's signature: Bullet moves rigid bodies of its own (movers_).
    // NOLINTNEXTLINE(performance-unnecessary-value-param)
    std::shared_ptr<const MovingObstacles> /*moving*/) {
  const SoftBodyModel& model = *shared_model;
  const SourceLocation where{scene.source_path, 0, 0};
  const std::size_t n = model.node_count();
  if (n < 4 || model.faces.empty() || model.masses.size() != n ||
      model.inverse_masses.size() != n) {
    return make_error(where, "body", "the Bullet backend needs a closed mesh with node masses");
  }
  if (!(scene.simulation.dt > 0.0) || !std::isfinite(scene.simulation.dt)) {
    return make_error(where, "simulation.dt", "must be a positive number of seconds");
  }
  for (const double mass : model.masses) {
    if (!(mass > 0.0)) return make_error(where, "body.mass", "every node needs a positive mass");
  }
  if (std::fabs(signed_volume(model.rest_positions, model.faces)) <= 0.0) {
    return make_error(where, "body", "the body mesh encloses no volume");
  }
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    if (o.motion.moving() && o.kind == ObstacleKind::kMesh)
      return make_error(where, "obstacles[" + std::to_string(i) + "].motion",
                        "the bullet backend does not move mesh obstacles (its mesh contacts are "
                        "static); use simulation.backend: native, or a box or sphere");
  }
  bullet::BulletParameters params = bullet::map_parameters(scene, model);
  // Each is something the scene asks for that the Bullet body does only approximately.
  std::vector<Diagnostic> notices;
  for (const std::string& text : params.notices) {
    notices.push_back(make_warning(where, "simulation.backend", "bullet: " + text));
  }
  Result<std::vector<BulletSimulator::ObstacleSetup>> soft = soft_obstacle_setups(scene, notices);
  if (!soft.ok()) return Result<std::unique_ptr<Simulator>>::failure(soft.diagnostics());
  std::unique_ptr<Simulator> sim = std::make_unique<BulletSimulator>(
      scene, std::move(shared_model), std::move(field), std::move(params), std::move(soft).value());
  return Result<std::unique_ptr<Simulator>>(std::move(sim), std::move(notices));
}

}  // namespace softplan
