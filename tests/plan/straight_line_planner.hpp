#pragma once
// A planner registered from the test tree only: it tries the straight segment between the two
// milestones and nothing else (no roadmap growth, no sampling). Proves that a planner is one
// file plus one registration line, without touching src/.

#include <vector>

#include "plan/planner_registry.hpp"
#include "plan/roadmap.hpp"

namespace softplan::test {

inline std::vector<MilestoneId> straight_line_search(Roadmap& roadmap, MilestoneId from,
                                                     MilestoneId to, const PlanningStop& /*stop*/) {
  if (roadmap.connect(from, to)) return {from, to};
  return {};
}

// An id past the built-in enumerators.
inline constexpr auto kStraightLine = static_cast<PlannerKind>(100);

inline constexpr PlannerEntry kStraightLineEntry{
    "straight_line", kStraightLine,
    PlannerTraits{.multi_query = false, .connection = RoadmapConnection::kNone},
    &straight_line_search};

}  // namespace softplan::test
