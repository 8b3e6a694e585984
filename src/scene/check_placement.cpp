// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): start, goal and body against the
// world bounds, the obstacles, the planner's clearance and the goal region, once every section is
// read.
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "scene/goal_region.hpp"
#include "scene/obstacle_field.hpp"
#include "scene/rest_overlap.hpp"
#include "scene/scene_reading.hpp"
#include "scene/soft_obstacle_placement.hpp"

namespace softplan::scene_detail {
namespace {

std::string size_text(const std::array<double, 3>& d) {
  return format_number(d[0]) + " x " + format_number(d[1]) + " x " + format_number(d[2]);
}

// The goal test wants every node inside the region: a region the body at rest cannot fit in
// (turned by any multiple of 90° about the axes, or anywhere in a sphere) would burn the whole
// budget on a goal no run can reach.
void check_region_holds_body(SceneReading& ctx) {
  const GoalRegion& region = ctx.scene.task->goal_region;
  const std::vector<Vec3>& rest = ctx.scene.body.mesh.vertices;
  std::string problem;
  if (region.kind == GoalRegionKind::kBox) {
    const Aabb body = bounding_box(rest);
    std::array<double, 3> need{body.max.x - body.min.x, body.max.y - body.min.y,
                               body.max.z - body.min.z};
    std::array<double, 3> room{2.0 * region.half_extents.x, 2.0 * region.half_extents.y,
                               2.0 * region.half_extents.z};
    std::sort(need.begin(), need.end());
    std::sort(room.begin(), room.end());
    for (std::size_t k = 0; k < 3; ++k) {
      if (need[k] > room[k]) {
        problem = "the body at rest is " + size_text(need) + " m; a box of " + size_text(room) +
                  " m cannot hold it in any axis-aligned turn";
        break;
      }
    }
  } else if (region.kind == GoalRegionKind::kSphere) {
    const Vec3 centre = vertex_centroid(rest);
    double reach = 0.0;
    for (const Vec3& v : rest) reach = std::max(reach, norm(v - centre));
    if (reach > region.radius)
      problem = "the body at rest reaches " + format_number(reach) +
                " m from its centroid; a sphere of radius " + format_number(region.radius) +
                " m cannot hold it";
  }
  if (!problem.empty())
    ctx.sink.error(ctx.task_region, "task.goal_region",
                   problem + " (the goal test wants every node inside the region)");
}

void check_clear(SceneReading& ctx, const ObstacleField& field, const Vec3& p,
                 const SourceLocation& where, const std::string& key) {
  if (field.is_clear(p, 0.0)) return;
  std::string which = "an obstacle";
  if (const auto hit = field.nearest(p, 1e-6);
      hit && hit->obstacle >= 0 &&
      static_cast<std::size_t>(hit->obstacle) < ctx.scene.obstacles.size()) {
    which = "obstacle `" + ctx.scene.obstacles[static_cast<std::size_t>(hit->obstacle)].name + "`";
  }
  ctx.sink.error(where, key, vec_text(p) + " is inside " + which);
}

// The planner's point robot must be able to stand there: the run would refuse it otherwise
// (validate and run reject the same scenes, here, located).
void check_planner_clearance(SceneReading& ctx, const ObstacleField& field, const Vec3& p,
                             const SourceLocation& where, const std::string& key) {
  const double clearance = ctx.scene.planner.clearance;
  if (!field.is_clear(p, 0.0) || field.is_clear(p, clearance)) return;
  std::string which = "an obstacle";
  if (const auto hit = field.nearest(p, clearance);
      hit && hit->obstacle >= 0 &&
      static_cast<std::size_t>(hit->obstacle) < ctx.scene.obstacles.size()) {
    which = "obstacle `" + ctx.scene.obstacles[static_cast<std::size_t>(hit->obstacle)].name + "`";
  }
  ctx.sink.error(where, key,
                 vec_text(p) + " is within planner.clearance (" + format_number(clearance) +
                     " m) of " + which + ": the planner cannot start or end there");
}

// Each soft obstacle's placed rest mesh inside the bounds, like the body's, and clear of the
// body at its start (rest_overlap.hpp): a simulation that started with the two interpenetrating
// would push them apart in its first step, or tunnel. The body's check needs its mesh and a start
// inside the bounds (`body_placed`).
void check_soft_obstacles(SceneReading& ctx, const std::string& bounds_text, bool body_placed) {
  const Aabb& bounds = ctx.scene.world.bounds;
  TriMesh body;
  if (body_placed) {
    body = ctx.scene.body.mesh;
    translate_mesh(body, ctx.scene.body.position);
  }
  for (std::size_t i = 0; i < ctx.scene.soft_obstacles.size(); ++i) {
    const SoftObstacle& obstacle = ctx.scene.soft_obstacles[i];
    const SourceLocation& where = ctx.soft_obstacle_position_where[i];
    const std::string key = ctx.soft_obstacle_keys[i] + ".position";
    const TriMesh placed = placed_rest_mesh(obstacle);
    const Aabb span = bounding_box(placed.vertices);
    if (!contains(bounds, span.min) || !contains(bounds, span.max)) {
      ctx.sink.error(where, key,
                     "soft obstacle `" + obstacle.name + "` at " +
                         vec_text(obstacle.body.position) + " spans [" + vec_text(span.min) + ", " +
                         vec_text(span.max) + "], which does not fit inside " + bounds_text);
    }
    if (!body_placed) continue;
    const std::string name = "soft obstacle `" + obstacle.name + "`";
    if (const auto why = rest_mesh_overlap(body, "the body", placed, name,
                                           ctx.scene.simulation.contact_margin)) {
      ctx.sink.error(where, key,
                     name + " overlaps the body at its start (" + ctx.body_position_key + " " +
                         vec_text(ctx.scene.body.position) + "): " + *why +
                         " (simulation.contact_margin " +
                         format_number(ctx.scene.simulation.contact_margin) + " m)");
    }
  }
}

}  // namespace

// Start, goal and body against the world bounds and the obstacles.
void check_placement(SceneReading& ctx) {
  const Aabb& bounds = ctx.scene.world.bounds;
  const std::string bounds_text =
      "world.bounds [" + vec_text(bounds.min) + ", " + vec_text(bounds.max) + "]";
  bool start_inside = true;
  if (ctx.scene.task) {
    if (ctx.task_start_ok && !contains(bounds, ctx.scene.task->start)) {
      ctx.sink.error(ctx.task_start, "task.start",
                     "start " + vec_text(ctx.scene.task->start) + " is outside " + bounds_text);
      start_inside = false;
    }
    if (ctx.task_goal_ok && !contains(bounds, ctx.scene.task->goal)) {
      ctx.sink.error(ctx.task_goal, "task.goal",
                     "goal " + vec_text(ctx.scene.task->goal) + " is outside " + bounds_text);
    }
    // With a broken obstacle the field would be incomplete: those errors come first.
    if (!ctx.obstacle_errors && !ctx.scene.obstacles.empty()) {
      const ObstacleField field(ctx.scene.obstacles);
      if (ctx.task_start_ok) {
        check_clear(ctx, field, ctx.scene.task->start, ctx.task_start, "task.start");
        check_planner_clearance(ctx, field, ctx.scene.task->start, ctx.task_start, "task.start");
      }
      if (ctx.task_goal_ok) {
        check_clear(ctx, field, ctx.scene.task->goal, ctx.task_goal, "task.goal");
        check_planner_clearance(ctx, field, ctx.scene.task->goal, ctx.task_goal, "task.goal");
      }
    }
  }
  if (ctx.scene.task && ctx.task_region_ok && ctx.body_mesh_ok) check_region_holds_body(ctx);
  // A start outside the bounds is reported once, not again as a body that does not fit.
  const bool position_ok = ctx.scene.task ? ctx.task_start_ok && start_inside : true;
  // A task.goal inside a soft obstacle is allowed (the field above holds the rigid obstacles
  // only): the planner may cross a soft obstacle at a cost, and end in one.
  check_soft_obstacles(ctx, bounds_text, ctx.body_mesh_ok && position_ok);
  if (ctx.body_mesh_ok && position_ok) {
    const Aabb body = bounding_box(ctx.scene.body.mesh.vertices);
    const Vec3 lo = body.min + ctx.scene.body.position;
    const Vec3 hi = body.max + ctx.scene.body.position;
    if (!contains(bounds, lo) || !contains(bounds, hi)) {
      ctx.sink.error(ctx.body_position_where, ctx.body_position_key,
                     "the body at " + vec_text(ctx.scene.body.position) + " spans [" +
                         vec_text(lo) + ", " + vec_text(hi) + "], which does not fit inside " +
                         bounds_text);
    }
  }
}

}  // namespace softplan::scene_detail
