// The overlap of two rest meshes (rest_overlap.hpp), by the ObstacleField of each: its inside
// test (ray parity for a closed part; a sheet has none), distances and edge sweeps, so that the
// loader judges a start the way the simulator's contacts would.
#include "scene/rest_overlap.hpp"

#include <vector>

#include "geometry/topology.hpp"
#include "scene/obstacle_field.hpp"
#include "scene/scene_reading.hpp"

namespace softplan {
namespace {

ObstacleField field_of(const TriMesh& mesh, const std::string& name) {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.name = name;
  o.mesh = mesh;
  o.sides = MeshSides::kAuto;  // closed: a solid with an inside; open: a two-sided sheet
  return ObstacleField(std::vector<Obstacle>{o});
}

std::string node_text(std::size_t i, const std::string& of, const Vec3& p) {
  return "node " + std::to_string(i) + " of " + of + " at " + scene_detail::vec_text(p);
}

// The first node of `nodes` inside `field` or within `margin` of it, described.
std::optional<std::string> node_near(const TriMesh& nodes, const std::string& nodes_name,
                                     const ObstacleField& field, const std::string& field_name,
                                     double margin) {
  for (std::size_t i = 0; i < nodes.vertices.size(); ++i) {
    const Vec3& p = nodes.vertices[i];
    if (field.inside_mesh_solid(p)) {
      return node_text(i, nodes_name, p) + " is inside " + field_name;
    }
    if (!field.is_clear(p, margin)) {
      return node_text(i, nodes_name, p) + " is within " + scene_detail::format_number(margin) +
             " m of " + field_name;
    }
  }
  return std::nullopt;
}

// The first edge of `mesh` that crosses a triangle of `field`, described.
std::optional<std::string> edge_crossing(const TriMesh& mesh, const std::string& mesh_name,
                                         const ObstacleField& field,
                                         const std::string& field_name) {
  for (const Edge& e : build_topology(mesh).edges) {
    const Vec3& p0 = mesh.vertices[static_cast<std::size_t>(e[0])];
    const Vec3& p1 = mesh.vertices[static_cast<std::size_t>(e[1])];
    // Both ways: the sweep reports entering a solid, so a crossing edge enters from one end.
    if (field.sweep(p0, p1) || field.sweep(p1, p0)) {
      return "the edge between " + node_text(static_cast<std::size_t>(e[0]), mesh_name, p0) +
             " and node " + std::to_string(e[1]) + " crosses the surface of " + field_name;
    }
  }
  return std::nullopt;
}

bool boxes_apart(const TriMesh& a, const TriMesh& b, double margin) {
  const Aabb ba = bounding_box(a.vertices);
  const Aabb bb = bounding_box(b.vertices);
  return ba.min.x > bb.max.x + margin || bb.min.x > ba.max.x + margin ||
         ba.min.y > bb.max.y + margin || bb.min.y > ba.max.y + margin ||
         ba.min.z > bb.max.z + margin || bb.min.z > ba.max.z + margin;
}

}  // namespace

std::optional<std::string> rest_mesh_overlap(const TriMesh& a, const std::string& a_name,
                                             const TriMesh& b, const std::string& b_name,
                                             double margin) {
  if (a.vertices.empty() || b.vertices.empty() || boxes_apart(a, b, margin)) return std::nullopt;
  const ObstacleField field_a = field_of(a, a_name);
  const ObstacleField field_b = field_of(b, b_name);
  if (auto why = node_near(a, a_name, field_b, b_name, margin)) return why;
  if (auto why = node_near(b, b_name, field_a, a_name, margin)) return why;
  if (auto why = edge_crossing(a, a_name, field_b, b_name)) return why;
  return edge_crossing(b, b_name, field_a, a_name);
}

}  // namespace softplan
