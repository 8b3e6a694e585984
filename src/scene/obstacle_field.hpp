#pragma once
// ObstacleField: every obstacle of a scene behind one query interface. Planes, boxes and spheres
// are exact analytic shapes; mesh triangles (and every box as 12 triangles, for edge contacts and
// sweeps) sit in one bounding-volume hierarchy, memory O(triangles) whatever their sizes. The
// simulator's contacts and sweeps, the planner's clearance and the inside test all use it, so
// they agree on what is solid.
//
// Mesh parts (docs/scene-format.md, "Meshes from files"): a solid part (closed, wound outward)
// has an inside, and its distance is negative behind its faces; a two-sided sheet (an open part,
// or any part of a `sides: two_sided` mesh) has no inside: its distance is unsigned and its normal
// points to the side the query point is on.
//
// Obstacles with a `motion` are left out (they stay in obstacles() for their friction and names):
// MovingObstacles (moving_obstacles.hpp) answers for them, at a time.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "geometry/triangle_bvh.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

struct ObstacleHit {
  double signed_distance = 0.0;  // m, negative inside a solid
  Vec3 point;                    // closest point on the obstacle surface
  Vec3 normal;                   // unit, pointing out of the obstacle toward the query point
  std::int32_t obstacle = -1;    // index into Scene::obstacles
  std::int32_t triangle = -1;    // mesh obstacles: triangle index in the combined triangle list
};

// How mesh triangles are pruned. kBruteForce visits every triangle: kept only so benchmarks and
// tests can measure and check what the hierarchy saves.
enum class Broadphase { kBvh, kBruteForce };

// A query's candidates, for callers that reuse them over several queries nearby (the native
// contacts' per-node lists): analytic obstacle indices and triangle indices.
struct FieldCandidates {
  std::vector<std::int32_t> analytic;
  std::vector<std::int32_t> triangles;
  void clear() {
    analytic.clear();
    triangles.clear();
  }
};

class ObstacleField {
 public:
  ObstacleField() = default;
  explicit ObstacleField(const std::vector<Obstacle>& obstacles,
                         Broadphase broadphase = Broadphase::kBvh);

  // The nearest obstacle surface within max_distance of p, or nullopt; a point inside a plane,
  // box or sphere is always found (distance < 0).
  [[nodiscard]] std::optional<ObstacleHit> nearest(const Vec3& p, double max_distance) const;

  // All obstacles whose surface is within `margin` of p (or which contain p), one hit each (the
  // closest triangle of each mesh obstacle). Appends to `out`.
  void contacts(const Vec3& p, double margin, std::vector<ObstacleHit>& out) const;

  // True when p is at least `clearance` from every obstacle and outside every solid (a point deep
  // inside a closed mesh part is found by a robust ray-parity test).
  [[nodiscard]] bool is_clear(const Vec3& p, double clearance) const;

  // True when p is inside a solid mesh part (not boxes, spheres or planes: see nearest).
  [[nodiscard]] bool inside_mesh_solid(const Vec3& p) const;

  // True when p is inside obstacle `obstacle` (an index into Scene::obstacles): behind a plane,
  // inside a box or sphere (signed distance < 0), inside one of a mesh obstacle's solid parts
  // (the ray-parity test of inside_mesh_solid). A two-sided sheet has no inside.
  [[nodiscard]] bool inside(std::int32_t obstacle, const Vec3& p) const;

  // First time the swept point p0 -> p1 enters an obstacle: crosses a solid's surface from
  // outside to inside, or a sheet from either side. t in [0, 1], the normal facing p0's side.
  struct SweepHit {
    double t = 0.0;
    Vec3 normal;
    std::int32_t obstacle = -1;
  };
  [[nodiscard]] std::optional<SweepHit> sweep(const Vec3& p0, const Vec3& p1) const;

