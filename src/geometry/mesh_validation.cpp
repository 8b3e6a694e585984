#include "geometry/mesh_validation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "geometry/measures.hpp"

namespace softplan {
namespace {

std::string edge_name(std::int32_t a, std::int32_t b) {
  return "(" + std::to_string(std::min(a, b)) + "," + std::to_string(std::max(a, b)) + ")";
}

// Shared by both validators: indices in range, finite coordinates, no degenerate face.
// Degenerate = a repeated index or an area below 1e-12 of the squared bounding-box diagonal.
void check_basic(const TriMesh& mesh, const std::string& name, std::vector<Diagnostic>& errors) {
  const SourceLocation where{name, 0, 0};
  if (mesh.vertices.empty() || mesh.faces.empty()) {
    errors.push_back(make_error(where, "", "mesh is empty (no vertices or no faces)"));
    return;
  }
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!is_finite(mesh.vertices[i])) {
      errors.push_back(make_error(where, "", "vertex " + std::to_string(i) + " is not finite"));
      return;
    }
  }
  const auto nv = static_cast<std::int64_t>(mesh.vertices.size());
  const Aabb box = bounding_box(mesh.vertices);
  const double min_area = 1e-12 * squared_norm(box.max - box.min);
  for (std::size_t fi = 0; fi < mesh.faces.size(); ++fi) {
    const Face& f = mesh.faces[fi];
    for (std::int32_t v : f) {
      if (v < 0 || v >= nv) {
        errors.push_back(make_error(where, "",
                                    "face " + std::to_string(fi) + " uses vertex " +
                                        std::to_string(v) + " of " + std::to_string(nv)));
        return;
      }
    }
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] ||
        triangle_area(mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]) <= min_area) {
      errors.push_back(make_error(where, "",
                                  "face " + std::to_string(fi) + " (" + std::to_string(f[0]) + "," +
                                      std::to_string(f[1]) + "," + std::to_string(f[2]) +
                                      ") is degenerate (zero area)"));
    }
  }
}

constexpr std::size_t kMaxReported = 5;  // of each kind: enough to locate, not a flood

std::int32_t find_root(std::vector<std::int32_t>& parent, std::int32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// On a closed 2-manifold every vertex's faces must form one fan: two solids touching at a single
// vertex (two tetrahedra sharing a tip) pass every edge test yet pinch the body at that node.
// Corners (face, vertex) are joined across each edge both faces share; a vertex whose corners
// fall into more than one group is non-manifold.
void check_vertex_fans(const TriMesh& mesh, const SourceLocation& where, std::size_t max_reported,
                       std::vector<Diagnostic>& errors) {
  const std::size_t corners = mesh.faces.size() * 3;
  std::vector<std::int32_t> parent;
  parent.reserve(corners);
  for (std::size_t c = 0; c < corners; ++c) parent.push_back(static_cast<std::int32_t>(c));
  struct EdgeCorner {
    Edge edge;
    std::int32_t corner_lo;  // corner of edge[0] in this face
    std::int32_t corner_hi;  // corner of edge[1]
  };
  // Appended in corner order (entry 3f + k is corner k of face f).
  std::vector<EdgeCorner> entries;
  entries.reserve(corners);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = mesh.faces[f][k];
      const std::int32_t b = mesh.faces[f][(k + 1) % 3];
      const auto ca = static_cast<std::int32_t>(3 * f) + k;
      const auto cb = static_cast<std::int32_t>(3 * f) + (k + 1) % 3;
      entries.push_back(a < b ? EdgeCorner{{a, b}, ca, cb} : EdgeCorner{{b, a}, cb, ca});
    }
  }
  std::sort(entries.begin(), entries.end(),
            [](const EdgeCorner& l, const EdgeCorner& r) { return l.edge < r.edge; });
  for (std::size_t i = 0; i + 1 < entries.size(); ++i) {
    if (entries[i].edge != entries[i + 1].edge) continue;
    parent[find_root(parent, entries[i].corner_lo)] = find_root(parent, entries[i + 1].corner_lo);
    parent[find_root(parent, entries[i].corner_hi)] = find_root(parent, entries[i + 1].corner_hi);
  }
  std::vector<std::int32_t> first_root(mesh.vertices.size(), -1);
  std::vector<char> reported(mesh.vertices.size(), 0);
  std::size_t count = 0;
  for (std::size_t c = 0; c < corners; ++c) {
    const std::int32_t v = mesh.faces[c / 3][c % 3];
    const std::int32_t r = find_root(parent, static_cast<std::int32_t>(c));
    if (first_root[v] < 0) {
      first_root[v] = r;
    } else if (first_root[v] != r && !reported[v]) {
      reported[v] = 1;
      if (count++ < max_reported) {
        errors.push_back(make_error(where, "",
                                    "vertex " + std::to_string(v) +
                                        " joins separate fans of faces (non-manifold vertex: "
                                        "two pieces touch at one point)"));
      }
    }
  }
}

