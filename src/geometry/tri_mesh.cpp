#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

Aabb bounding_box(const std::vector<Vec3>& points) {
  if (points.empty()) return {};
  Aabb box{points.front(), points.front()};
  for (const Vec3& p : points) {
    box.min = component_min(box.min, p);
    box.max = component_max(box.max, p);
  }
  return box;
}

Vec3 vertex_centroid(const std::vector<Vec3>& points) {
  Vec3 sum;
  for (const Vec3& p : points) sum += p;
  return points.empty() ? sum : sum / static_cast<double>(points.size());
}

void transform_mesh(TriMesh& mesh, const Mat3& rotation, double scale, const Vec3& translation) {
  for (Vec3& v : mesh.vertices) v = rotation * (v * scale) + translation;
}

void translate_mesh(TriMesh& mesh, const Vec3& translation) {
  for (Vec3& v : mesh.vertices) v += translation;
}

}  // namespace softplan