  // Everything that may matter to a point moving inside the box [lo, hi]: analytic obstacles
  // whose bounds reach the box (or that contain it) and triangles whose bounds overlap it.
  // Replaces the contents of `out`.
  void gather(const Vec3& lo, const Vec3& hi, FieldCandidates& out) const;
  // contacts() and sweep() restricted to gathered candidates: the same answers whenever the
  // candidates were gathered over a box containing the query's reach (p ± 2·margin; the segment).
  void contacts_among(const Vec3& p, double margin, std::span<const std::int32_t> analytic,
                      std::span<const std::int32_t> triangles, std::vector<ObstacleHit>& out) const;
  [[nodiscard]] std::optional<SweepHit> sweep_among(const Vec3& p0, const Vec3& p1,
                                                    std::span<const std::int32_t> analytic,
                                                    std::span<const std::int32_t> triangles) const;

  // Combined triangles in world coordinates of every mesh obstacle *and every box* (boxes as 12
  // triangles), and the hierarchy over them: edge-edge contact uses these, so a box edge is an
  // obstacle edge. Vertex contacts against boxes use the exact analytic box.
  [[nodiscard]] const std::vector<Vec3>& mesh_vertices() const { return mesh_vertices_; }
  [[nodiscard]] const std::vector<Face>& mesh_faces() const { return mesh_faces_; }
  [[nodiscard]] const std::vector<std::int32_t>& mesh_face_obstacle() const {
    return face_obstacle_;
  }
  [[nodiscard]] bool face_is_two_sided(std::int32_t t) const {
    return face_two_sided_[static_cast<std::size_t>(t)] != 0;
  }
  [[nodiscard]] const TriangleBvh& bvh() const { return bvh_; }
  // The obstacles, without their mesh arrays (those live once, in the combined arrays above).
  [[nodiscard]] const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  // Heap bytes held by the field (triangles, per-face data, hierarchy), for the bench.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  struct SolidPart {
    std::int32_t first_face;
    std::int32_t end_face;
    Aabb box;
  };
  void add_triangles(const TriMesh& tris, std::int32_t obstacle, bool mesh_obstacle,
                     std::span<const MeshPart> parts);
  [[nodiscard]] bool inside_part(const SolidPart& part, const Vec3& p) const;
  [[nodiscard]] double winding_number(const SolidPart& part, const Vec3& p) const;
  [[nodiscard]] ObstacleHit triangle_hit(std::int32_t t, const Vec3& p) const;
  [[nodiscard]] bool is_mesh_face(std::int32_t t) const {
    return face_is_mesh_[static_cast<std::size_t>(t)] != 0;
  }
  template <class Visit>
  void for_each_triangle_in(const Vec3& lo, const Vec3& hi, Visit&& visit) const;
  template <class ForEachTriangle>
  void collect_contacts(const Vec3& p, double margin, std::span<const std::int32_t> analytic,
                        ForEachTriangle&& for_each_triangle, std::vector<ObstacleHit>& out) const;
  template <class ForEachTriangle>
  std::optional<SweepHit> sweep_over(const Vec3& p0, const Vec3& p1,
                                     std::span<const std::int32_t> analytic,
                                     ForEachTriangle&& for_each_triangle) const;

  std::vector<Obstacle> obstacles_;
  std::vector<std::int32_t> all_analytic_;  // planes, boxes, spheres
  std::vector<SolidPart> solids_;
  Broadphase broadphase_ = Broadphase::kBvh;
  std::vector<Vec3> mesh_vertices_;
  std::vector<Face> mesh_faces_;
  std::vector<std::int32_t> face_obstacle_;
  std::vector<Vec3> face_normals_;            // unit, per face: sweeps and one-sided distances
  std::vector<std::uint8_t> face_two_sided_;  // per face: a sheet's face
  std::vector<std::uint8_t> face_is_mesh_;    // per face: a mesh obstacle's (not a box's)
  TriangleBvh bvh_;
};

}  // namespace softplan
