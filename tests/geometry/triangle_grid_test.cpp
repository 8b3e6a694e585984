#include "softplan/geometry/triangle_grid.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace softplan {
namespace {

// Every triangle whose bounding box overlaps the query box must be visited (the grid may add
// more, never fewer), compared with brute force over random soups.
TEST(TriangleGrid, VisitsEveryOverlappingTriangle) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-5.0, 5.0);
  std::uniform_real_distribution<double> off(-0.4, 0.4);
  std::vector<Vec3> v;
  std::vector<Face> f;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 c{pos(rng), pos(rng), pos(rng)};
    const auto base = static_cast<std::int32_t>(v.size());
    for (int k = 0; k < 3; ++k) v.push_back(c + Vec3{off(rng), off(rng), off(rng)});
    f.push_back({base, base + 1, base + 2});
  }
  const TriangleGrid grid(v, f);
  ASSERT_FALSE(grid.empty());
  EXPECT_GT(grid.cell_count(), 1u);
  for (int q = 0; q < 100; ++q) {
    const Vec3 c{pos(rng), pos(rng), pos(rng)};
    const Vec3 lo = c - Vec3{0.3, 0.3, 0.3}, hi = c + Vec3{0.3, 0.3, 0.3};
    std::set<std::int32_t> visited;
    grid.for_each_candidate(lo, hi, [&](std::int32_t t) { visited.insert(t); });
    std::size_t overlapping = 0;
    for (std::size_t t = 0; t < f.size(); ++t) {
      Vec3 tlo = v[f[t][0]], thi = tlo;
      for (int k = 1; k < 3; ++k) {
        tlo = component_min(tlo, v[f[t][k]]);
        thi = component_max(thi, v[f[t][k]]);
      }
      const bool overlaps = tlo.x <= hi.x && thi.x >= lo.x && tlo.y <= hi.y && thi.y >= lo.y &&
                            tlo.z <= hi.z && thi.z >= lo.z;
      if (overlaps) {
        ++overlapping;
        EXPECT_TRUE(visited.count(static_cast<std::int32_t>(t))) << "missed triangle " << t;
      }
    }
    // Pruning works: far fewer candidates than triangles.
    EXPECT_LT(visited.size(), f.size() / 4);
    (void)overlapping;
  }
}

TEST(TriangleGrid, EmptyGridVisitsNothing) {
  const TriangleGrid grid;
  int calls = 0;
  grid.for_each_candidate({0, 0, 0}, {1, 1, 1}, [&](std::int32_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace softplan
