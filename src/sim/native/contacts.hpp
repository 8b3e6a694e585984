#pragma once
// Contact handling of the native backend against an ObstacleField (docs/simulator.md,
// "Contacts"):
//   - continuous: each node's motion over the step is swept against the obstacles first, so a
//     node that moves farther than an obstacle's thickness in one step cannot tunnel;
//   - discrete: the exact closest point on every obstacle within the margin (plane, box, sphere,
//     mesh triangle through the field's hierarchy), resolved by projection to the margin,
//     restitution on the normal velocity and Coulomb friction on the tangential one;
//   - edge-edge: body edges against obstacle-mesh edges (boxes count as meshes there), for the
//     stretched body whose edge slides over a box edge no vertex touches;
//   - repulsion (contact-free mode): a force k·(margin − d)·n̂ inside the margin instead;
//   - moving obstacles (MovingObstacles, in their own frame): the sweep and the vertex contacts
//     of the node's motion relative to the obstacle, restitution and friction on the velocity
//     relative to the obstacle's, so a moving wall pushes and drags the body along. Moving
//     obstacles take no part in the edge-edge pass (documented in docs/simulator.md).
// Candidate lists (Verlet-list style, docs/simulator.md "Contact candidate lists"): each node and
// each spring keeps the obstacles and triangles within reach of where it was when the list was
// built (its anchor), reused while it moves less than half a skin distance from there. A node far
// from every obstacle then costs one distance check per step. The lists hold exactly what a
// direct query could need, so the answers are those of querying the field every step.
// All scratch memory is owned here and reused: no allocation per step once warm.
// Threads: the vertex contacts run over fixed blocks of nodes (parallel_blocks), each node's
// resolution independent of every other's and each block with its own scratch and its own counts,
// combined in block order: the result is bit-identical at any thread count. The moving obstacles'
// and the edge-edge passes stay serial (neighbouring springs share nodes).

#include <cstdint>
#include <span>
#include <vector>

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/soft_body_model.hpp"
#include "sim/worker_pool.hpp"

namespace softplan::native {

struct ContactSettings {
  double margin = 0.005;                // m
  double skin = 0.0;                    // m, candidate-list skin; <= 0: max(4·margin, 1 mm)
  double repulsion_stiffness = 2000.0;  // N/m
  bool edge_contacts = true;
  bool continuous = true;
};

struct ContactCounts {
  std::int32_t vertex_contacts = 0;
  std::int32_t edge_contacts = 0;
  double max_penetration = 0.0;  // m, deepest node inside an obstacle after the response
};

class ContactResolver {
 public:
  // `moving` (may be null) must outlive the resolver.
  ContactResolver(const ObstacleField& field, const SoftBodyModel& model,
                  const ContactSettings& settings, const MovingObstacles* moving = nullptr);

  [[nodiscard]] bool has_obstacles() const { return !field_->obstacles().empty(); }

  // Projection response after integration: start_positions are the positions before the step
  // (#V), positions/velocities the integrated ones, corrected in place. `driven_node` (or -1) is
  // kinematic and left alone. The step runs from t0 to t1 (s, the moving obstacles' clock).
  // `pool` (may be null: serial) runs the vertex contacts' node blocks.
  ContactCounts resolve(std::span<const Vec3> start_positions, std::span<Vec3> positions,
                        std::span<Vec3> velocities, std::int32_t driven_node, double t0 = 0.0,
                        double t1 = 0.0, WorkerPool* pool = nullptr);

  // One active repulsion term: node `node` within the margin of an obstacle with outward normal
  // `normal` (its potential ½ k (margin − d)², stiffness k n̂n̂ᵀ).
  struct RepulsionTerm {
    std::int32_t node = 0;
    Vec3 normal;
  };
  // Contact-free mode: adds the repulsion field's force at `positions` into `forces`. With
  // `terms` it also lists the active terms (for the implicit integrator's Jacobian) and adds their
  // potential energy (J) into `*energy`.
  // Moving obstacles repel from where they are at the clock of set_time().
  ContactCounts add_repulsion(std::span<const Vec3> positions, std::span<Vec3> forces,
                              std::int32_t driven_node, std::vector<RepulsionTerm>* terms = nullptr,
                              double* energy = nullptr);

  // The moving obstacles' clock (s) for add_repulsion and contact_planes: the simulator sets it
  // to the start of each (sub-)step.
  void set_time(double time) { time_ = time; }
  [[nodiscard]] double repulsion_stiffness() const { return settings_.repulsion_stiffness; }

  // An obstacle linearised for the implicit solve: node `node` is to keep n̂·x ≥ offset (m).
  struct ContactPlane {
    std::int32_t node = 0;
    Vec3 normal;
    double offset = 0.0;
  };
  // The planes of every node but the driven one that the step can bring into contact: each
  // obstacle within 2·margin + dt·|v0| + dt²·|g| of the node at the step's start gives the
  // tangent plane at its nearest point, moved out by the margin. Replaces `out`.
  // A moving obstacle's plane is found from where it is at the set_time() clock (the step's
  // start) and moved with it to the step's end.
  void contact_planes(std::span<const Vec3> x0, std::span<const Vec3> v0, double dt,
                      const Vec3& gravity, std::int32_t driven_node,
                      std::vector<ContactPlane>& out);

