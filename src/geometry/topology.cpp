#include "geometry/topology.hpp"

#include <algorithm>

namespace softplan {

MeshTopology build_topology(const TriMesh& mesh) {
  MeshTopology t;
  const auto nv = static_cast<std::int32_t>(mesh.vertices.size());

  // Half-edges (min, max, opposite vertex) sorted: equal edges become adjacent, giving the unique
  // edges and, for edges with two faces, the two opposite vertices (the bending pair).
  struct HalfEdge {
    Edge edge;
    std::int32_t opposite;
  };
  std::vector<HalfEdge> half;
  half.reserve(mesh.faces.size() * 3);
  for (const Face& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = f[k];
      const std::int32_t b = f[(k + 1) % 3];
      half.push_back({{std::min(a, b), std::max(a, b)}, f[(k + 2) % 3]});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& l, const HalfEdge& r) {
    return l.edge != r.edge ? l.edge < r.edge : l.opposite < r.opposite;
  });
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j].edge == half[i].edge) ++j;
    t.edges.push_back(half[i].edge);
    if (j - i == 2) {
      const std::int32_t p = half[i].opposite;
      const std::int32_t q = half[i + 1].opposite;
      if (p != q) t.bending_pairs.push_back({std::min(p, q), std::max(p, q)});
    }
    i = j;
  }

  t.incident_face_count.assign(nv, 0);
  for (const Face& f : mesh.faces)
    for (std::int32_t v : f) ++t.incident_face_count[v];
  t.vertex_face_offsets.assign(nv + 1, 0);
  for (std::int32_t v = 0; v < nv; ++v)
    t.vertex_face_offsets[v + 1] = t.vertex_face_offsets[v] + t.incident_face_count[v];
  t.vertex_faces.assign(t.vertex_face_offsets.back(), 0);
  std::vector<std::int32_t> fill(t.vertex_face_offsets.begin(), t.vertex_face_offsets.end() - 1);
  for (std::size_t fi = 0; fi < mesh.faces.size(); ++fi)
    for (std::int32_t v : mesh.faces[fi]) t.vertex_faces[fill[v]++] = static_cast<std::int32_t>(fi);
  return t;
}

}  // namespace softplan
