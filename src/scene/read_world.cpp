// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `world` section, its bounds
// and gravity.
#include <cmath>
#include <string>
#include <string_view>

#include "scene/scene_reading.hpp"

namespace softplan::scene_detail {
namespace {

constexpr std::array<std::string_view, 2> kWorldKeys{"bounds", "gravity"};

constexpr std::array<std::string_view, 2> kBoundsKeys{"min", "max"};

// World coordinates beyond this (m) are refused: the planner's state space and the simulator's
// grids work with squared distances and extents, which overflow long before 1e308.
constexpr double kMaxWorldCoordinate = 1e9;

bool within(const Vec3& v, double limit) {
  return std::abs(v.x) <= limit && std::abs(v.y) <= limit && std::abs(v.z) <= limit;
}

bool check_world_coordinates(const MapReader& bounds, std::string_view key, const Vec3& v) {
  if (within(v, kMaxWorldCoordinate)) return true;
  bounds.error(key, "expected every coordinate within [-1e9, 1e9] m, got " + vec_text(v));
  return false;
}

}  // namespace

void read_world(SceneReading& ctx, const MapReader& top) {
  const MapReader world = top.child("world", kWorldKeys);
  if (world.has("bounds")) {
    const MapReader bounds = world.child("bounds", kBoundsKeys);
    Aabb box = ctx.scene.world.bounds;
    const bool has_min = bounds.require("min") && bounds.read_vec3("min", box.min) &&
                         check_world_coordinates(bounds, "min", box.min);
    const bool has_max = bounds.require("max") && bounds.read_vec3("max", box.max) &&
                         check_world_coordinates(bounds, "max", box.max);
    if (has_min && has_max) {
      const Vec3 extent = box.max - box.min;
      if (is_finite(extent) && extent.x > 0 && extent.y > 0 && extent.z > 0) {
        ctx.scene.world.bounds = box;
      } else {
        bounds.error("max", "expected max > min in every coordinate, got min " + vec_text(box.min) +
                                " and max " + vec_text(box.max));
      }
    }
  }
  world.read_vec3("gravity", ctx.scene.world.gravity);
}

}  // namespace softplan::scene_detail
