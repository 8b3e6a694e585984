#pragma once
// The work a scene implies, judged before anything is built (docs/reliability.md, "Bounded work").

#include <vector>

#include "plan/planner_registry.hpp"
#include "softplan/base/diagnostic.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::run {

// The most states one straight-line edge check may test (the bounds' diagonal over
// planner.motion_resolution); check_bounded_work refuses a scene that asks for more.
inline constexpr double kMaxStatesPerEdgeCheck = 1e7;
// The memory a roadmap of planner.max_milestones milestones takes: 300 B plus 110 B per
// neighbour (k_nearest, or PRM*'s own k) each, as measured with OMPL 1.5.
[[nodiscard]] double roadmap_bytes_estimate(const PlannerSettings& planner,
                                            const PlannerRegistry& planners = {});  // bytes
// The kinodynamic planners' snapshot store at planner.kinodynamic.max_propagations (bytes); a
// kinodynamic scene grows no roadmap, and is refused when this does not fit.
[[nodiscard]] double snapshot_store_bytes_estimate(const Scene& scene);
// The work a scene implies, refused up front when it cannot finish (docs/reliability.md,
// "Bounded work"): a roadmap of planner.max_milestones that would not fit in this machine's
// memory (roadmap_bytes_estimate), a motion resolution that makes one edge check test more
// than kMaxStatesPerEdgeCheck states. Errors located at the scene file.
// A store or roadmap is refused above 80% of the physical memory; a scene without a task
// (nothing is planned) gets no diagnostics.
[[nodiscard]] std::vector<Diagnostic> check_bounded_work(const Scene& scene,
                                                         const PlannerRegistry& planners = {});

}  // namespace softplan::run
