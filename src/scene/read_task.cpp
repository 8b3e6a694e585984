// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `task` section: start, goal,
// goal region and goal orientation.
#include <string>
#include <string_view>

#include "scene/goal_region.hpp"
#include "scene/scene_enums.hpp"
#include "scene/scene_reading.hpp"

namespace softplan::scene_detail {
namespace {

constexpr std::array<std::string_view, 6> kTaskKeys{"start",     "goal",        "goal_tolerance",
                                                    "goal_test", "goal_region", "goal_orientation"};

constexpr std::array<std::string_view, 4> kGoalRegionKeys{"type", "center", "half_extents",
                                                          "radius"};

constexpr std::array<std::string_view, 4> kGoalOrientationKeys{"body_axis", "direction",
                                                               "tolerance_deg", "symmetric"};

// task.goal_region: {type: box, center, half_extents} or {type: sphere, center, radius}.
bool read_goal_region(const MapReader& t, GoalRegion& region) {
  if (!t.has("goal_region")) return false;
  const MapReader any = t.child("goal_region", kGoalRegionKeys);
  if (!any.is_map() || !any.require("type")) return false;
  GoalRegionKind kind = GoalRegionKind::kNone;
  if (!any.read_enum("type", kind, kGoalRegionKinds)) return false;
  bool ok = any.require("center") && any.read_vec3("center", region.center);
  if (kind == GoalRegionKind::kBox) {
    if (any.has("radius"))
      any.error("radius",
                "does not apply to a box goal_region (its keys: type, center, half_extents)");
    ok = any.require("half_extents") && any.read_vec3("half_extents", region.half_extents) && ok;
    if (ok &&
        !(region.half_extents.x > 0 && region.half_extents.y > 0 && region.half_extents.z > 0)) {
      any.error("half_extents", "expected three numbers > 0, got " + vec_text(region.half_extents));
      ok = false;
    }
  } else {
    if (any.has("half_extents"))
      any.error("half_extents",
                "does not apply to a sphere goal_region (its keys: type, center, radius)");
    ok = any.require("radius") &&
         any.read_number("radius", region.radius, NumberRule::positive()) && ok;
  }
  if (ok) region.kind = kind;
  return ok;
}

// With a goal region the point test does not apply, and an explicit goal (the point the
// roadmap plans to) must lie inside the region.
void check_goal_in_region(const MapReader& t, const TaskSettings& task, bool goal_ok) {
  for (const std::string_view key : {"goal_tolerance", "goal_test"}) {
    if (t.has(key))
      t.sink().notice(t.location_of(key), t.key_path(key),
                      "has no effect with task.goal_region (the whole body must end inside "
                      "the region)");
  }
  if (t.has("goal") && goal_ok && distance_outside(task.goal_region, task.goal) > 0.0)
    t.error("goal", "task.goal " + vec_text(task.goal) +
                        " is outside task.goal_region: the planner would aim at a point the "
                        "goal test can never accept there; leave `goal` out to aim at the "
                        "region's centre");
}

// A required non-zero 3-vector, normalised.
bool read_unit_vec3(const MapReader& m, std::string_view key, Vec3& out) {
  Vec3 v;
  if (!m.require(key) || !m.read_vec3(key, v)) return false;
  const double length = norm(v);
  if (!(length > 1e-12)) {
    m.error(key, "expected a non-zero direction, got " + vec_text(v));
    return false;
  }
  out = v / length;
  return true;
}

// task.goal_orientation: {body_axis, direction, tolerance_deg, symmetric}.
void read_goal_orientation(const MapReader& t, GoalOrientation& orientation) {
  if (!t.has("goal_orientation")) return;
  const MapReader o = t.child("goal_orientation", kGoalOrientationKeys);
  if (!o.is_map()) return;
  bool ok = read_unit_vec3(o, "body_axis", orientation.body_axis);
  ok = read_unit_vec3(o, "direction", orientation.direction) && ok;
  o.read_number("tolerance_deg", orientation.tolerance_deg, NumberRule::open_closed(0.0, 180.0));
  o.read_bool("symmetric", orientation.symmetric);
  orientation.enabled = ok;
}

}  // namespace

void read_task(SceneReading& ctx, const MapReader& top) {
  if (!top.has("task")) return;
  const MapReader t = top.child("task", kTaskKeys);
  if (!t.is_map()) return;
  TaskSettings task;
  const bool start_ok = t.require("start") && t.read_vec3("start", task.start);
  const bool region_ok = read_goal_region(t, task.goal_region);
  bool goal_ok = false;
  if (t.has("goal") || !t.has("goal_region")) {
    goal_ok = t.require("goal") && t.read_vec3("goal", task.goal);
  } else if (region_ok) {
    task.goal = task.goal_region.center;
    goal_ok = true;
  }
  t.read_number("goal_tolerance", task.goal_tolerance, NumberRule::positive());
  t.read_enum("goal_test", task.goal_test, kGoalTests);
  read_goal_orientation(t, task.goal_orientation);
  if (region_ok) check_goal_in_region(t, task, goal_ok);
  ctx.task_start = start_ok ? t.location_of("start") : t.location();
  ctx.task_goal = goal_ok ? t.location_of("goal") : t.location();
  ctx.task_start_ok = start_ok;
  ctx.task_goal_ok = goal_ok;
  ctx.task_region_ok = region_ok;
  if (region_ok) ctx.task_region = t.location_of("goal_region");
  ctx.scene.task = task;
}

}  // namespace softplan::scene_detail
