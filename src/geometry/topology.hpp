#pragma once
// Topology derived once from a closed triangle mesh (it does not change during a simulation).

#include <cstdint>
#include <vector>

#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

struct MeshTopology {
  // Unique undirected edges, [0] < [1], sorted lexicographically: #E by 2. The structural springs.
  std::vector<Edge> edges;
  // For each interior edge (in `edges` order) the two vertices opposite it in its two faces: the
  // end points of a bending spring. #B by 2, [0] < [1].
  std::vector<Edge> bending_pairs;
  // Number of faces incident to each vertex (the original report's valence). #V.
  std::vector<std::int32_t> incident_face_count;
  // Vertex-to-face adjacency in compressed rows: the faces around vertex v are
  // vertex_faces[vertex_face_offsets[v] .. vertex_face_offsets[v + 1]). #V+1 and #(3F).
  std::vector<std::int32_t> vertex_face_offsets;
  std::vector<std::int32_t> vertex_faces;
};

MeshTopology build_topology(const TriMesh& mesh);

}  // namespace softplan
