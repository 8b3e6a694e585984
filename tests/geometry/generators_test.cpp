#include "geometry/generators.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <utility>

#include "geometry/measures.hpp"
#include "geometry/topology.hpp"

namespace softplan {
namespace {

TEST(Icosphere, VertexCountsMatchTheLevels) {
  const std::size_t expected[] = {12, 42, 162, 642, 2562, 10242, 40962, 163842};
  for (int level = 0; level <= 7; ++level) {
    EXPECT_EQ(icosphere_vertex_count(level), expected[level]);
    if (level <= 6) {  // level 7 is checked by count only, to keep the test fast
      const TriMesh m = make_icosphere(level, 1.0);
      EXPECT_EQ(m.vertices.size(), expected[level]) << "level " << level;
      EXPECT_EQ(m.faces.size(), 2 * (expected[level] - 2));
    }
  }
  EXPECT_EQ(make_icosphere(7, 1.0).vertices.size(), 163842u);
}

TEST(Icosphere, AllVerticesOnTheSphere) {
  const TriMesh m = make_icosphere(4, 2.5);
  for (const Vec3& v : m.vertices) EXPECT_NEAR(norm(v), 2.5, 1e-12);
}

// The inscribed polyhedron's volume and area errors are O(h²): each level halves h, so each
// error shrinks by about 4×.
TEST(Icosphere, VolumeAndAreaConvergeAtSecondOrder) {
  const double r = 0.7;
  const double v_exact = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double a_exact = 4.0 * std::numbers::pi * r * r;
  double prev_v = 0.0, prev_a = 0.0;
  for (int level = 2; level <= 6; ++level) {
    const TriMesh m = make_icosphere(level, r);
    const double ev = (v_exact - signed_volume(m)) / v_exact;
    const double ea = (a_exact - surface_area(m)) / a_exact;
    EXPECT_GT(ev, 0.0);  // inscribed: always below
    EXPECT_GT(ea, 0.0);
    if (level > 2) {
      EXPECT_NEAR(prev_v / ev, 4.0, 0.25) << "level " << level;
      EXPECT_NEAR(prev_a / ea, 4.0, 0.25) << "level " << level;
    }
    prev_v = ev;
    prev_a = ea;
  }
  EXPECT_LT(prev_v, 1e-3);  // level 6 within 0.1%
}

TEST(Ellipsoid, VolumeApproachesTheAnalyticValue) {
  const Vec3 radii{1.0, 0.5, 0.25};
  const TriMesh m = make_ellipsoid(6, radii);
  const double exact = 4.0 / 3.0 * std::numbers::pi * radii.x * radii.y * radii.z;
  EXPECT_NEAR(signed_volume(m) / exact, 1.0, 1e-3);
  // The original report's bounding ellipsoid is exact for an axis-aligned ellipsoid (up to the
  // mesh's vertices touching the extremes, which the icosphere's do).
  EXPECT_NEAR(bounding_ellipsoid_volume(m.vertices) / exact, 1.0, 1e-12);
}

TEST(Box, IsClosedOutwardAndHasTheRightVolume) {
  const TriMesh m = make_box({0.5, 1.0, 1.5});
  EXPECT_NEAR(signed_volume(m), 6.0, 1e-12);
  EXPECT_NEAR(surface_area(m), 2 * (1 * 2 + 2 * 3 + 1 * 3), 1e-12);
  const MeshTopology t = build_topology(m);
  EXPECT_EQ(t.edges.size(), 18u);
}

// A sheet of N×N quads: (N+1)² vertices, 2N² triangles, area w·h, every triangle wound CCW seen
// from +z (normal +z), in the plane z = 0, centred at the origin.
TEST(Sheet, CountsAreaWindingAndPlacement) {
  for (const int n : {1, 2, 8, 37}) {
    const double w = 1.5;
    const double h = 0.4;
    const TriMesh m = make_sheet(w, h, n);
    const auto row = static_cast<std::size_t>(n + 1);
    EXPECT_EQ(m.vertices.size(), row * row) << n;
    EXPECT_EQ(m.faces.size(), 2u * static_cast<std::size_t>(n * n)) << n;
    EXPECT_NEAR(surface_area(m), w * h, 1e-12) << n;
    for (const Face& f : m.faces) {
      const Vec3 normal = triangle_normal(m.vertices[static_cast<std::size_t>(f[0])],
                                          m.vertices[static_cast<std::size_t>(f[1])],
                                          m.vertices[static_cast<std::size_t>(f[2])]);
      EXPECT_NEAR(normal.z, 1.0, 1e-12);
    }
    const Aabb box = bounding_box(m.vertices);
    EXPECT_DOUBLE_EQ(box.min.x, -w / 2);
    EXPECT_DOUBLE_EQ(box.max.x, w / 2);
    EXPECT_DOUBLE_EQ(box.min.y, -h / 2);
    EXPECT_DOUBLE_EQ(box.max.y, h / 2);
    EXPECT_EQ(box.min.z, 0.0);
    EXPECT_EQ(box.max.z, 0.0);
    EXPECT_NEAR(norm(vertex_centroid(m.vertices)), 0.0, 1e-15);
    // Row by row from (−w/2, −h/2): vertex i + j·(N+1) is at column i, row j.
    EXPECT_DOUBLE_EQ(m.vertices[1].x, -w / 2 + w / n);
    EXPECT_DOUBLE_EQ(m.vertices[row].y, -h / 2 + h / n);
  }
}

// The sheet is open: the 4N edges of its rim have one face each, every other edge two; it has no
// volume (a soft obstacle sheet holds no gas).
TEST(Sheet, IsOpenAlongItsRimOnly) {
  const int n = 5;
  const TriMesh m = make_sheet(2.0, 1.0, n);
  std::map<std::pair<std::int32_t, std::int32_t>, int> faces_of_edge;
  for (const Face& f : m.faces) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = f[static_cast<std::size_t>(k)];
      const std::int32_t b = f[static_cast<std::size_t>((k + 1) % 3)];
      ++faces_of_edge[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::size_t rim = 0;
  for (const auto& [edge, count] : faces_of_edge) {
    EXPECT_TRUE(count == 1 || count == 2);
    if (count == 1) {
      ++rim;
      // Both ends on the rectangle's boundary.
      for (const std::int32_t v : {edge.first, edge.second}) {
        const Vec3& p = m.vertices[static_cast<std::size_t>(v)];
        EXPECT_TRUE(std::abs(std::abs(p.x) - 1.0) < 1e-12 || std::abs(std::abs(p.y) - 0.5) < 1e-12);
      }
    }
  }
  EXPECT_EQ(rim, 4u * n);
  // Euler: V − E + F = 1 for a disc.
  const MeshTopology t = build_topology(m);
  EXPECT_EQ(t.edges.size(), faces_of_edge.size());
  EXPECT_EQ(static_cast<long>(m.vertices.size()) - static_cast<long>(t.edges.size()) +
                static_cast<long>(m.faces.size()),
            1);
  EXPECT_EQ(signed_volume(m), 0.0);
}

}  // namespace
}  // namespace softplan
