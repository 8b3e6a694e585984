#pragma once
// Comparisons of roadmaps for the plan-layer tests: bitwise milestones, edge lists, whole graphs.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "plan/roadmap.hpp"

namespace softplan::test {

// Equal as bit patterns (== would call -0.0 and 0.0 equal).
inline bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c)
      if (std::bit_cast<std::uint64_t>(a[i][c]) != std::bit_cast<std::uint64_t>(b[i][c]))
        return false;
  return true;
}

inline bool same_edges(const std::vector<RoadmapEdge>& a, const std::vector<RoadmapEdge>& b) {
  return std::equal(
      a.begin(), a.end(), b.begin(), b.end(),
      [](const RoadmapEdge& l, const RoadmapEdge& r) { return l.a == r.a && l.b == r.b; });
}

inline void expect_same_graph(const RoadmapGraph& a, const RoadmapGraph& b) {
  EXPECT_EQ(a.milestones.size(), b.milestones.size());
  EXPECT_TRUE(same_bits(a.milestones, b.milestones));
  EXPECT_EQ(a.edges.size(), b.edges.size());
  EXPECT_TRUE(same_edges(a.edges, b.edges));
  EXPECT_EQ(a.unchecked.size(), b.unchecked.size());
  EXPECT_TRUE(same_edges(a.unchecked, b.unchecked));
}

}  // namespace softplan::test
