// Placement of a soft obstacle's rest mesh and its anchored nodes (soft_obstacle_placement.hpp).
#include "scene/soft_obstacle_placement.hpp"

#include <algorithm>

namespace softplan {

TriMesh placed_rest_mesh(const SoftObstacle& obstacle) {
  TriMesh mesh = obstacle.body.mesh;
  for (Vec3& v : mesh.vertices) v = obstacle.rotation * v;
  translate_mesh(mesh, obstacle.body.position);
  return mesh;
}

bool inside_anchor_box(const Vec3& p, const AnchorBox& box) {
  return p.x >= box.min.x && p.x <= box.max.x && p.y >= box.min.y && p.y <= box.max.y &&
         p.z >= box.min.z && p.z <= box.max.z;
}

std::vector<std::uint8_t> anchored_nodes(std::span<const Vec3> nodes,
                                         std::span<const AnchorBox> anchors) {
  std::vector<std::uint8_t> pinned;
  if (anchors.empty()) return pinned;
  pinned.assign(nodes.size(), 0);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const bool inside = std::any_of(anchors.begin(), anchors.end(), [&](const AnchorBox& box) {
      return inside_anchor_box(nodes[i], box);
    });
    pinned[i] = inside ? 1 : 0;
  }
  return pinned;
}

}  // namespace softplan
