#include "geometry/tet_validation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/tet_topology.hpp"

namespace softplan {
namespace {

std::string tet_name(std::size_t t, const Tet& tet) {
  return "tetrahedron " + std::to_string(t) + " (vertices " + std::to_string(tet[0]) + " " +
         std::to_string(tet[1]) + " " + std::to_string(tet[2]) + " " + std::to_string(tet[3]) + ")";
}

std::optional<std::string> check_corners(const TetMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& tet = mesh.tets[t];
    for (std::size_t k = 0; k < 4; ++k) {
      if (tet[k] < 0 || static_cast<std::size_t>(tet[k]) >= n) {
        return tet_name(t, tet) + " names a vertex outside [0, " + std::to_string(n) + ")";
      }
      for (std::size_t j = 0; j < k; ++j) {
        if (tet[j] == tet[k]) return tet_name(t, tet) + " names a vertex twice";
      }
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3& p = mesh.vertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return "vertex " + std::to_string(v) + " has a coordinate that is not finite";
    }
  }
  return std::nullopt;
}

// Two tets with the same corners, or a face in more than two tets: the mesh is not a partition.
std::optional<std::string> check_sharing(const TetMesh& mesh) {
  std::vector<std::pair<Tet, std::size_t>> sorted(mesh.tets.size());
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    sorted[t] = {mesh.tets[t], t};
    std::sort(sorted[t].first.begin(), sorted[t].first.end());
  }
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    if (sorted[k].first == sorted[k - 1].first) {
      return "tetrahedra " + std::to_string(sorted[k - 1].second) + " and " +
             std::to_string(sorted[k].second) + " have the same four vertices";
    }
  }
  std::vector<std::pair<std::array<std::int32_t, 3>, std::size_t>> faces;
  faces.reserve(4 * sorted.size());
  for (const auto& [tet, t] : sorted) {
    // tet is sorted, so each triple dropping one corner is sorted too.
    faces.push_back({{tet[1], tet[2], tet[3]}, t});
    faces.push_back({{tet[0], tet[2], tet[3]}, t});
    faces.push_back({{tet[0], tet[1], tet[3]}, t});
    faces.push_back({{tet[0], tet[1], tet[2]}, t});
  }
  std::sort(faces.begin(), faces.end());
  for (std::size_t k = 2; k < faces.size(); ++k) {
    if (faces[k].first == faces[k - 2].first) {
      const auto& f = faces[k].first;
      return "the triangle (" + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " +
             std::to_string(f[2]) + ") is a face of three or more tetrahedra (" +
             std::to_string(faces[k - 2].second) + ", " + std::to_string(faces[k - 1].second) +
             ", " + std::to_string(faces[k].second) + ")";
    }
  }
  return std::nullopt;
}

// Flat tets are errors; a mesh wound the other way throughout is flipped (with a notice); one
// of mixed orientation is an error naming the first tet against the majority.
std::optional<std::string> orient(TetMesh& mesh, std::vector<Diagnostic>& notices,
                                  std::string_view shown_name) {
  std::vector<int> sign(mesh.tets.size());
  std::size_t negative = 0;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& tet = mesh.tets[t];
    std::array<Vec3, 4> p{};
    for (std::size_t k = 0; k < 4; ++k) p[k] = mesh.vertices[static_cast<std::size_t>(tet[k])];
    double longest = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t j = i + 1; j < 4; ++j) longest = std::max(longest, norm(p[i] - p[j]));
    }
    const double volume = tet_signed_volume(p[0], p[1], p[2], p[3]);
    if (!(std::abs(volume) > kFlatTetRatio * longest * longest * longest)) {
      return tet_name(t, tet) + " is flat (volume " + std::to_string(volume) +
             " for a longest edge of " + std::to_string(longest) + ")";
    }
    sign[t] = volume > 0.0 ? 1 : -1;
    negative += volume < 0.0 ? 1 : 0;
  }
  if (negative == mesh.tets.size()) {
    for (Tet& tet : mesh.tets) std::swap(tet[2], tet[3]);
    notices.push_back(make_notice({std::string(shown_name), 0, 0}, "",
                                  "all " + std::to_string(negative) +
                                      " tetrahedra are negatively oriented (the file's "
                                      "convention); every one was flipped"));
    return std::nullopt;
  }
  if (negative == 0) return std::nullopt;
  const int minority = 2 * negative <= mesh.tets.size() ? -1 : 1;
  const auto first =
      static_cast<std::size_t>(std::find(sign.begin(), sign.end(), minority) - sign.begin());
  return tet_name(first, mesh.tets[first]) + " is inverted: " + std::to_string(negative) + " of " +
         std::to_string(mesh.tets.size()) +
         " tetrahedra are negatively oriented, the rest positively";
}

// Vertices no tet uses are dropped and the rest renumbered in their order.
void drop_unused(TetMesh& mesh, std::vector<Diagnostic>& notices, std::string_view shown_name) {
  std::vector<std::int32_t> index(mesh.vertices.size(), -1);
  for (const Tet& tet : mesh.tets) {
    for (const std::int32_t v : tet) index[static_cast<std::size_t>(v)] = 0;
  }
  std::vector<Vec3> kept;
  for (std::size_t v = 0; v < index.size(); ++v) {
    if (index[v] < 0) continue;
    index[v] = static_cast<std::int32_t>(kept.size());
    kept.push_back(mesh.vertices[v]);
  }
  if (kept.size() == mesh.vertices.size()) return;
  notices.push_back(make_notice({std::string(shown_name), 0, 0}, "",
                                std::to_string(mesh.vertices.size() - kept.size()) + " of " +
                                    std::to_string(mesh.vertices.size()) +
                                    " vertices belong to no tetrahedron and were dropped"));
  for (Tet& tet : mesh.tets) {
    for (std::int32_t& v : tet) v = index[static_cast<std::size_t>(v)];
  }
  mesh.vertices = std::move(kept);
}

// A notice when some boundary edge is on other than two boundary faces.
void check_boundary(const TetMesh& mesh, std::vector<Diagnostic>& notices,
                    std::string_view shown_name) {
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;
  for (const Face& f : tet_boundary(mesh).faces) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int32_t a = f[k];
      const std::int32_t b = f[(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  std::size_t bad = 0;
  std::pair<std::int32_t, std::int32_t> first{-1, -1};
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) {
      if (bad == 0) first = edges[i];
      ++bad;
    }
    i = j;
  }
  if (bad == 0) return;
  notices.push_back(
      make_notice({std::string(shown_name), 0, 0}, "",
                  "the boundary is not a closed 2-manifold: " + std::to_string(bad) +
                      " edges are on other than two boundary faces (the first: vertices " +
                      std::to_string(first.first) + " " + std::to_string(first.second) + ")"));
}

}  // namespace

Result<TetMesh> validate_tet_mesh(TetMesh mesh, std::string_view shown_name) {
  const SourceLocation where{std::string(shown_name), 0, 0};
  if (mesh.tets.empty()) return make_error(where, "", "the mesh has no tetrahedra");
  if (auto bad = check_corners(mesh)) return make_error(where, "", *bad);
  if (auto bad = check_sharing(mesh)) return make_error(where, "", *bad);
  std::vector<Diagnostic> notices;
  if (auto bad = orient(mesh, notices, shown_name)) return make_error(where, "", *bad);
  drop_unused(mesh, notices, shown_name);
  check_boundary(mesh, notices, shown_name);
  return Result<TetMesh>(std::move(mesh), std::move(notices));
}

}  // namespace softplan
