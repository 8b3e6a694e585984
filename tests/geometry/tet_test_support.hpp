#pragma once
// Shared by the tet tests: small meshes written by hand, and the quality measures they check.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "geometry/tet_topology.hpp"
#include "softplan/base/result.hpp"
#include "softplan/geometry/tet_mesh.hpp"

namespace softplan::tet_test {

inline std::string all_messages(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) text += d.to_string() + "\n";
  return text;
}

// The first error of a result that must have failed.
inline Diagnostic first_error(const Result<TetMesh>& r) {
  EXPECT_FALSE(r.ok()) << "expected an error";
  for (const Diagnostic& d : r.diagnostics()) {
    if (d.severity == Severity::kError) return d;
  }
  ADD_FAILURE() << "no error among: " << all_messages(r.diagnostics());
  return {};
}

inline bool has_notice(const Result<TetMesh>& r, const std::string& fragment) {
  return std::any_of(r.diagnostics().begin(), r.diagnostics().end(), [&](const Diagnostic& d) {
    return d.severity == Severity::kNotice && d.message.find(fragment) != std::string::npos;
  });
}

// The smallest dihedral angle of a tet, radians.
inline double min_dihedral(const std::array<Vec3, 4>& p) {
  double smallest = std::numbers::pi;
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = i + 1; j < 4; ++j) {
      // The edge (i, j) and the two other corners k, l.
      std::array<std::size_t, 2> other{};
      std::size_t n = 0;
      for (std::size_t k = 0; k < 4; ++k) {
        if (k != i && k != j) other[n++] = k;
      }
      const Vec3 e = normalized(p[j] - p[i]);
      Vec3 a = p[other[0]] - p[i];
      Vec3 b = p[other[1]] - p[i];
      a = a - e * dot(a, e);
      b = b - e * dot(b, e);
      const double c = std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0);
      smallest = std::min(smallest, std::acos(c));
    }
  }
  return smallest;
}

inline double mesh_min_dihedral(const TetMesh& m) {
  double smallest = std::numbers::pi;
  for (const Tet& t : m.tets) {
    std::array<Vec3, 4> p{};
    for (std::size_t k = 0; k < 4; ++k) p[k] = m.vertices[static_cast<std::size_t>(t[k])];
    smallest = std::min(smallest, min_dihedral(p));
  }
  return smallest;
}

inline bool all_positive(const TetMesh& m) {
  return std::all_of(m.tets.begin(), m.tets.end(), [&](const Tet& t) {
    return tet_signed_volume(m.vertices[static_cast<std::size_t>(t[0])],
                             m.vertices[static_cast<std::size_t>(t[1])],
                             m.vertices[static_cast<std::size_t>(t[2])],
                             m.vertices[static_cast<std::size_t>(t[3])]) > 0.0;
  });
}

// Every edge of the boundary on exactly two boundary faces, each used once in each direction.
inline bool closed_two_manifold(const TetMesh& m) {
  std::vector<std::pair<std::int32_t, std::int32_t>> directed;
  for (const Face& f : tet_boundary(m).faces) {
    for (std::size_t k = 0; k < 3; ++k) directed.emplace_back(f[k], f[(k + 1) % 3]);
  }
  std::sort(directed.begin(), directed.end());
  for (std::size_t k = 0; k < directed.size(); ++k) {
    if (k > 0 && directed[k] == directed[k - 1]) return false;
    const std::pair<std::int32_t, std::int32_t> back{directed[k].second, directed[k].first};
    if (!std::binary_search(directed.begin(), directed.end(), back)) return false;
  }
  return !directed.empty();
}

}  // namespace softplan::tet_test
