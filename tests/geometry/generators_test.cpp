#include "geometry/generators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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

}  // namespace
}  // namespace softplan