// Duplicate faces: the same vertex set, whatever the winding.
void check_duplicate_faces(const TriMesh& mesh, const SourceLocation& where,
                           std::vector<Diagnostic>& errors) {
  std::vector<std::pair<Face, std::size_t>> sorted;
  sorted.reserve(mesh.faces.size());
  for (std::size_t fi = 0; fi < mesh.faces.size(); ++fi) {
    Face f = mesh.faces[fi];
    std::sort(f.begin(), f.end());
    sorted.emplace_back(f, fi);
  }
  std::sort(sorted.begin(), sorted.end());
  std::size_t reported = 0;
  for (std::size_t i = 1; i < sorted.size() && reported < kMaxReported; ++i) {
    if (sorted[i].first == sorted[i - 1].first) {
      errors.push_back(make_error(where, "",
                                  "faces " + std::to_string(sorted[i - 1].second) + " and " +
                                      std::to_string(sorted[i].second) + " are duplicates"));
      ++reported;
    }
  }
}

// Closed 2-manifold with consistent winding: each undirected edge has exactly two faces, which
// traverse it in opposite directions.
void check_edges(const TriMesh& mesh, const SourceLocation& where,
                 std::vector<Diagnostic>& errors) {
  struct Directed {
    Edge edge;     // sorted
    bool forward;  // traversed from edge[0] to edge[1]
  };
  std::vector<Directed> half;
  half.reserve(mesh.faces.size() * 3);
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = f[k];
      const std::int32_t b = f[(k + 1) % 3];
      half.push_back({{std::min(a, b), std::max(a, b)}, a < b});
    }
  std::sort(half.begin(), half.end(), [](const Directed& l, const Directed& r) {
    return l.edge != r.edge ? l.edge < r.edge : l.forward < r.forward;
  });
  std::size_t open = 0, nonmanifold = 0, flipped = 0;
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j].edge == half[i].edge) ++j;
    const std::size_t count = j - i;
    const std::string e = edge_name(half[i].edge[0], half[i].edge[1]);
    if (count == 1 && open++ < kMaxReported) {
      errors.push_back(make_error(where, "", "edge " + e + " has only one face: the mesh is open"));
    } else if (count > 2 && nonmanifold++ < kMaxReported) {
      errors.push_back(make_error(
          where, "",
          "edge " + e + " is shared by " + std::to_string(count) + " faces (not a 2-manifold)"));
    } else if (count == 2 && half[i].forward == half[i + 1].forward && flipped++ < kMaxReported) {
      errors.push_back(make_error(
          where, "", "the two faces at edge " + e + " have inconsistent winding (one is flipped)"));
    }
    i = j;
  }
  if (errors.empty()) check_vertex_fans(mesh, where, kMaxReported, errors);
}

// Every vertex used, one connected component.
void check_connected(const TriMesh& mesh, const SourceLocation& where,
                     std::vector<Diagnostic>& errors) {
  const auto nv = static_cast<std::int32_t>(mesh.vertices.size());
  std::vector<std::int32_t> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(nv, 0);
  for (const Face& f : mesh.faces) {
    for (std::int32_t v : f) used[v] = 1;
    parent[find_root(parent, f[1])] = find_root(parent, f[0]);
    parent[find_root(parent, f[2])] = find_root(parent, f[0]);
  }
  std::size_t unused = 0;
  for (std::int32_t v = 0; v < nv; ++v) {
    if (!used[v] && unused++ < kMaxReported)
      errors.push_back(
          make_error(where, "", "vertex " + std::to_string(v) + " is used by no face"));
  }
  std::int32_t components = 0;
  for (std::int32_t v = 0; v < nv; ++v)
    if (used[v] && find_root(parent, v) == v) ++components;
  if (components > 1) {
    errors.push_back(make_error(where, "",
                                "mesh has " + std::to_string(components) +
                                    " connected components; a soft body must be one piece"));
  }
}

}  // namespace

Result<TriMesh> validate_soft_body_mesh(TriMesh mesh, const std::string& name) {
  std::vector<Diagnostic> errors;
  const SourceLocation where{name, 0, 0};
  check_basic(mesh, name, errors);
  if (!errors.empty()) return Result<TriMesh>::failure(std::move(errors));
  check_duplicate_faces(mesh, where, errors);
  check_edges(mesh, where, errors);
  check_connected(mesh, where, errors);
  if (!errors.empty()) return Result<TriMesh>::failure(std::move(errors));

  const double volume = signed_volume(mesh);
  const Aabb box = bounding_box(mesh.vertices);
  const Vec3 extent = box.max - box.min;
  if (std::abs(volume) <= 1e-12 * extent.x * extent.y * extent.z || !std::isfinite(volume)) {
    return make_error(where, "", "mesh encloses no volume");
  }
  std::vector<Diagnostic> notices;
  if (volume < 0.0) {
    for (Face& f : mesh.faces) std::swap(f[1], f[2]);
    notices.push_back(
        make_notice(where, "", "faces were wound inward (signed volume < 0); flipped outward"));
  }
  return Result<TriMesh>(std::move(mesh), std::move(notices));
}

}  // namespace softplan
