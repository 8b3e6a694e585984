#include "geometry/tet_topology.hpp"

#include <algorithm>
#include <array>
#include <cstddef>

namespace softplan {

double tet_signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(b - a, cross(c - a, d - a)) / 6.0;
}

double tet_mesh_volume(const TetMesh& mesh) {
  double volume = 0.0;
  for (const Tet& t : mesh.tets) {
    volume += tet_signed_volume(mesh.vertices[static_cast<std::size_t>(t[0])],
                                mesh.vertices[static_cast<std::size_t>(t[1])],
                                mesh.vertices[static_cast<std::size_t>(t[2])],
                                mesh.vertices[static_cast<std::size_t>(t[3])]);
  }
  return volume;
}

namespace {

// A positively oriented tet (a, b, c, d) has the outward faces (a, c, b), (a, b, d), (a, d, c) and
// (b, c, d) (opposite d, c, b and a): each counter-clockwise seen from away from the missing
// vertex.
constexpr std::array<std::array<std::size_t, 3>, 4> kLocalFaces{
    {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};

Face local_face(const Tet& t, std::size_t k) {
  const auto& local = kLocalFaces[k];
  return Face{t[local[0]], t[local[1]], t[local[2]]};
}

}  // namespace

TetBoundary tet_boundary(const TetMesh& mesh) {
  // Every tet face as (sorted triple, tet·4 + local face); after sorting, a boundary face is a
  // triple that occurs once. O(#T log #T), no hashing, the same order on every machine.
  struct Entry {
    Face key;
    std::int64_t slot;
  };
  std::vector<Entry> entries;
  entries.reserve(mesh.tets.size() * 4);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    for (std::size_t k = 0; k < 4; ++k) {
      Face key = local_face(mesh.tets[t], k);
      std::sort(key.begin(), key.end());
      entries.push_back({key, static_cast<std::int64_t>(t * 4 + k)});
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.key != b.key ? a.key < b.key : a.slot < b.slot;
  });
  std::vector<std::int64_t> once;
  for (std::size_t i = 0; i < entries.size();) {
    std::size_t j = i + 1;
    while (j < entries.size() && entries[j].key == entries[i].key) ++j;
    if (j - i == 1) once.push_back(entries[i].slot);
    i = j;
  }
  std::sort(once.begin(), once.end());
  TetBoundary boundary;
  boundary.faces.reserve(once.size());
  boundary.face_tets.reserve(once.size());
  for (const std::int64_t slot : once) {
    const auto t = static_cast<std::size_t>(slot / 4);
    boundary.faces.push_back(local_face(mesh.tets[t], static_cast<std::size_t>(slot % 4)));
    boundary.face_tets.push_back(static_cast<std::int32_t>(t));
  }
  return boundary;
}

TriMesh tet_surface_mesh(const TetMesh& mesh) {
  TriMesh surface;
  surface.vertices = mesh.vertices;
  surface.faces = tet_boundary(mesh).faces;
  return surface;
}

}  // namespace softplan
