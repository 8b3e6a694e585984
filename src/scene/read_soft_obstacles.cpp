// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `soft_obstacles` list. Each
// item has every key of `body` (read by the body's own readers, read_body.cpp) and its name,
// placement, anchors and limits; names are unique among rigid and soft obstacles.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene_reading.hpp"
#include "scene/soft_obstacle_placement.hpp"
#include "softplan/geometry/mat3.hpp"

namespace softplan::scene_detail {
namespace {

// `velocity` is the body's: it is named here only to be refused with a reason.
constexpr std::array<std::string_view, 16> kSoftObstacleKeys{"name",
                                                             "position",
                                                             "rotation_deg",
                                                             "anchors",
                                                             "limits",
                                                             "mesh",
                                                             "mass",
                                                             "stiffness",
                                                             "damping",
                                                             "bending_stiffness",
                                                             "gas_amount",
                                                             "volume_method",
                                                             "pressure_distribution",
                                                             "friction",
                                                             "restitution",
                                                             "velocity"};

// Mesh keys written directly under the item get a pointed message instead of a suggestion.
constexpr std::array<std::string_view, 7> kSoftMeshMisplaced{"type", "level", "radius",    "radii",
                                                             "path", "size",  "resolution"};

constexpr std::array<std::string_view, 2> kAnchorKeys{"min", "max"};

constexpr std::array<std::string_view, 2> kLimitKeys{"max_spring_strain", "min_volume_ratio"};

// Every soft obstacle is simulated node by node beside the body: YAML aliases let a few bytes
// name a large one many times, so the list and the nodes of all its meshes are bounded (after
// expansion) before the simulators are asked to hold them.
constexpr std::size_t kMaxSoftObstacles = 1000;
// 2^20 nodes: a level-8 icosphere (655 362 nodes, the largest generated mesh) fits, and a
// hundred of the 10 242-node obstacles the benchmarks push through.
constexpr std::size_t kMaxSoftObstacleNodes = std::size_t{1} << 20;

std::string soft_path(std::size_t i) { return "soft_obstacles[" + std::to_string(i) + "]"; }

// `name`, unique among the rigid obstacles' names (read before) and the soft ones so far.
void read_name(SceneReading& ctx, const MapReader& o, std::size_t index, SoftObstacle& obstacle) {
  if (!o.require("name") || !o.read_string("name", obstacle.name)) return;
  if (const auto rigid = ctx.obstacle_names.find(obstacle.name);
      rigid != ctx.obstacle_names.end()) {
    o.error("name", "duplicate obstacle name `" + obstacle.name + "` (also obstacles[" +
                        std::to_string(rigid->second) +
                        "]): names are unique among rigid and "
                        "soft obstacles");
    return;
  }
  const auto [it, inserted] = ctx.soft_obstacle_names.emplace(obstacle.name, index);
  if (!inserted) {
    o.error("name",
            "duplicate obstacle name `" + obstacle.name + "` (also " + soft_path(it->second) + ")");
  }
}

// `anchors`: a list of closed boxes {min, max} in world coordinates, max >= min.
void read_anchors(const MapReader& o, std::vector<AnchorBox>& anchors) {
  if (!o.has("anchors")) return;
  const YAML::Node list = o.value("anchors");
  if (!list.IsSequence()) {
    o.error("anchors", "expected a list of boxes (`- {min: [x, y, z], max: [x, y, z]}`), got " +
                           describe_node(list));
    return;
  }
  for (std::size_t j = 0; j < list.size(); ++j) {
    const MapReader a(o.sink(), list[j], o.key_path("anchors") + "[" + std::to_string(j) + "]",
                      kAnchorKeys);
    if (!a.is_map()) continue;
    AnchorBox box;
    const bool min_ok = a.require("min") && a.read_vec3("min", box.min);
    const bool max_ok = a.require("max") && a.read_vec3("max", box.max);
    if (!min_ok || !max_ok) continue;
    if (!(box.max.x >= box.min.x && box.max.y >= box.min.y && box.max.z >= box.min.z)) {
      a.error("max", "max " + vec_text(box.max) + " must be >= min " + vec_text(box.min) +
                         " on every axis");
      continue;
    }
    anchors.push_back(box);
  }
}

// `limits`: the damage the obstacle may take; an absent limit cannot be broken. A sheet encloses
// no volume, so a volume ratio means nothing for it.
void read_limits(const MapReader& o, bool sheet, SoftObstacleLimits& limits) {
  const MapReader l = o.child("limits", kLimitKeys);
  double strain = 0.0;
  if (l.read_number("max_spring_strain", strain, NumberRule::positive())) {
    limits.max_spring_strain = strain;
  }
  double ratio = 0.0;
  if (l.read_number("min_volume_ratio", ratio, NumberRule::open(0.0, 1.0))) {
    limits.min_volume_ratio = ratio;
    if (sheet) {
      l.error("min_volume_ratio",
              "a sheet encloses no volume, so min_volume_ratio cannot apply to it (limit its "
              "max_spring_strain)");
    }
  }
}

// An anchor box that holds no rest node of the placed mesh pins nothing: a mistake in the file
// (a box in the wrong place, or one meant for another obstacle), never what a user wants.
void check_anchors_pin(const MapReader& o, const SoftObstacle& obstacle) {
  if (obstacle.anchors.empty()) return;
  const TriMesh placed = placed_rest_mesh(obstacle);
  const Aabb span = bounding_box(placed.vertices);
  const YAML::Node list = o.value("anchors");
  for (std::size_t j = 0; j < obstacle.anchors.size(); ++j) {
    const std::vector<std::uint8_t> pinned =
        anchored_nodes(placed.vertices, std::span(&obstacle.anchors[j], 1));
    if (std::find(pinned.begin(), pinned.end(), 1) != pinned.end()) continue;
    const AnchorBox& box = obstacle.anchors[j];
    o.sink().error(o.sink().at(list[j]), o.key_path("anchors") + "[" + std::to_string(j) + "]",
                   "the anchor box [" + vec_text(box.min) + ", " + vec_text(box.max) +
                       "] pins no node of soft obstacle `" + obstacle.name +
                       "` (its rest nodes span [" + vec_text(span.min) + ", " + vec_text(span.max) +
                       "])");
  }
}

// The nodes of every soft obstacle together stay under kMaxSoftObstacleNodes.
bool within_node_limit(SceneReading& ctx, const MapReader& o, const SoftObstacle& obstacle) {
  ctx.soft_obstacle_nodes += obstacle.body.mesh.vertices.size();
  if (ctx.soft_obstacle_nodes <= kMaxSoftObstacleNodes) return true;
  if (!ctx.soft_node_limit_reported) {
    ctx.soft_node_limit_reported = true;
    ctx.sink.error(o.location(), o.path(),
                   "the soft obstacles' meshes hold more than " +
                       std::to_string(kMaxSoftObstacleNodes) +
                       " nodes together (the limit of one scene; every item counts, also one "
                       "that repeats another through a YAML alias)");
  }
  return false;
}

// One item of the list, read into `obstacle`. The mesh is built only while the scene is under
// its node limit.
void read_soft_obstacle(SceneReading& ctx, const YAML::Node& node, std::size_t index,
                        SoftObstacle& obstacle) {
  const MapReader o(ctx.sink, node, soft_path(index), kSoftObstacleKeys, kSoftMeshMisplaced,
                    "belongs in the item's `mesh` map (`mesh: {type: icosphere, level: 3, "
                    "radius: 0.5}`)");
  obstacle.location = ctx.sink.at(node);
  if (!o.is_map()) return;
  read_name(ctx, o, index, obstacle);
  const std::size_t errors_before = ctx.sink.error_count();
  const bool mesh_ok = !ctx.soft_node_limit_reported &&
                       read_body_mesh(ctx, o, obstacle.body, BodyRole::kSoftObstacle);
  const bool position_ok = o.require("position") && o.read_vec3("position", obstacle.body.position);
  if (o.read_vec3("rotation_deg", obstacle.rotation_deg)) {
    obstacle.rotation = rotation_from_euler_deg(obstacle.rotation_deg);
  }
  read_anchors(o, obstacle.anchors);
  read_limits(o, obstacle.body.mesh_kind == BodyMeshKind::kSheet, obstacle.limits);
  read_body_material(o, obstacle.body);
  if (o.has("velocity")) {
    o.error("velocity", "a soft obstacle starts at rest: `velocity` is a key of `body` only");
  }
  if (mesh_ok && !within_node_limit(ctx, o, obstacle)) return;
  if (mesh_ok && position_ok && ctx.sink.error_count() == errors_before) {
    check_anchors_pin(o, obstacle);
  }
  ctx.soft_obstacle_position_where.push_back(o.location_of("position"));
}

}  // namespace

void read_soft_obstacles(SceneReading& ctx, const MapReader& top) {
  if (!top.has("soft_obstacles")) return;
  const YAML::Node list = top.value("soft_obstacles");
  if (!list.IsSequence()) {
    top.error("soft_obstacles", "expected a list of soft obstacles (`- name: curtain ...`), got " +
                                    describe_node(list));
    return;
  }
  const std::size_t count = list.size();
  if (count > kMaxSoftObstacles) {
    top.error("soft_obstacles", "the scene has " + std::to_string(count) +
                                    " soft obstacles, more than the limit of " +
                                    std::to_string(kMaxSoftObstacles));
    return;
  }
  for (std::size_t i = 0; i < count; ++i) {
    SoftObstacle obstacle;
    const std::size_t errors_before = ctx.sink.error_count();
    const std::size_t placed_before = ctx.soft_obstacle_position_where.size();
    read_soft_obstacle(ctx, list[i], i, obstacle);
    if (ctx.sink.error_count() == errors_before) {
      ctx.scene.soft_obstacles.push_back(std::move(obstacle));
      ctx.soft_obstacle_keys.push_back(soft_path(i));
    } else {
      ctx.soft_obstacle_position_where.resize(placed_before);
    }
  }
}

}  // namespace softplan::scene_detail
