#include "geometry/triangle_bvh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include "geometry/closest_point.hpp"

namespace softplan {
namespace {

struct Soup {
  std::vector<Vec3> v;
  std::vector<Face> f;
  void add(const Vec3& a, const Vec3& b, const Vec3& c) {
    const auto base = static_cast<std::int32_t>(v.size());
    v.insert(v.end(), {a, b, c});
    f.push_back({base, base + 1, base + 2});
  }
  [[nodiscard]] Aabb box(std::size_t t) const {
    const Vec3& a = v[static_cast<std::size_t>(f[t][0])];
    const Vec3& b = v[static_cast<std::size_t>(f[t][1])];
    const Vec3& c = v[static_cast<std::size_t>(f[t][2])];
    return {component_min(a, component_min(b, c)), component_max(a, component_max(b, c))};
  }
  [[nodiscard]] const Vec3& vert(std::size_t t, int k) const {
    return v[static_cast<std::size_t>(f[t][static_cast<std::size_t>(k)])];
  }
};

// Triangles of random sizes (extent up to 2 * max_size) with corners in [-5, 5]^3.
Soup random_soup(std::mt19937& rng, int count, double max_size) {
  std::uniform_real_distribution<double> pos(-5.0, 5.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> size(0.0, max_size);
  Soup s;
  for (int i = 0; i < count; ++i) {
    const Vec3 c{pos(rng), pos(rng), pos(rng)};
    const double r = size(rng);
    s.add(c + r * Vec3{unit(rng), unit(rng), unit(rng)},
          c + r * Vec3{unit(rng), unit(rng), unit(rng)},
          c + r * Vec3{unit(rng), unit(rng), unit(rng)});
  }
  return s;
}

Aabb inflated(const Aabb& b, double pad) {
  const Vec3 p{pad, pad, pad};
  return {b.min - p, b.max + p};
}

bool boxes_overlap(const Aabb& a, const Vec3& lo, const Vec3& hi) {
  return a.min.x <= hi.x && a.max.x >= lo.x && a.min.y <= hi.y && a.max.y >= lo.y &&
         a.min.z <= hi.z && a.max.z >= lo.z;
}

// Reference slab test, written independently of the tree's: per axis, the parameter interval
// where the segment is inside the slab.
bool segment_touches_box(const Vec3& p0, const Vec3& p1, const Aabb& b) {
  double t0 = 0.0;
  double t1 = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double d = p1[a] - p0[a];
    if (d == 0.0) {
      if (p0[a] < b.min[a] || p0[a] > b.max[a]) return false;
      continue;
    }
    const double u = (b.min[a] - p0[a]) / d;
    const double w = (b.max[a] - p0[a]) / d;
    t0 = std::max(t0, std::min(u, w));
    t1 = std::min(t1, std::max(u, w));
  }
  return t0 <= t1;
}

// Visits per triangle; fails the test on a triangle visited twice.
template <class Query>
std::set<std::int32_t> visited_once(Query&& query) {
  std::map<std::int32_t, int> calls;
  query([&](std::int32_t t) { ++calls[t]; });
  std::set<std::int32_t> out;
  for (const auto& [t, n] : calls) {
    EXPECT_EQ(n, 1) << "triangle " << t << " visited " << n << " times";
    out.insert(t);
  }
  return out;
}

// The stored bounds are conservative by at most a few 1/65535 of a leaf's extent, which is no
// more than the scene's: the slack a visited triangle may lie outside the query.
double slack_for(const Soup& s) {
  Vec3 lo = s.v.front();
  Vec3 hi = lo;
  for (const Vec3& p : s.v) {
    lo = component_min(lo, p);
    hi = component_max(hi, p);
  }
  const Vec3 e = hi - lo;
  return 3.0 / 65535.0 * std::max({e.x, e.y, e.z}) + 1e-6;
}

void expect_box_query_exact(const TriangleBvh& bvh, const Soup& s, const Vec3& lo, const Vec3& hi,
                            double slack, std::size_t* exact_total, std::size_t* visited_total) {
  const std::set<std::int32_t> visited =
      visited_once([&](auto&& visit) { bvh.for_each_candidate(lo, hi, visit); });
  std::size_t exact = 0;
  for (std::size_t t = 0; t < s.f.size(); ++t) {
    const auto ti = static_cast<std::int32_t>(t);
    if (boxes_overlap(s.box(t), lo, hi)) {
      ++exact;
      EXPECT_TRUE(visited.count(ti)) << "missed triangle " << t;
    } else if (visited.count(ti)) {
      EXPECT_TRUE(boxes_overlap(inflated(s.box(t), slack), lo, hi)) << "far triangle " << t;
    }
  }
  *exact_total += exact;
  *visited_total += visited.size();
}

TEST(TriangleBvh, BoxQueriesMatchBruteForce) {
  std::mt19937 rng(7);
  const Soup s = random_soup(rng, 3000, 0.5);
  const TriangleBvh bvh(s.v, s.f);
  ASSERT_EQ(bvh.triangle_count(), 3000u);
  // Leaves hold 2..4 triangles, so the tree has fewer nodes than triangles.
  EXPECT_LT(bvh.node_count(), 3000u);
  EXPECT_GE(bvh.node_count(), 2 * (3000 / 4) - 1);
  EXPECT_LE(bvh.depth(), 24);
  const double slack = slack_for(s);
  std::uniform_real_distribution<double> pos(-6.0, 6.0);
  std::uniform_real_distribution<double> half(0.0, 1.5);
  std::size_t exact_total = 0;
  std::size_t visited_total = 0;
  for (int q = 0; q < 300; ++q) {
    const Vec3 c{pos(rng), pos(rng), pos(rng)};
    // Every tenth query is a point (lo == hi), the closed-box degenerate case.
    const Vec3 h = q % 10 == 0 ? Vec3{} : Vec3{half(rng), half(rng), half(rng)};
    expect_box_query_exact(bvh, s, c - h, c + h, slack, &exact_total, &visited_total);
  }
  EXPECT_GT(exact_total, 1500u);  // the queries do hit triangles
  // Float and quantisation slack add almost nothing: a leaf-granular answer would add ~50%.
  EXPECT_LE(visited_total, exact_total + exact_total / 200);
}

TEST(TriangleBvh, ClosedBoxesIncludeTouchingTriangles) {
  Soup s;
  s.add({0, 0, 0}, {1, 0, 0}, {0, 1, 0});  // flat in z
  s.add({2, 2, 2}, {3, 2, 2}, {2, 3, 3});
  // Bounds that floats cannot represent: 0.1 rounds up and 0.7 down, so a box that merely
  // rounded to nearest would lose the contacts below.
  s.add({0.1, 5, 5}, {0.7, 5, 5}, {0.4, 5.5, 5});
  for (int i = 0; i < 10; ++i) {  // enough triangles for inner nodes
    const double x = 10.0 + i;
    s.add({x, 0, 0}, {x + 0.5, 0, 0}, {x, 0.5, 0.5});
  }
  const TriangleBvh bvh(s.v, s.f);
  ASSERT_GT(bvh.node_count(), 1u);
  auto hits = [&](const Vec3& lo, const Vec3& hi) {
    return visited_once([&](auto&& visit) { bvh.for_each_candidate(lo, hi, visit); });
  };
  // Faces touching exactly: query hi equals the triangle's lo, and a box in the z = 0 plane.
  EXPECT_EQ(hits({-1, -1, -1}, {0, 0, 0}), (std::set<std::int32_t>{0}));
  EXPECT_EQ(hits({3, 3, 3}, {4, 4, 4}), (std::set<std::int32_t>{1}));
  EXPECT_EQ(hits({0.2, 0.2, 0}, {0.3, 0.3, 0}), (std::set<std::int32_t>{0}));
  EXPECT_EQ(hits({1.5, 1.5, 1.5}, {1.6, 1.6, 1.6}), (std::set<std::int32_t>{}));
  EXPECT_EQ(hits({-1, 4, 4}, {0.1, 6, 6}), (std::set<std::int32_t>{2}));
  EXPECT_EQ(hits({0.7, 4, 4}, {1, 6, 6}), (std::set<std::int32_t>{2}));
  EXPECT_EQ(hits({0.2, 5.5, 4}, {0.3, 6, 6}), (std::set<std::int32_t>{2}));
  // Inverted boxes are empty, even inside a triangle's box (where lo <= max && hi >= min holds).
  EXPECT_EQ(hits({1, 1, 1}, {-1, -1, -1}), (std::set<std::int32_t>{}));
  EXPECT_EQ(hits({0.6, 0.6, 0}, {0.4, 0.7, 0}), (std::set<std::int32_t>{}));
  EXPECT_EQ(hits({0.4, 0.6, 0}, {0.6, 0.7, 0}), (std::set<std::int32_t>{0}));
}

void expect_segment_query(const TriangleBvh& bvh, const Soup& s, const Vec3& p0, const Vec3& p1,
                          double slack, std::size_t* intersected_total) {
  const std::set<std::int32_t> visited =
      visited_once([&](auto&& visit) { bvh.for_each_on_segment(p0, p1, visit); });
  for (std::size_t t = 0; t < s.f.size(); ++t) {
    const auto ti = static_cast<std::int32_t>(t);
    const bool meets =
        segment_triangle_intersection(p0, p1, s.vert(t, 0), s.vert(t, 1), s.vert(t, 2)).has_value();
    if (meets) {
      ++*intersected_total;
      EXPECT_TRUE(visited.count(ti)) << "missed intersected triangle " << t;
    }
    if (segment_touches_box(p0, p1, s.box(t))) {
      EXPECT_TRUE(visited.count(ti)) << "missed touched box " << t;
    } else if (visited.count(ti)) {
      EXPECT_TRUE(segment_touches_box(p0, p1, inflated(s.box(t), slack))) << "far triangle " << t;
    }
  }
}

TEST(TriangleBvh, SegmentQueriesFindEveryIntersectedTriangle) {
  std::mt19937 rng(5);
  const Soup s = random_soup(rng, 3000, 0.5);
  const TriangleBvh bvh(s.v, s.f);
  const double slack = slack_for(s);
  std::uniform_real_distribution<double> pos(-6.0, 6.0);
  std::uniform_int_distribution<int> pick(0, 2999);
  std::uniform_real_distribution<double> bary(0.0, 1.0);
  std::size_t intersected = 0;
  for (int q = 0; q < 400; ++q) {
    Vec3 p0{pos(rng), pos(rng), pos(rng)};
    Vec3 p1{pos(rng), pos(rng), pos(rng)};
    switch (q % 4) {
      case 0:  // general position
        break;
      case 1: {  // parallel to one axis: two direction components are exactly zero
        const int axis = (q / 4) % 3;
        const double end = p1[axis];
        p1 = p0;
        p1[axis] = end;
        break;
      }
      case 2:  // in an axis plane: one zero component
        p1[q % 3] = p0[q % 3];
        break;
      default: {  // zero length, on a triangle: only its box test can find it
        const auto t = static_cast<std::size_t>(pick(rng));
        const double u = bary(rng);
        const double w = bary(rng) * (1.0 - u);
        p0 = s.vert(t, 0) + u * (s.vert(t, 1) - s.vert(t, 0)) + w * (s.vert(t, 2) - s.vert(t, 0));
        p1 = p0;
        const std::set<std::int32_t> visited =
            visited_once([&](auto&& visit) { bvh.for_each_on_segment(p0, p1, visit); });
        EXPECT_TRUE(visited.count(static_cast<std::int32_t>(t))) << "point on triangle " << t;
        break;
      }
    }
    expect_segment_query(bvh, s, p0, p1, slack, &intersected);
  }
  EXPECT_GT(intersected, 60u);  // the segments do cross triangles
}

// Segments along each axis, exactly through a triangle or lying in its plane: the zero direction
// components must neither divide to NaN nor drop the triangle.
TEST(TriangleBvh, AxisParallelSegmentsThroughFlatTriangles) {
  Soup s;
  s.add({0, 0, 0}, {1, 0, 0}, {0, 1, 0});  // z = 0
  s.add({5, 0, 0}, {5, 1, 0}, {5, 0, 1});  // x = 5
  s.add({0, 5, 0}, {0, 5, 1}, {1, 5, 0});  // y = 5
  for (int i = 0; i < 20; ++i) {
    const double z = 10.0 + i;
    s.add({0, 0, z}, {1, 0, z}, {0, 1, z});  // a stack above the first
  }
  const TriangleBvh bvh(s.v, s.f);
  auto hits = [&](const Vec3& p0, const Vec3& p1) {
    return visited_once([&](auto&& visit) { bvh.for_each_on_segment(p0, p1, visit); });
  };
  // Along z, piercing triangle 0 only (stops below the stack).
  EXPECT_EQ(hits({0.2, 0.2, -1}, {0.2, 0.2, 1}), (std::set<std::int32_t>{0}));
  // Along z through the whole stack: all 21 triangles in z, none of the others.
  EXPECT_EQ(hits({0.2, 0.2, -1}, {0.2, 0.2, 40}).size(), 21u);
  // Along x, in the plane z = 0 of triangle 0, then through triangle 1.
  EXPECT_EQ(hits({-1, 0.1, 0}, {6, 0.1, 0}), (std::set<std::int32_t>{0, 1}));
  // Along y through triangle 2, reversed direction.
  EXPECT_EQ(hits({0.2, 7, 0.2}, {0.2, 4, 0.2}), (std::set<std::int32_t>{2}));
  // Missing everything, parallel to an axis, just beside the boxes.
  EXPECT_TRUE(hits({1.5, 0.5, -1}, {1.5, 0.5, 1}).empty());
  // Zero length: inside triangle 0's (flat) box, and nowhere.
  EXPECT_EQ(hits({0.5, 0.25, 0}, {0.5, 0.25, 0}), (std::set<std::int32_t>{0}));
  EXPECT_TRUE(hits({3, 3, 3}, {3, 3, 3}).empty());
  // A direction component so small its reciprocal overflows is treated as zero.
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(hits({0.2, 0.2, -1}, {0.2 + tiny, 0.2, 1}), (std::set<std::int32_t>{0}));
}

TEST(TriangleBvh, MixedSizesStayCompact) {
  Soup s;
  // Two huge triangles across the whole scene (the case that blew up the uniform grid) ...
  s.add({-1000, -1000, -100}, {1000, -1000, -100}, {0, 1000, 100});
  s.add({-1000, 1000, 100}, {1000, 1000, -100}, {0, -1000, 0});
  // ... and 20 000 small ones.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-50.0, 50.0);
  std::uniform_real_distribution<double> off(-0.05, 0.05);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 c{pos(rng), pos(rng), pos(rng)};
    s.add(c + Vec3{off(rng), off(rng), off(rng)}, c + Vec3{off(rng), off(rng), off(rng)},
          c + Vec3{off(rng), off(rng), off(rng)});
  }
  const TriangleBvh bvh(s.v, s.f);
  ASSERT_EQ(bvh.triangle_count(), s.f.size());
  EXPECT_LE(bvh.memory_bytes(), 40 * s.f.size());
  EXPECT_LE(bvh.depth(), 32);
  std::uniform_real_distribution<double> half(0.0, 0.5);
  std::size_t extra = 0;
  std::size_t exact_total = 0;
  for (int q = 0; q < 200; ++q) {
    const Vec3 c{pos(rng), pos(rng), pos(rng)};
    const Vec3 h{half(rng), half(rng), half(rng)};
    std::size_t exact = 0;
    std::size_t visited = 0;
    // The huge triangles' slack is 3/65535 of 2000 m: allow it.
    expect_box_query_exact(bvh, s, c - h, c + h, 0.1, &exact, &visited);
    EXPECT_LE(visited, exact + 2) << "query " << q;
    extra += visited - exact;
    exact_total += exact;
  }
  EXPECT_GE(exact_total, 400u);  // at least the two huge triangles per query
  EXPECT_LE(extra, 20u);
}

TEST(TriangleBvh, IdenticalTrianglesKeepDepthBounded) {
  Soup s;
  for (int i = 0; i < 10000; ++i) s.add({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  const TriangleBvh bvh(s.v, s.f);
  // Coincident centroids defeat the SAH: median splits give log2(10000 / 4) + 1 levels.
  EXPECT_LE(bvh.depth(), 14);
  EXPECT_LT(bvh.node_count(), 10000u);
  auto box_hits = [&](const Vec3& lo, const Vec3& hi) {
    return visited_once([&](auto&& visit) { bvh.for_each_candidate(lo, hi, visit); }).size();
  };
  auto seg_hits = [&](const Vec3& p0, const Vec3& p1) {
    return visited_once([&](auto&& visit) { bvh.for_each_on_segment(p0, p1, visit); }).size();
  };
  EXPECT_EQ(box_hits({0.2, 0.2, -0.1}, {0.3, 0.3, 0.1}), 10000u);
  EXPECT_EQ(box_hits({0.2, 0.2, 0.1}, {0.3, 0.3, 0.2}), 0u);
  EXPECT_EQ(seg_hits({0.2, 0.2, -1}, {0.2, 0.2, 1}), 10000u);
  EXPECT_EQ(seg_hits({2, 2, -1}, {2, 2, 1}), 0u);
}

// Positions and sizes growing geometrically over the float range (1e-30 m to 1e36 m): each binned
// SAH split peels off only the few largest triangles, and left alone the SAH builds 74 levels
// here. The forced median splits must keep the depth within the traversal stack.
TEST(TriangleBvh, SkewedSizesKeepDepthBounded) {
  Soup s;
  for (int i = 0; i < 7700; ++i) {
    const double x = 1e-30 * std::pow(1.02, i);
    const double r = 0.1 * x;
    s.add({x, 0, 0}, {x + r, 0, 0}, {x, r, r});
  }
  ASSERT_GT(s.f.size(), 7000u);
  const TriangleBvh bvh(s.v, s.f);
  EXPECT_LE(bvh.depth(), TriangleBvh::kMaxDepth);
  EXPECT_GT(bvh.depth(), 32);  // the forced medians did take over
  // Even peeling, no split leaves a lone triangle: leaves hold >= 2, so #nodes < #F.
  EXPECT_LT(bvh.node_count(), s.f.size());
  std::size_t exact = 0;
  std::size_t visited = 0;
  for (std::size_t t = 0; t < s.f.size(); t += 37) {
    // Query with each sampled triangle's own box; slack relative to the local scale.
    const Aabb b = s.box(t);
    expect_box_query_exact(bvh, s, b.min, b.max, 1e-3 * b.max.x, &exact, &visited);
    std::size_t on_segment = 0;
    const Vec3 mid = 0.5 * (b.min + b.max);
    bvh.for_each_on_segment(
        mid - Vec3{0, 0, b.max.z}, mid + Vec3{0, 0, b.max.z},
        [&](std::int32_t u) { on_segment += u == static_cast<std::int32_t>(t); });
    EXPECT_EQ(on_segment, 1u) << "triangle " << t;
  }
  EXPECT_GT(exact, 1000u);
  EXPECT_LE(visited, exact + exact / 100);
}

TEST(TriangleBvh, EmptyTreeVisitsNothing) {
  const TriangleBvh none;
  const TriangleBvh built(std::span<const Vec3>{}, std::span<const Face>{});
  for (const TriangleBvh* bvh : {&none, &built}) {
    EXPECT_TRUE(bvh->empty());
    EXPECT_EQ(bvh->triangle_count(), 0u);
    EXPECT_EQ(bvh->node_count(), 0u);
    EXPECT_EQ(bvh->depth(), 0);
    EXPECT_EQ(bvh->memory_bytes(), 0u);
    int calls = 0;
    bvh->for_each_candidate({-1e9, -1e9, -1e9}, {1e9, 1e9, 1e9}, [&](std::int32_t) { ++calls; });
    bvh->for_each_on_segment({-1, -1, -1}, {1, 1, 1}, [&](std::int32_t) { ++calls; });
    EXPECT_EQ(calls, 0);
  }
}

TEST(TriangleBvh, SingleTriangle) {
  Soup s;
  s.add({1, 1, 1}, {2, 1, 1}, {1, 2, 1.5});
  const TriangleBvh bvh(s.v, s.f);
  EXPECT_FALSE(bvh.empty());
  EXPECT_EQ(bvh.triangle_count(), 1u);
  EXPECT_EQ(bvh.node_count(), 1u);
  EXPECT_EQ(bvh.depth(), 1);
  EXPECT_GE(bvh.memory_bytes(), 32u + 4u + 12u);
  auto box_hits = [&](const Vec3& lo, const Vec3& hi) {
    return visited_once([&](auto&& visit) { bvh.for_each_candidate(lo, hi, visit); }).size();
  };
  auto seg_hits = [&](const Vec3& p0, const Vec3& p1) {
    return visited_once([&](auto&& visit) { bvh.for_each_on_segment(p0, p1, visit); }).size();
  };
  EXPECT_EQ(box_hits({0, 0, 0}, {1, 1, 1}), 1u);  // touches the corner
  EXPECT_EQ(box_hits({1.5, 1.5, 1.2}, {1.5, 1.5, 1.2}), 1u);
  EXPECT_EQ(box_hits({0, 0, 0}, {0.99, 3, 3}), 0u);
  EXPECT_EQ(box_hits({2.01, 0, 0}, {3, 3, 3}), 0u);
  EXPECT_EQ(seg_hits({1.2, 1.2, 0}, {1.2, 1.2, 3}), 1u);
  EXPECT_EQ(seg_hits({0, 0, 0}, {3, 3, 3}), 1u);
  EXPECT_EQ(seg_hits({0, 0, 0}, {0.9, 0.9, 0.9}), 0u);
  EXPECT_EQ(seg_hits({3, 0, 1.2}, {3, 3, 1.2}), 0u);

  // Alone in its leaf, a triangle's bounds are the node's float box: 0.1 and 0.3 round up to
  // floats, 0.7 rounds down, so only outward rounding keeps these contacts.
  Soup u;
  u.add({0.1, 0.3, 0.7}, {0.7, 0.3, 0.7}, {0.1, 0.7, 0.7});
  const TriangleBvh lone(u.v, u.f);
  int calls = 0;
  const auto count = [&](std::int32_t) { ++calls; };
  lone.for_each_candidate({-1, -1, -1}, {0.1, 0.3, 0.7}, count);     // touches its lo corner
  lone.for_each_candidate({0.7, 0.7, 0.7}, {1, 1, 1}, count);        // touches its hi corner
  lone.for_each_on_segment({0.1, -1, 0.7}, {0.1, 0.3, 0.7}, count);  // ends on its lo corner
  lone.for_each_on_segment({0.7, 0.7, 2}, {0.7, 0.7, 0.7}, count);   // ends on its hi corner
  EXPECT_EQ(calls, 4);
}

// A NaN vertex must not lose its triangle (nor crash the build): its box spans the float range.
TEST(TriangleBvh, NonFiniteVertexIsAlwaysACandidate) {
  std::mt19937 rng(9);
  Soup s = random_soup(rng, 100, 0.3);
  s.v[static_cast<std::size_t>(s.f[40][1])].y = std::numeric_limits<double>::quiet_NaN();
  s.v[static_cast<std::size_t>(s.f[41][2])].x = std::numeric_limits<double>::infinity();
  const TriangleBvh bvh(s.v, s.f);
  const std::set<std::int32_t> far = visited_once([&](auto&& visit) {
    bvh.for_each_candidate({-100, 1000, -100}, {100, 1001, 100}, visit);
  });
  // y NaN: everywhere in y (x and z as given). Its leaf spans the float range in y, so the
  // quantised boxes of its leaf-mates (at most 3) are that coarse too.
  EXPECT_TRUE(far.count(40));
  EXPECT_LE(far.size(), TriangleBvh::kMaxLeafSize);
  // x = +inf: the box reaches 3.4e38 m along x. A segment along y at x = 1e30 through its z range.
  const double z = 0.5 * (s.box(41).min.z + s.box(41).max.z);
  const std::set<std::int32_t> ahead = visited_once([&](auto&& visit) {
    bvh.for_each_on_segment({1e30, -100, z}, {1e30, 100, z}, visit);
  });
  EXPECT_TRUE(ahead.count(41));
  EXPECT_LE(ahead.size(), TriangleBvh::kMaxLeafSize);
  EXPECT_FALSE(ahead.count(40));  // finite in x, far from 1e30
}

TEST(TriangleBvh, DeterministicAndSafeToQueryConcurrently) {
  std::mt19937 rng(13);
  const Soup s = random_soup(rng, 5000, 0.4);
  const TriangleBvh a(s.v, s.f);
  const TriangleBvh b(s.v, s.f);
  EXPECT_EQ(a.node_count(), b.node_count());
  EXPECT_EQ(a.depth(), b.depth());
  EXPECT_EQ(a.memory_bytes(), b.memory_bytes());
  std::vector<Vec3> centers;
  centers.reserve(200);
  std::uniform_real_distribution<double> pos(-5.0, 5.0);
  for (int q = 0; q < 200; ++q) centers.push_back({pos(rng), pos(rng), pos(rng)});
  auto run = [&](const TriangleBvh& bvh, std::vector<std::int32_t>& out) {
    for (const Vec3& c : centers) {
      bvh.for_each_candidate(c - Vec3{0.4, 0.4, 0.4}, c + Vec3{0.4, 0.4, 0.4},
                             [&](std::int32_t t) { out.push_back(t); });
      bvh.for_each_on_segment(c, -c, [&](std::int32_t t) { out.push_back(-1 - t); });
    }
  };
  std::vector<std::int32_t> seq_a;
  std::vector<std::int32_t> seq_b;
  run(a, seq_a);
  run(b, seq_b);
  ASSERT_GT(seq_a.size(), 1000u);
  EXPECT_EQ(seq_a, seq_b);  // same tree: same visit order
  std::vector<std::int32_t> t1;
  std::vector<std::int32_t> t2;
  std::thread th1([&] { run(a, t1); });
  std::thread th2([&] { run(a, t2); });
  th1.join();
  th2.join();
  EXPECT_EQ(t1, seq_a);
  EXPECT_EQ(t2, seq_a);
}

}  // namespace
}  // namespace softplan
