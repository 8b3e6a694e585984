#include "geometry/generators.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace softplan {
namespace {

// Icosahedron with golden-ratio coordinates, faces CCW seen from outside.
TriMesh icosahedron() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriMesh m;
  m.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& v : m.vertices) v = normalized(v);
  return m;
}

// One 1-to-4 subdivision; midpoints are shared through an edge-keyed map so the mesh stays
// closed. New vertices are appended in face order, which makes the numbering deterministic.
void subdivide(TriMesh& m) {
  std::unordered_map<std::uint64_t, std::int32_t> midpoint;
  midpoint.reserve(m.faces.size() * 2);
  auto mid = [&](std::int32_t a, std::int32_t b) {
    const auto lo = static_cast<std::uint64_t>(std::min(a, b));
    const auto hi = static_cast<std::uint64_t>(std::max(a, b));
    const std::uint64_t key = (lo << 32) | hi;
    auto [it, inserted] = midpoint.try_emplace(key, static_cast<std::int32_t>(m.vertices.size()));
    if (inserted) m.vertices.push_back(normalized(m.vertices[a] + m.vertices[b]));
    return it->second;
  };
  std::vector<Face> faces;
  faces.reserve(m.faces.size() * 4);
  for (const Face& f : m.faces) {
    const std::int32_t ab = mid(f[0], f[1]);
    const std::int32_t bc = mid(f[1], f[2]);
    const std::int32_t ca = mid(f[2], f[0]);
    faces.push_back({f[0], ab, ca});
    faces.push_back({f[1], bc, ab});
    faces.push_back({f[2], ca, bc});
    faces.push_back({ab, bc, ca});
  }
  m.faces = std::move(faces);
}

}  // namespace

TriMesh make_icosphere(int level, double radius) {
  TriMesh m = icosahedron();
  for (int i = 0; i < level; ++i) subdivide(m);
  for (Vec3& v : m.vertices) v *= radius;
  return m;
}

TriMesh make_ellipsoid(int level, const Vec3& radii) {
  TriMesh m = make_icosphere(level, 1.0);
  for (Vec3& v : m.vertices) v = {v.x * radii.x, v.y * radii.y, v.z * radii.z};
  return m;
}

TriMesh make_box(const Vec3& h) {
  TriMesh m;
  m.vertices = {{-h.x, -h.y, -h.z}, {h.x, -h.y, -h.z}, {h.x, h.y, -h.z}, {-h.x, h.y, -h.z},
                {-h.x, -h.y, h.z},  {h.x, -h.y, h.z},  {h.x, h.y, h.z},  {-h.x, h.y, h.z}};
  m.faces = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
             {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
  return m;
}

TriMesh make_sheet(double width, double height, int resolution) {
  TriMesh m;
  const int n = resolution;
  const int row = n + 1;
  m.vertices.reserve(static_cast<std::size_t>(row) * static_cast<std::size_t>(row));
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.vertices.push_back({width * (static_cast<double>(i) / n - 0.5),
                            height * (static_cast<double>(j) / n - 0.5), 0.0});
    }
  }
  m.faces.reserve(2 * static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::int32_t a = j * row + i;
      m.faces.push_back({a, a + 1, a + row + 1});
      m.faces.push_back({a, a + row + 1, a + row});
    }
  }
  return m;
}

}  // namespace softplan
