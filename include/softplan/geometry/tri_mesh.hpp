#pragma once
/// @file
/// TriMesh: a triangle mesh as two flat arrays. Positions in metres.
///   vertices: #V by 3 doubles (std::vector<Vec3> is contiguous)
///   faces:    #F by 3 vertex indices, counter-clockwise seen from outside (outward normals)

#include <array>
#include <cstdint>
#include <vector>

#include "softplan/geometry/mat3.hpp"
#include "softplan/geometry/vec3.hpp"

namespace softplan {

using Face = std::array<std::int32_t, 3>;
using Edge = std::array<std::int32_t, 2>;  ///< always stored with [0] < [1]

struct TriMesh {
  std::vector<Vec3> vertices;
  std::vector<Face> faces;
};

struct Aabb {
  Vec3 min;
  Vec3 max;
};

/// Whether p lies in the closed box (false for a NaN coordinate).
[[nodiscard]] constexpr bool contains(const Aabb& box, const Vec3& p) {
  return p.x >= box.min.x && p.y >= box.min.y && p.z >= box.min.z && p.x <= box.max.x &&
         p.y <= box.max.y && p.z <= box.max.z;
}

/// Axis-aligned bounding box of the vertices; {0,0} for an empty mesh.
Aabb bounding_box(const std::vector<Vec3>& points);

/// Mean of the vertex positions (the unweighted centroid of the node cloud).
Vec3 vertex_centroid(const std::vector<Vec3>& points);

/// Rigid transform in place: x -> R*(s*x) + t.
void transform_mesh(TriMesh& mesh, const Mat3& rotation, double scale, const Vec3& translation);
void translate_mesh(TriMesh& mesh, const Vec3& translation);

}  // namespace softplan
