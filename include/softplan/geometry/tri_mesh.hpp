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

/// One triangle: three indices into TriMesh::vertices, counter-clockwise seen from outside.
using Face = std::array<std::int32_t, 3>;
using Edge = std::array<std::int32_t, 2>;  ///< a mesh edge's vertex indices, always [0] < [1]

/// A triangle mesh as two flat arrays (see the file comment).
struct TriMesh {
  std::vector<Vec3> vertices;  ///< #V positions, m
  std::vector<Face> faces;     ///< #F triangles, outward normals (counter-clockwise from outside)
};

/// An axis-aligned box; min ≤ max in every coordinate for a non-empty box.
struct Aabb {
  Vec3 min;  ///< the lower corner, m
  Vec3 max;  ///< the upper corner, m
};

/// Whether p lies in the closed box (false for a NaN coordinate).
[[nodiscard]] constexpr bool contains(const Aabb& box, const Vec3& p) {
  return p.x >= box.min.x && p.y >= box.min.y && p.z >= box.min.z && p.x <= box.max.x &&
         p.y <= box.max.y && p.z <= box.max.z;
}

/// Axis-aligned bounding box of the vertices; {0,0} for an empty mesh (both corners at the origin).
Aabb bounding_box(const std::vector<Vec3>& points);

/// Mean of the vertex positions (the unweighted centroid of the node cloud); the origin for no
/// points.
Vec3 vertex_centroid(const std::vector<Vec3>& points);

/// Rigid transform in place: x -> R*(s*x) + t (scale s first, then rotation R, then the
/// translation t in m; a similarity rather than rigid when s ≠ 1). Faces are unchanged.
void transform_mesh(TriMesh& mesh, const Mat3& rotation, double scale, const Vec3& translation);
/// Moves every vertex by `translation` (m) in place: x -> x + t.
void translate_mesh(TriMesh& mesh, const Vec3& translation);

}  // namespace softplan