 private:
  // A fixed-capacity candidate list: analytic obstacles first, then triangles. `overflow` means
  // more than fit: the owner queries the field directly instead.
  static constexpr int kCapacity = 24;
  struct Candidates {
    std::int32_t items[kCapacity];
    std::int8_t analytic = 0;
    std::int8_t total = 0;
    bool overflow = false;
    [[nodiscard]] std::span<const std::int32_t> analytic_span() const {
      return {items, static_cast<std::size_t>(analytic)};
    }
    [[nodiscard]] std::span<const std::int32_t> triangle_span() const {
      return {items + analytic, static_cast<std::size_t>(total - analytic)};
    }
  };
  // Lists in two flat arrays: the box each was gathered over (it answers any query whose reach
  // lies inside it; empty until first built), checked every step, and the candidates, read
  // only when the list is not empty.
  struct ListSet {
    std::vector<Aabb> boxes;
    std::vector<Candidates> candidates;
    void assign(std::size_t n) {
      boxes.assign(n, Aabb{{1, 1, 1}, {-1, -1, -1}});
      candidates.assign(n, Candidates{});
    }
  };

  // Scratch of one block of the vertex pass (and of the serial passes: block 0's).
  struct Scratch {
    std::vector<ObstacleHit> hits;
    FieldCandidates gathered;
    ContactCounts counts;
  };
  // Nodes per block of the vertex pass: fixed, so the blocks do not depend on the thread count.
  static constexpr std::size_t kNodeBlock = 1024;

  // The candidates of list `k` of `set`, for queries within [lo, hi]: reused when the list's box
  // contains that, else gathered again over it grown by half a skin (into `gathered`).
  const Candidates& covering(ListSet& set, std::size_t k, const Vec3& lo, const Vec3& hi,
                             bool triangles_only, FieldCandidates& gathered) {
    const Aabb& box = set.boxes[k];
    if (lo.x >= box.min.x && lo.y >= box.min.y && lo.z >= box.min.z && hi.x <= box.max.x &&
        hi.y <= box.max.y && hi.z <= box.max.z) {
      return set.candidates[k];
    }
    return rebuild(set, k, lo, hi, triangles_only, gathered);
  }
  const Candidates& rebuild(ListSet& set, std::size_t k, const Vec3& lo, const Vec3& hi,
                            bool triangles_only, FieldCandidates& gathered);
  // The vertex contacts of nodes [begin, end) into `scratch.counts`.
  void resolve_nodes(std::size_t begin, std::size_t end, std::span<const Vec3> start_positions,
                     std::span<Vec3> positions, std::span<Vec3> velocities,
                     std::int32_t driven_node, Scratch& scratch);
  void resolve_node(const Candidates& candidates, const Vec3& x0, Vec3& x, Vec3& v,
                    Scratch& scratch) const;
  // The moving obstacles against every node but the driven one, over the step t0 → t1.
  void resolve_moving(std::span<const Vec3> start_positions, std::span<Vec3> positions,
                      std::span<Vec3> velocities, std::int32_t driven_node, double t0, double t1,
                      ContactCounts& counts);
  void resolve_edges(std::span<const Vec3> start_positions, std::span<Vec3> positions,
                     std::span<Vec3> velocities, std::int32_t driven_node, ContactCounts& counts);
  // Whether any obstacle feature edge's bounds overlap [lo, hi].
  [[nodiscard]] bool feature_edge_within(const Vec3& lo, const Vec3& hi) const;
  // The same answer, skipping the query while [lo, hi] stays inside a box found free of feature
  // edges (a body resting on a large floor, far from its rim).
  [[nodiscard]] bool feature_edge_near(const Vec3& lo, const Vec3& hi);
  bool resolve_edge_pair(const Spring& spring, std::int32_t triangle,
                         std::span<const Vec3> start_positions, std::span<Vec3> positions,
                         std::span<Vec3> velocities, const Vec3& lo, const Vec3& hi);
  [[nodiscard]] double combined_friction(std::int32_t obstacle) const;
  // A pinned node (an anchored node of a soft obstacle) is never moved by a contact.
  [[nodiscard]] bool is_pinned(std::size_t node) const {
    return !model_->pinned.empty() && model_->pinned[node] != 0;
  }

  const ObstacleField* field_;
  const MovingObstacles* moving_;  // null or empty: no moving obstacles
  std::vector<MovingHit> moving_hits_;
  double time_ = 0.0;  // s, set_time()
  const SoftBodyModel* model_;
  ContactSettings settings_;
  std::vector<ObstacleHit> hits_;
  // Obstacle-mesh edges (unique, from field.mesh_faces()), the three edges of each triangle, a
  // per-edge visit stamp that deduplicates grid candidates, and the triangles' bounds.
  std::vector<Edge> obstacle_edges_;
  std::vector<std::array<std::int32_t, 3>> face_edges_;
  std::vector<std::uint32_t> edge_stamp_;
  std::uint32_t stamp_ = 0;
  Aabb mesh_bounds_;
  Aabb edge_free_box_{{1, 1, 1}, {-1, -1, -1}};  // holds no feature edge; empty until found
  bool edge_near_last_ = false;                  // the last exact query found a feature edge
  double half_skin_ = 0.0;
  ListSet node_lists_;
  ListSet spring_lists_;
  FieldCandidates gathered_;
  std::vector<Scratch> block_scratch_;  // one per node block, sized on the first resolve
};

}  // namespace softplan::native
