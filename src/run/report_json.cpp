// report.json (docs/report.schema.json): one key per fact, nulls for non-finite numbers.

#include "softplan/run/report_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "run/build_facts.hpp"
#include "run/report_names.hpp"
#include "scene/scene_enums.hpp"
#include "sim/backend_parts.hpp"
#include "softplan/base/version.hpp"

namespace softplan::run {
namespace {

using nlohmann::json;

// What the run's program was built from and with; softplan's own version is softplan_version.
json build_json() {
  const BuildFacts facts = build_facts();
  return {{"revision", facts.revision},
          {"ompl", facts.ompl},
          {"bullet", facts.bullet},
          {"assimp", facts.assimp}};
}

json finite_or_null(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json vec3_json(const Vec3& v) {
  return json::array({finite_or_null(v.x), finite_or_null(v.y), finite_or_null(v.z)});
}

json instability_json(const std::optional<SimStatus>& status) {
  if (!status) return nullptr;
  return {{"step", status->step},
          {"node", status->node},
          {"quantity", status->quantity},
          {"value", finite_or_null(status->value)},
          {"message", status->message}};
}

json removed_edge_json(const RemovedEdge& e) {
  json j = {{"from_milestone", e.a},
            {"to_milestone", e.b},
            {"from", vec3_json(e.from)},
            {"to", vec3_json(e.to)},
            {"constraint", kBrokenConstraints.name(e.constraint)},
            {"value", finite_or_null(e.value)},
            {"limit", finite_or_null(e.limit)},
            {"where", vec3_json(e.where)},
            {"sim_time", finite_or_null(e.sim_time)},
            {"returned_to_milestone", e.returned_to},
            {"block_radius", finite_or_null(e.block_radius)},
            {"edge_removed", e.edge_removed},
            {"failures_here", e.failures_here},
            {"edges_blocked", e.edges_blocked}};
  // Only a failure that damaged a soft obstacle names it (a report holds no null but a few).
  if (!e.soft_obstacle.empty()) j["soft_obstacle"] = e.soft_obstacle;
  return j;
}

json soft_obstacles_json(const std::vector<SoftObstacleStats>& obstacles) {
  json out = json::array();
  for (const SoftObstacleStats& o : obstacles)
    out.push_back({{"name", o.name},
                   {"max_spring_strain", finite_or_null(o.max_spring_strain)},
                   {"min_volume_ratio", finite_or_null(o.min_volume_ratio)},
                   {"max_displacement", finite_or_null(o.max_displacement)},
                   {"energy_absorbed", finite_or_null(o.energy_absorbed)}});
  return out;
}

json planner_json(const PlanningReport& p) {
  const PlannerTrace& t = p.trace;
  return {{"sampler", kSamplerKinds.name(t.sampler)},
          {"sampler_calls", t.counters.sampler_calls},
          {"milestones_grown", t.counters.milestones_grown},
          {"motion_checks", t.counters.motion_checks},
          {"rrt_queries", t.counters.rrt_queries},
          {"growth_rounds", t.rounds},
          {"searches", t.searches},
          {"routes_found", t.routes_found},
          {"direct_connection", t.direct_connection},
          {"cache", kRoadmapCacheStates.name(t.cache)}};
}

// The outcome, replans, routes found and roadmap size it explains are the report's own keys
// (outcome, replans, planner_trace.routes_found, roadmap.milestones): not repeated here.
json failure_json(const FailureReport& f) {
  json by_constraint = json::object();
  for (const EnumName<BrokenConstraint>& c : kBrokenConstraints.entries())
    by_constraint[std::string(c.name)] = f.failures_for(c.value);
  return {{"budget", kBudgetSettings.name(f.budget)},  // "" when no budget ran out
          {"hint", f.hint},
          {"max_replans", f.max_replans},
          {"failures_by_constraint", std::move(by_constraint)},
          {"regions_blocked", f.regions_blocked},
          {"max_milestones", f.max_milestones},
          {"damaged_soft_obstacles", f.damaged_soft_obstacles}};
}

json control_json(const ControlStep& c, double step_duration) {
  return {{"force", vec3_json(c.control.force)},
          {"squeeze", finite_or_null(c.control.squeeze)},
          {"torque", vec3_json(c.control.torque)},
          {"steps", c.steps},
          {"duration", finite_or_null(c.steps * step_duration)}};
}

json kinodynamic_json(const KinodynamicTrace& k) {
  json controls = json::array();
  for (const ControlStep& c : k.controls) controls.push_back(control_json(c, k.step_duration));
  return {{"end", kKinodynamicEnds.name(k.end)},
          {"controls", std::move(controls)},
          {"step_duration", finite_or_null(k.step_duration)},
          {"sim_steps_per_step", k.sim_steps_per_step},
          {"plan_goal_distance", finite_or_null(k.plan_goal_distance)},
          {"propagations", k.propagations},
          {"invalid_propagations", k.invalid_propagations},
          {"restores", k.restores},
          {"planning_sim_steps", k.planning_sim_steps},
          {"tree_states", k.tree_states},
          {"peak_snapshots", k.peak_snapshots},
          {"snapshot_bytes", k.snapshot_bytes},
          {"replay_matched", k.replay_matched}};
}

// The goal beyond the point: the region and the orientation, when the task has them.
void add_goal_extras(const PlanningReport& p, json& j) {
  const GoalRegion& region = p.task.goal_region;
  if (region.kind != GoalRegionKind::kNone) {
    json r = {{"type", kGoalRegionKinds.name(region.kind)}, {"center", vec3_json(region.center)}};
    if (region.kind == GoalRegionKind::kBox) r["half_extents"] = vec3_json(region.half_extents);
    if (region.kind == GoalRegionKind::kSphere) r["radius"] = finite_or_null(region.radius);
    j["goal_region"] = std::move(r);  // the distance to it: distance_to_goal
  }
  const GoalOrientation& o = p.task.goal_orientation;
  if (o.enabled) {
    j["goal_orientation"] = {{"body_axis", vec3_json(o.body_axis)},
                             {"direction", vec3_json(o.direction)},
                             {"tolerance_deg", finite_or_null(o.tolerance_deg)},
                             {"symmetric", o.symmetric}};
    j["orientation_error_deg"] = finite_or_null(p.final_goal.orientation_error_deg);
  }
  j["goal_reached"] = p.final_goal.reached();
}

void add_planning(const PlanningReport& p, json& j) {
  j["planner"] = kPlannerKinds.name(p.planner);
  j["follower"] = kFollowerKinds.name(p.follower);
  j["return_mode"] = kReturnModes.name(p.return_mode);
  j["start"] = vec3_json(p.task.start);
  j["goal"] = vec3_json(p.task.goal);
  j["goal_tolerance"] = finite_or_null(p.task.goal_tolerance);
  j["goal_test"] = kGoalTests.name(p.task.goal_test);
  j["distance_to_goal"] = finite_or_null(p.distance_to_goal);
  j["limits"] = {{"max_spring_strain", finite_or_null(p.limits.max_spring_strain)},
                 {"min_volume_ratio", finite_or_null(p.limits.min_volume_ratio)}};
  json path = json::array();
  for (std::size_t i = 0; i < p.path.size(); ++i)
    path.push_back({{"milestone", p.path[i]}, {"position", vec3_json(p.path_positions[i])}});
  j["path"] = std::move(path);
  j["path_length"] = finite_or_null(p.path_length());
  if (p.planned_deformation_energy)
    j["planned_deformation_energy"] = finite_or_null(*p.planned_deformation_energy);
  j["visited_milestones"] = p.visited;
  json removed = json::array();
  for (const RemovedEdge& e : p.removed_edges) removed.push_back(removed_edge_json(e));
  j["removed_edges"] = std::move(removed);
  j["replans"] = p.replans;
  j["returns_restored"] = p.returns_restored;
  j["roadmap"] = {{"milestones", p.milestones},
                  {"edges", p.roadmap_edges},
                  {"plan_seconds", finite_or_null(p.plan_seconds)}};
  j["planner_trace"] = planner_json(p);  // its seconds: roadmap.plan_seconds
  add_goal_extras(p, j);
  if (p.moving) {
    j["moving_obstacles"] = {{"policy", kMovingObstaclePolicies.name(p.moving->policy)},
                             {"waits", p.moving->waits},
                             {"wait_seconds", finite_or_null(p.moving->wait_seconds)},
                             {"temporary_blocks", p.moving->temporary_blocks},
                             {"edges_restored", p.moving->edges_restored}};
  }
  if (p.kinodynamic) {
    j["kinodynamic"] = kinodynamic_json(*p.kinodynamic);
    json body_path = json::array();
    for (const Vec3& v : p.path_positions) body_path.push_back(vec3_json(v));
    j["kinodynamic"]["centroids"] = std::move(body_path);  // at the start and each control's end
  }
}

// The implicit integrator's Newton and linear-solver work; null for the explicit integrators and
// for a backend that steps its own way whatever simulation.integrator says.
json solver_json(const RunResult& r) {
  if (r.integrator != Integrator::kImplicitEuler || !backend_traits(r.backend).honours_integrator)
    return nullptr;
  const RunStats& s = r.stats;
  const double steps = s.steps > 0 ? static_cast<double>(s.steps) : 1.0;
  json j;
  j["newton_iterations_max"] = s.max_newton_iterations;
  j["newton_iterations_mean"] = finite_or_null(static_cast<double>(s.newton_iterations) / steps);
  j["linear_iterations_total"] = s.linear_iterations;
  j["linear_iterations_max"] = s.max_linear_iterations;
  j["max_residual"] = finite_or_null(s.max_solver_residual);
  return j;
}

// A volumetric body's worst element: its value and where (element, its centroid, the run clock).
json element_extreme_json(const RunStats::ElementExtreme& e) {
  return {{"value", finite_or_null(e.value)},
          {"where",
           {{"element", e.element},
            {"position", vec3_json(e.where)},
            {"time", finite_or_null(e.time)}}}};
}

// What kind of body ran; a volumetric body's element extremes beside it.
json body_json(const RunResult& r) {
  if (r.elements == 0)
    return {{"kind", kReportBodyKinds.name(ReportBodyKind::kPressure)}, {"elements", 0}};
  return {{"kind", kReportBodyKinds.name(ReportBodyKind::kVolumetric)},
          {"elements", r.elements},
          {"max_principal_strain", element_extreme_json(r.stats.max_principal_strain)},
          {"min_element_volume_ratio", element_extreme_json(r.stats.min_element_volume_ratio)}};
}

}  // namespace

std::string report_json(const RunResult& r) {
  json j;
  j["schema_version"] = kReportSchemaVersion;
  j["softplan_version"] = std::string(softplan_version());
  j["build"] = build_json();
  j["kind"] = kReportKinds.name(r.planning ? ReportKind::kPlanning : ReportKind::kFree);
  j["outcome"] = kRunOutcomes.name(r.outcome);
  j["success"] = r.success();
  j["exit_code"] = r.exit_status();
  j["message"] = r.message;
  j["status"] = kReportStatuses.name(r.instability ? ReportStatus::kUnstable : ReportStatus::kOk);
  j["scene"] = r.scene_path;
  j["scene_name"] = r.scene_name;
  j["backend"] = r.backend;
  j["integrator"] = kIntegrators.name(r.integrator);
  j["threads"] = r.threads;  // simulation.threads resolved (auto: 1 below 2 500 nodes)
  j["seed"] = r.seed;
  j["steps"] = r.stats.steps;
  j["dt"] = finite_or_null(r.dt);
  j["dt_auto"] = r.dt_auto;
  // The estimate behind dt: auto; null when dt was given (stable_dt is null for backward Euler,
  // which has no stability limit).
  j["stable_dt"] = r.dt_auto ? finite_or_null(r.stable_dt) : json(nullptr);
  j["omega_max"] = r.dt_auto ? finite_or_null(r.omega_max) : json(nullptr);
  j["nodes"] = r.nodes;
  j["body"] = body_json(r);
  j["simulated_seconds"] = finite_or_null(r.stats.sim_seconds);
  j["wall_seconds"] = finite_or_null(r.stats.wall_seconds);
  j["final_volume_ratio"] = finite_or_null(r.stats.final_volume_ratio);
  j["min_volume_ratio"] = finite_or_null(r.stats.min_volume_ratio);
  j["max_spring_strain"] = finite_or_null(r.stats.max_spring_strain);
  j["max_penetration"] = finite_or_null(r.stats.max_penetration);
  j["tunnelled_nodes"] = r.stats.tunnelled_nodes;
  j["substepped_steps"] = r.stats.substepped_steps;
  j["max_substeps"] = r.stats.max_substeps;
  j["retried_steps"] = r.stats.retried_steps;
  j["recoveries"] = r.stats.recoveries;
  j["final_dt"] = finite_or_null(r.stats.final_dt);
  j["solver"] = solver_json(r);
  j["warnings"] = r.warnings;
  j["final_kinetic_energy"] = finite_or_null(r.stats.final_kinetic_energy);
  j["final_centroid"] = vec3_json(r.stats.final_centroid);
  j["instability"] = instability_json(r.instability);
  j["soft_obstacles"] = soft_obstacles_json(r.stats.soft_obstacles);  // [] in a rigid world
  if (r.planning) {
    add_planning(*r.planning, j);
    if (r.elements > 0) {  // a pressure body has no elements to limit
      j["limits"]["max_principal_strain"] = finite_or_null(r.planning->limits.max_principal_strain);
      j["limits"]["min_element_volume_ratio"] =
          finite_or_null(r.planning->limits.min_element_volume_ratio);
    }
    if (r.failure) j["failure"] = failure_json(*r.failure);  // only a run that did not succeed
  }
  // Names come from files and may hold any bytes: invalid UTF-8 is replaced, never thrown.
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace softplan::run
