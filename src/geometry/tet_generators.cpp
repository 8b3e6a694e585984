#include "geometry/tet_generators.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "geometry/tet_topology.hpp"

namespace softplan {

namespace {

// Appends `tet`, its last two corners swapped when that makes it positively oriented (a lattice
// walk's orientation depends on the parity of its axis order).
void append_positive(TetMesh& mesh, Tet tet) {
  const auto& v = mesh.vertices;
  if (tet_signed_volume(v[static_cast<std::size_t>(tet[0])], v[static_cast<std::size_t>(tet[1])],
                        v[static_cast<std::size_t>(tet[2])],
                        v[static_cast<std::size_t>(tet[3])]) < 0.0) {
    std::swap(tet[2], tet[3]);
  }
  mesh.tets.push_back(tet);
}

}  // namespace

std::array<int, 3> tet_box_cells(const Vec3& size, int resolution) {
  const double longest = std::max({size.x, size.y, size.z});
  auto along = [&](double side) {
    return std::max(1, static_cast<int>(std::lround(resolution * side / longest)));
  };
  return {along(size.x), along(size.y), along(size.z)};
}

TetMesh make_tet_box(const Vec3& size, int resolution) {
  // Plain ints, not a structured binding: clang 14 (clang-tidy) cannot capture one in a lambda.
  const std::array<int, 3> cells = tet_box_cells(size, resolution);
  const int nx = cells[0];
  const int ny = cells[1];
  const int nz = cells[2];
  TetMesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1) *
                        static_cast<std::size_t>(nz + 1));
  for (int k = 0; k <= nz; ++k) {
    for (int j = 0; j <= ny; ++j) {
      for (int i = 0; i <= nx; ++i) {
        mesh.vertices.push_back({size.x * (static_cast<double>(i) / nx - 0.5),
                                 size.y * (static_cast<double>(j) / ny - 0.5),
                                 size.z * (static_cast<double>(k) / nz - 0.5)});
      }
    }
  }
  auto index = [&](int i, int j, int k) {
    return static_cast<std::int32_t>((k * (ny + 1) + j) * (nx + 1) + i);
  };
  // Kuhn's six tets of the unit cell: walk from corner 000 to 111 one axis at a time, in each of
  // the six axis orders.
  constexpr std::array<std::array<int, 3>, 6> kOrders{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  mesh.tets.reserve(std::size_t{6} * static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
                    static_cast<std::size_t>(nz));
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        for (const auto& order : kOrders) {
          std::array<int, 3> at{i, j, k};
          Tet tet{};
          tet[0] = index(at[0], at[1], at[2]);
          for (std::size_t step = 0; step < 3; ++step) {
            ++at[static_cast<std::size_t>(order[step])];
            tet[step + 1] = index(at[0], at[1], at[2]);
          }
          append_positive(mesh, tet);
        }
      }
    }
  }
  return mesh;
}

namespace {

// The lattice of make_tet_box over [-1, 1]^3 with `cells` (even) cells a side, but each octant's
// cells cut along the diagonal from their corner nearest the centre to the farthest one (Kuhn's
// six tets, mirrored into the octant). Mirrored across the planes x, y, z = 0, the cuts of
// neighbouring cells still meet on their shared faces, and no tet has all four corners on the
// cube's surface (the nearest corner of a surface cell is inside), so none goes flat when the
// surface is bent onto the sphere.
TetMesh octant_lattice(int cells) {
  TetMesh mesh;
  const int n = cells + 1;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        mesh.vertices.push_back(
            {2.0 * i / cells - 1.0, 2.0 * j / cells - 1.0, 2.0 * k / cells - 1.0});
      }
    }
  }
  auto index = [&](const std::array<int, 3>& at) {
    return static_cast<std::int32_t>((at[2] * n + at[1]) * n + at[0]);
  };
  constexpr std::array<std::array<int, 3>, 6> kOrders{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  const int half = cells / 2;
  for (int k = 0; k < cells; ++k) {
    for (int j = 0; j < cells; ++j) {
      for (int i = 0; i < cells; ++i) {
        const std::array<int, 3> cell{i, j, k};
        std::array<int, 3> start{};
        std::array<int, 3> step{};
        for (std::size_t a = 0; a < 3; ++a) {
          const bool negative = cell[a] < half;  // walk away from the centre
          start[a] = cell[a] + (negative ? 1 : 0);
          step[a] = negative ? -1 : 1;
        }
        for (const auto& order : kOrders) {
          std::array<int, 3> at = start;
          Tet tet{};
          tet[0] = index(at);
          for (std::size_t s = 0; s < 3; ++s) {
            const auto axis = static_cast<std::size_t>(order[s]);
            at[axis] += step[axis];
            tet[s + 1] = index(at);
          }
          append_positive(mesh, tet);
        }
      }
    }
  }
  return mesh;
}

}  // namespace

// The ball is octant_lattice's cube [-1, 1]^3 (2(level + 1) cells a side, six tets per cell)
// mapped onto the ball of `radius`: each vertex p moves along its ray to
// radius · p · |p|∞ / |p|₂, so every shell |p|∞ = s of the cube becomes the sphere of radius
// radius · s and the cube's surface becomes the sphere itself (every boundary vertex lies on it
// exactly). The map is homogeneous (it commutes with scaling about the centre), its Jacobian's
// determinant is (|p|∞ / |p|₂)³ ≥ 3^(-3/2) and it stretches no direction by more than √3, so the
// tets keep their orientation and a bounded shape at every level (the counts, angles and volume
// errors per level are in the header). The volume is below 4/3 π r³ (the boundary is a polyhedron
// inscribed in the sphere) by an error falling as 1/cells²; tests/geometry/tet_generators_test.cpp
// holds these bounds.
TetMesh make_tet_ball(double radius, int level) {
  const int cells = 2 * (std::clamp(level, 0, 6) + 1);
  TetMesh mesh = octant_lattice(cells);
  for (Vec3& p : mesh.vertices) {
    const double box_norm = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    const double length = std::sqrt(dot(p, p));
    p = length > 0.0 ? p * (radius * box_norm / length) : p;
  }
  return mesh;
}

}  // namespace softplan
