#pragma once
// The planners as parts: one constant table of entries (name, id, capabilities, how the roadmap
// searches), looked up by the run layer, the CLI, the report and Python instead of tests on the
// planner's kind. A PlannerRegistry is a view of such a table: the built-in one by default, or a
// caller's own (the built-in entries plus its planners), passed to the loader (its name table,
// names()) and to the run (run::RunContext::create) — so a planner is one file plus one entry,
// and a test can register one without touching src/.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "scene/enum_table.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

class Roadmap;
struct PlanningStop;
using MilestoneId = std::int32_t;

// How a new roadmap milestone is connected (Roadmap::grow, Roadmap::attach).
enum class RoadmapConnection {
  kKNearest,  // to its planner.k_nearest nearest milestones (OMPL PRM)
  kStar,      // to k = e(1 + 1/3) ln n of them (OMPL PRM*): planner.k_nearest has no effect
  kNone,      // not at all: the planner's own search (PlannerEntry::search) inserts its paths
};

// What a planner is, for everything that must treat planners differently.
struct PlannerTraits {
  // Plans with the simulator in the loop (plan_kinodynamic): no roadmap, no point robot.
  bool kinodynamic = false;
  // Keeps one roadmap that answers many queries and grows (Roadmap::grow samples milestones);
  // only such a roadmap is worth caching across runs (roadmap_cache.hpp).
  bool multi_query = true;
  // The point robot keeps planner.clearance from the obstacles (the roadmap's validity).
  bool needs_clearance = true;
  RoadmapConnection connection = RoadmapConnection::kKNearest;
  // Edges go in unchecked and are validated when a shortest path uses them (lazy PRM).
  bool lazy_edges = false;
};

// A query the roadmap's graph cannot answer: the planner's own search between two milestones of
// `roadmap`, its path (from … to, milestone ids) inserted into the graph; empty when it finds
// none. Null: the graph alone answers (find_path grows it and searches again).
using PlannerSearch = std::vector<MilestoneId> (*)(Roadmap& roadmap, MilestoneId from,
                                                   MilestoneId to, const PlanningStop& stop);

struct PlannerEntry {
  std::string_view name;  // planner.type, as the scene file spells it
  PlannerKind id;         // what Scene stores (a built-in enumerator, or a caller's own value)
  PlannerTraits traits;
  PlannerSearch search = nullptr;
};

// The built-in planners (src/plan/planner_registry.cpp), in kPlannerKindNames' order.
[[nodiscard]] std::span<const PlannerEntry> builtin_planners();

class PlannerRegistry {
 public:
  PlannerRegistry() : entries_(builtin_planners()) {}
  explicit PlannerRegistry(std::span<const PlannerEntry> entries) : entries_(entries) {}

  [[nodiscard]] std::span<const PlannerEntry> entries() const { return entries_; }
  [[nodiscard]] const PlannerEntry* find(PlannerKind id) const;
  [[nodiscard]] const PlannerEntry* find(std::string_view name) const;
  // The entry of `id`; the first entry (prm) for an id the table does not hold.
  [[nodiscard]] const PlannerEntry& at(PlannerKind id) const;
  // name <-> id of every entry, for the scene loader (LoadOptions::planners) and option parsing.
  [[nodiscard]] std::vector<EnumName<PlannerKind>> names() const;

 private:
  std::span<const PlannerEntry> entries_;
};

// The built-in entry of `id` (PlannerRegistry{}.at(id)).
[[nodiscard]] const PlannerEntry& builtin_planner(PlannerKind id);

}  // namespace softplan
