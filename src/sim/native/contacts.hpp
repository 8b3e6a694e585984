#pragma once
// Contact handling of the native backend against an ObstacleField (docs/simulator.md,
// "Contacts"):
//   - continuous: each node's motion over the step is swept against the obstacles first, so a
//     node that moves farther than an obstacle's thickness in one step cannot tunnel;
//   - discrete: the exact closest point on every obstacle within the margin (plane, box, sphere,
//     mesh triangle through the field's triangle grid), resolved by projection to the margin,
//     restitution on the normal velocity and Coulomb friction on the tangential one;
//   - edge-edge: body edges against obstacle-mesh edges (boxes count as meshes there), for the
//     stretched body whose edge slides over a box edge no vertex touches;
//   - repulsion (contact-free mode): a force k·(margin − d)·n̂ inside the margin instead.
// All scratch memory is owned here and reused: no allocation per step once warm.

#include <cstdint>
#include <span>
#include <vector>

#include "softplan/scene/obstacle_field.hpp"
#include "softplan/sim/soft_body_model.hpp"

namespace softplan::native {

struct ContactSettings {
  double margin = 0.005;                // m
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
  ContactResolver(const ObstacleField& field, const SoftBodyModel& model,
                  const ContactSettings& settings);

  [[nodiscard]] bool has_obstacles() const { return !field_->obstacles().empty(); }

  // Projection response after integration: start_positions are the positions before the step
  // (#V), positions/velocities the integrated ones, corrected in place. `driven_node` (or -1) is
  // kinematic and left alone.
  ContactCounts resolve(std::span<const Vec3> start_positions, std::span<Vec3> positions,
                        std::span<Vec3> velocities, std::int32_t driven_node);

  // Contact-free mode: adds the repulsion field's force at `positions` into `forces`.
  ContactCounts add_repulsion(std::span<const Vec3> positions, std::span<Vec3> forces,
                              std::int32_t driven_node);

 private:
  void resolve_edges(std::span<const Vec3> start_positions, std::span<Vec3> positions,
                     std::span<Vec3> velocities, std::int32_t driven_node, ContactCounts& counts);
  [[nodiscard]] double combined_friction(std::int32_t obstacle) const;

  const ObstacleField* field_;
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
};

}  // namespace softplan::native
