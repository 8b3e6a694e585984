#include "geometry/topology.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "geometry/generators.hpp"

namespace softplan {
namespace {

TEST(Topology, IcosphereSatisfiesEulerAndEdgeCounts) {
  for (int level = 0; level <= 4; ++level) {
    const TriMesh m = make_icosphere(level, 1.0);
    const MeshTopology t = build_topology(m);
    const auto v = static_cast<long>(m.vertices.size());
    const auto e = static_cast<long>(t.edges.size());
    const auto f = static_cast<long>(m.faces.size());
    EXPECT_EQ(v - e + f, 2) << "Euler characteristic of a sphere";
    EXPECT_EQ(2 * e, 3 * f);
    EXPECT_EQ(t.bending_pairs.size(), t.edges.size()) << "closed mesh: every edge is interior";
    EXPECT_EQ(std::accumulate(t.incident_face_count.begin(), t.incident_face_count.end(), 0L),
              3 * f);
    EXPECT_EQ(t.vertex_face_offsets.back(), 3 * f);
  }
}

TEST(Topology, EdgesAreUniqueSortedAndOrdered) {
  const MeshTopology t = build_topology(make_icosphere(2, 1.0));
  for (std::size_t i = 0; i < t.edges.size(); ++i) {
    EXPECT_LT(t.edges[i][0], t.edges[i][1]);
    if (i > 0) {
      EXPECT_LT(t.edges[i - 1], t.edges[i]);
    }
  }
}

TEST(Topology, IcosahedronValencesAndAdjacency) {
  const TriMesh m = make_icosphere(0, 1.0);
  const MeshTopology t = build_topology(m);
  for (std::int32_t c : t.incident_face_count) EXPECT_EQ(c, 5);
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    for (std::int32_t k = t.vertex_face_offsets[v]; k < t.vertex_face_offsets[v + 1]; ++k) {
      const Face& f = m.faces[t.vertex_faces[k]];
      EXPECT_TRUE(f[0] == static_cast<std::int32_t>(v) || f[1] == static_cast<std::int32_t>(v) ||
                  f[2] == static_cast<std::int32_t>(v));
    }
  }
}

TEST(Topology, BendingPairsAreTheOppositeVertices) {
  // Two triangles sharing edge (0,1): the bending pair is (2,3).
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, -1, 0}};
  m.faces = {{0, 1, 2}, {1, 0, 3}};
  const MeshTopology t = build_topology(m);
  ASSERT_EQ(t.bending_pairs.size(), 1u);
  EXPECT_EQ(t.bending_pairs[0], (Edge{2, 3}));
  EXPECT_EQ(t.edges.size(), 5u);
}

}  // namespace
}  // namespace softplan
