#pragma once
// Where a soft obstacle's rest nodes are in the world, and which of them its anchors pin: one
// definition for the loader's checks (anchors that pin nothing, the start overlap, the bounds)
// and the simulators' models (build_soft_obstacle_model), so that they agree node for node.

#include <cstdint>
#include <span>
#include <vector>

#include "softplan/scene/scene.hpp"

namespace softplan {

// The rest mesh turned by obstacle.rotation about its centroid (body.mesh is centred at the
// origin) and then moved to body.position.
TriMesh placed_rest_mesh(const SoftObstacle& obstacle);

// Closed box: min <= p <= max on every axis.
bool inside_anchor_box(const Vec3& p, const AnchorBox& box);

// #nodes flags, 1 for a node inside any of the boxes; empty when there are no boxes.
std::vector<std::uint8_t> anchored_nodes(std::span<const Vec3> nodes,
                                         std::span<const AnchorBox> anchors);

}  // namespace softplan
