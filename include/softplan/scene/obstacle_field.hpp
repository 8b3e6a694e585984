#pragma once
// ObstacleField: every obstacle of a scene behind one query interface. Planes, boxes and spheres
// are exact analytic shapes; mesh triangles are binned in one TriangleGrid. The simulator's
// contacts and the planner's clearance checks both use it, so they agree on what is solid.

#include <cstdint>
#include <optional>
#include <vector>

#include "softplan/geometry/triangle_grid.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

struct ObstacleHit {
  double signed_distance =
      0.0;      // m, negative inside a solid (planes, boxes, spheres; mesh: see below)
  Vec3 point;   // closest point on the obstacle surface
  Vec3 normal;  // unit, pointing out of the obstacle toward the query point
  std::int32_t obstacle = -1;  // index into Scene::obstacles
  std::int32_t triangle = -1;  // mesh obstacles: triangle index in the combined triangle list
};

// How mesh triangles are pruned. kBruteForce visits every triangle: kept only so benchmarks can
// measure what the grid saves.
enum class Broadphase { kTriangleGrid, kBruteForce };

class ObstacleField {
 public:
  ObstacleField() = default;
  explicit ObstacleField(const std::vector<Obstacle>& obstacles,
                         Broadphase broadphase = Broadphase::kTriangleGrid);

  // The nearest obstacle surface within max_distance of p (the search radius bounds the grid
  // query), or nullopt; a point inside a plane, box or sphere is always found (distance < 0).
  // Mesh obstacles are one-sided: the solid lies behind the faces (against the CCW normal), so the
  // distance is negative when p is behind its closest triangle.
  [[nodiscard]] std::optional<ObstacleHit> nearest(const Vec3& p, double max_distance) const;

  // All obstacles whose surface is within `margin` of p (or which contain p), one hit each (the
  // closest triangle of each mesh obstacle). Appends to `out`.
  void contacts(const Vec3& p, double margin, std::vector<ObstacleHit>& out) const;

  // True when p is at least `clearance` from every obstacle and outside every solid (closed mesh
  // obstacles included: a point deep inside one is found by ray parity).
  [[nodiscard]] bool is_clear(const Vec3& p, double clearance) const;

  // First time the swept point p0 -> p1 enters an obstacle (crosses a surface from outside to
  // inside): parameter t in [0, 1] and the outward normal there; nullopt if it does not.
  struct SweepHit {
    double t = 0.0;
    Vec3 normal;
    std::int32_t obstacle = -1;
  };
  [[nodiscard]] std::optional<SweepHit> sweep(const Vec3& p0, const Vec3& p1) const;

  // Combined triangles in world coordinates of every mesh obstacle *and every box* (boxes as 12
  // triangles), and the grid over them: edge-edge contact and sweeps use these, so a box edge is
  // an obstacle edge. Vertex contacts against boxes use the exact analytic box.
  [[nodiscard]] const std::vector<Vec3>& mesh_vertices() const { return mesh_vertices_; }
  [[nodiscard]] const std::vector<Face>& mesh_faces() const { return mesh_faces_; }
  [[nodiscard]] const std::vector<std::int32_t>& mesh_face_obstacle() const {
    return face_obstacle_;
  }
  [[nodiscard]] const TriangleGrid& grid() const { return grid_; }
  [[nodiscard]] const std::vector<Obstacle>& obstacles() const { return obstacles_; }

 private:
  struct MeshRange {
    std::int32_t obstacle;
    std::int32_t first_face;
    std::int32_t end_face;
    Aabb box;
    bool closed;
  };
  [[nodiscard]] bool inside_closed_mesh(const MeshRange& range, const Vec3& p) const;
  template <class Visit>
  void for_each_mesh_triangle_near(const Vec3& p, double radius, Visit&& visit) const;

  std::vector<Obstacle> obstacles_;
  template <class Visit>
  void for_each_triangle_in(const Vec3& lo, const Vec3& hi, Visit&& visit) const;

  std::vector<MeshRange> mesh_ranges_;  // mesh obstacles only (boxes use the exact box)
  Broadphase broadphase_ = Broadphase::kTriangleGrid;
  std::vector<Vec3> mesh_vertices_;
  std::vector<Face> mesh_faces_;
  std::vector<std::int32_t> face_obstacle_;
  std::vector<Vec3> face_normals_;    // unit, per mesh face: sweeps and one-sided distances
  std::vector<double> face_offsets_;  // dot(normal, first vertex): the face's plane
  std::vector<Aabb> face_boxes_;      // per mesh face: rejects grid candidates before exact tests
  TriangleGrid grid_;
};

}  // namespace softplan
