// The built-in planners. A point-robot planner is an entry here (its traits say how the roadmap
// connects, grows and searches; a search of its own is a PlannerSearch); a kinodynamic one is an
// entry here plus its maker in kinodynamic.cpp (kControlPlanners).

#include "plan/planner_registry.hpp"

#include "plan/roadmap.hpp"
#include "scene/enum_table.hpp"

namespace softplan {
namespace {

std::vector<MilestoneId> rrt_connect_search(Roadmap& roadmap, MilestoneId from, MilestoneId to,
                                            const PlanningStop& stop) {
  return roadmap.rrt_connect_path(from, to, stop);
}

constexpr PlannerTraits kRoadmapTraits{};
constexpr PlannerTraits kLazyTraits{.lazy_edges = true};
constexpr PlannerTraits kStarTraits{.connection = RoadmapConnection::kStar};
constexpr PlannerTraits kSingleQueryTraits{.multi_query = false,
                                           .connection = RoadmapConnection::kNone};
constexpr PlannerTraits kKinodynamicTraits{.kinodynamic = true,
                                           .multi_query = false,
                                           .needs_clearance = false,
                                           .connection = RoadmapConnection::kNone};

// Registration: one line per planner, in kPlannerKindNames' order (tests/plan/planner_registry
// checks both).
constexpr PlannerEntry kBuiltinPlanners[] = {
    {"prm", PlannerKind::kPrm, kRoadmapTraits, nullptr},
    {"lazy_prm", PlannerKind::kLazyPrm, kLazyTraits, nullptr},
    {"prm_star", PlannerKind::kPrmStar, kStarTraits, nullptr},
    {"rrt_connect", PlannerKind::kRrtConnect, kSingleQueryTraits, &rrt_connect_search},
    {"kinodynamic_rrt", PlannerKind::kKinodynamicRrt, kKinodynamicTraits, nullptr},
    {"sst", PlannerKind::kSst, kKinodynamicTraits, nullptr},
    {"kpiece", PlannerKind::kKpiece, kKinodynamicTraits, nullptr},
};

}  // namespace

std::span<const PlannerEntry> builtin_planners() { return kBuiltinPlanners; }

const PlannerEntry* PlannerRegistry::find(PlannerKind id) const {
  for (const PlannerEntry& e : entries_)
    if (e.id == id) return &e;
  return nullptr;
}

const PlannerEntry* PlannerRegistry::find(std::string_view name) const {
  for (const PlannerEntry& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

const PlannerEntry& PlannerRegistry::at(PlannerKind id) const {
  const PlannerEntry* e = find(id);
  if (e != nullptr) return *e;
  return entries_.empty() ? kBuiltinPlanners[0] : entries_.front();
}

std::vector<EnumName<PlannerKind>> PlannerRegistry::names() const {
  std::vector<EnumName<PlannerKind>> out;
  out.reserve(entries_.size());
  for (const PlannerEntry& e : entries_) out.push_back({e.name, e.id});
  return out;
}

const PlannerEntry& builtin_planner(PlannerKind id) { return PlannerRegistry{}.at(id); }

}  // namespace softplan
