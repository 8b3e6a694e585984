// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `obstacles` list: each
// obstacle by its type, the scene's triangle limit, unique names, and mesh obstacles built once per
// file and transform.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "geometry/mesh_import.hpp"
#include "geometry/mesh_repair.hpp"
#include "scene/scene_enums.hpp"
#include "scene/scene_reading.hpp"
#include "softplan/geometry/mat3.hpp"

namespace softplan::scene_detail {
namespace {

const std::vector<std::string_view> kObstacleTypes = kObstacleKinds.names();

constexpr std::array<std::string_view, 6> kPlaneKeys{"type",   "name",   "friction",
                                                     "normal", "offset", "point"};

constexpr std::array<std::string_view, 7> kBoxKeys{
    "type", "name", "friction", "center", "half_extents", "rotation_deg", "motion"};

constexpr std::array<std::string_view, 6> kSphereKeys{"type",   "name",   "friction",
                                                      "center", "radius", "motion"};

constexpr std::array<std::string_view, 9> kMeshObstacleKeys{
    "type", "name", "friction", "path", "translation", "rotation_deg", "scale", "sides", "motion"};

// Every key of every obstacle type: one of another type is "misplaced", not unknown.
constexpr std::array<std::string_view, 15> kAllObstacleKeys{
    "type",         "name",   "friction",    "normal", "offset", "point", "center", "half_extents",
    "rotation_deg", "radius", "translation", "path",   "scale",  "sides", "motion"};

// Bounds of the expanded scene (docs/scene-format.md, "input bounds"). YAML aliases let
// a few bytes name one obstacle many times, so these count obstacles after expansion.
constexpr std::size_t kMaxObstacles = 1'000'000;

// The exact bits of a double, for a cache key: equal keys mean equal inputs.
std::string bits_of(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return std::to_string(b);
}

std::string bits_of(const Vec3& v) {
  return bits_of(v.x) + "," + bits_of(v.y) + "," + bits_of(v.z);
}

// The triangles of every obstacle, each instance counted (a mesh named by 10 000 aliases counts
// 10 000 times), before any obstacle is built: a scene over the limit is refused up front, at
// the obstacle that crosses it, and no mesh is then transformed or repaired. Each mesh file is
// imported here once (the cache), and importing stops at the limit.
void count_triangles(SceneReading& ctx, const YAML::Node& list) {
  std::size_t total = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node node = list[i];
    if (!node.IsMap()) continue;
    const YAML::Node type = node["type"];
    if (!type.IsDefined() || !type.IsScalar()) continue;
    const std::string path = "obstacles[" + std::to_string(i) + "]";
    if (type.Scalar() == "box") {
      total += 12;
    } else if (type.Scalar() == "mesh") {
      const YAML::Node file = node["path"];
      if (!file.IsDefined() || !file.IsScalar() || file.Scalar().empty()) continue;
      const ImportedMesh& mesh =
          import_cached(ctx, resolve_path(ctx.sink.file(), file.Scalar()), path + ".path");
      if (mesh.result.ok()) total += mesh.result->faces.size();
    }
    if (total > kMaxMeshTriangles) {
      ctx.triangle_limit_reported = true;
      ctx.skip_mesh_builds = true;
      ctx.sink.error(ctx.sink.at(node), path,
                     "the scene's meshes hold more than " + std::to_string(kMaxMeshTriangles) +
                         " triangles together (the limit of one scene): obstacles[0] to " + path +
                         " already hold " + std::to_string(total) +
                         " (every obstacle counts, also one that repeats a mesh through a YAML "
                         "alias)");
      return;
    }
  }
}

// Linear in the number of obstacles (a hash map, not a search of the names so far).
void check_unique_name(SceneReading& ctx, const YAML::Node& node, const std::string& path,
                       const std::string& name, std::size_t index) {
  const auto [it, inserted] = ctx.obstacle_names.emplace(name, index);
  if (!inserted) {
    const YAML::Node name_node = node.IsMap() ? node["name"] : YAML::Node();
    ctx.sink.error(ctx.sink.at(name_node.IsDefined() ? name_node : node), path + ".name",
                   "duplicate obstacle name `" + name + "` (also obstacles[" +
                       std::to_string(it->second) + "])");
  }
}

void read_plane(const MapReader& o, Obstacle& obstacle) {
  Vec3 normal;
  if (o.require("normal") && o.read_vec3("normal", normal)) {
    // Unit length is the contract of Obstacle::normal; a zero vector has no direction. Scaled
    // by its largest component first: the norm of [1e308, 1e308, 0] overflows, that of
    // [1e-200, 0, 0] underflows.
    const double largest = std::max({std::abs(normal.x), std::abs(normal.y), std::abs(normal.z)});
    const Vec3 unit = largest > 0.0 ? normalized(normal / largest) : Vec3{};
    if (!(largest > 0.0) || !is_finite(unit) || !(std::abs(norm(unit) - 1.0) < 1e-12)) {
      o.error("normal", "expected a non-zero vector, got " + vec_text(normal));
      return;
    }
    obstacle.normal = unit;
  }
  if (o.has("offset") && o.has("point")) {
    o.error("point", "give either `offset` or `point` for a plane, not both");
    return;
  }
  o.read_number("offset", obstacle.offset, NumberRule::any());
  Vec3 point;
  if (o.read_vec3("point", point)) {
    obstacle.offset = dot(obstacle.normal, point);
    if (!std::isfinite(obstacle.offset)) {
      o.error("point",
              "the plane's offset dot(normal, point) overflows for point " + vec_text(point));
    }
  }
}

void read_mesh_obstacle(SceneReading& ctx, const MapReader& o, Obstacle& obstacle) {
  Vec3 translation;
  Vec3 rotation_deg;
  double scale = 1.0;
  o.read_vec3("translation", translation);
  o.read_vec3("rotation_deg", rotation_deg);
  o.read_number("scale", scale, NumberRule::positive());
  o.read_enum("sides", obstacle.sides, kMeshSidesTable);
  if (!o.require("path") || !o.read_string("path", obstacle.mesh_path)) return;
  const std::string given = obstacle.mesh_path;
  const std::string resolved = resolve_path(ctx.sink.file(), given);
  obstacle.mesh_path = resolved;
  const SourceLocation where = o.location_of("path");
  const std::string key = o.key_path("path");
  // Over the scene's triangle limit (reported by count_triangles) nothing more is imported or
  // built; what was imported still reports its errors.
  if (!ctx.skip_mesh_builds) import_cached(ctx, resolved, key);
  if (!forward_import(ctx, resolved, given, where, key) || ctx.skip_mesh_builds) return;
  const std::string build_key = resolved + '\n' + std::to_string(static_cast<int>(obstacle.sides)) +
                                '\n' + bits_of(rotation_deg) + '\n' + bits_of(scale) + '\n' +
                                bits_of(translation);
  if (const auto built = ctx.built.find(build_key); built != ctx.built.end()) {
    if (!built->second.repaired) {
      ctx.sink.error(where, key,
                     given + ": the mesh cannot be used (its errors are reported at " +
                         built->second.first_key + ")");
      return;
    }
    obstacle.mesh = built->second.repaired->mesh;
    obstacle.mesh_parts = built->second.repaired->parts;
    obstacle.mesh_repairs = built->second.repaired->summary;
    return;
  }
  TriMesh mesh = ctx.imported.at(resolved).result.value();
  transform_mesh(mesh, rotation_from_euler_deg(rotation_deg), scale, translation);
  Result<RepairedMesh> repaired = repair_obstacle_mesh(std::move(mesh), obstacle.sides, given);
  forward_mesh_diagnostics(ctx.sink, repaired.diagnostics(), where, key);
  BuiltObstacleMesh& entry = ctx.built[build_key];
  entry.first_key = key;
  if (repaired) {
    obstacle.mesh = repaired->mesh;
    obstacle.mesh_parts = repaired->parts;
    obstacle.mesh_repairs = repaired->summary;
    entry.repaired = std::move(repaired).value();
  }
}

void read_obstacle(SceneReading& ctx, const YAML::Node& node, const std::string& path,
                   Obstacle& obstacle) {
  // The type decides which keys are allowed, so it is looked up before the strict read.
  std::optional<std::size_t> type_index;
  if (node.IsMap() && node["type"].IsDefined() && node["type"].IsScalar()) {
    const auto it = std::find(kObstacleTypes.begin(), kObstacleTypes.end(), node["type"].Scalar());
    if (it != kObstacleTypes.end()) {
      type_index = static_cast<std::size_t>(it - kObstacleTypes.begin());
    }
  }
  if (!type_index) {
    // Unknown type: accept every obstacle key, so that only the type is reported.
    MapReader reader(ctx.sink, node, path, kAllObstacleKeys);
    if (!reader.is_map()) return;
    if (reader.require("type")) {
      std::size_t ignored = 0;
      reader.read_choice("type", kObstacleTypes, ignored);
    }
    return;
  }
  obstacle.kind = kObstacleKinds.entries()[*type_index].value;
  Names allowed;
  switch (obstacle.kind) {
    case ObstacleKind::kPlane:
      allowed = kPlaneKeys;
      break;
    case ObstacleKind::kBox:
      allowed = kBoxKeys;
      break;
    case ObstacleKind::kSphere:
      allowed = kSphereKeys;
      break;
    case ObstacleKind::kMesh:
      allowed = kMeshObstacleKeys;
      break;
  }
  const std::string type_name(kObstacleTypes[*type_index]);
  const MapReader o(ctx.sink, node, path, allowed, kAllObstacleKeys,
                    "does not apply to a " + type_name +
                        " obstacle (its keys: " + scene_detail::join_names(allowed) + ")");
  o.read_string("name", obstacle.name);
  o.read_number("friction", obstacle.friction, NumberRule::non_negative());
  switch (obstacle.kind) {
    case ObstacleKind::kPlane:
      read_plane(o, obstacle);
      break;
    case ObstacleKind::kBox: {
      o.require("center") && o.read_vec3("center", obstacle.center);
      if (o.require("half_extents") && o.read_vec3("half_extents", obstacle.half_extents) &&
          !(obstacle.half_extents.x > 0 && obstacle.half_extents.y > 0 &&
            obstacle.half_extents.z > 0)) {
        o.error("half_extents",
                "expected three numbers > 0, got " + vec_text(obstacle.half_extents));
      }
      Vec3 rotation_deg;
      if (o.read_vec3("rotation_deg", rotation_deg)) {
        obstacle.rotation = rotation_from_euler_deg(rotation_deg);
      }
      break;
    }
    case ObstacleKind::kSphere:
      o.require("center") && o.read_vec3("center", obstacle.center);
      o.require("radius") && o.read_number("radius", obstacle.radius, NumberRule::positive());
      break;
    case ObstacleKind::kMesh:
      read_mesh_obstacle(ctx, o, obstacle);
      break;
  }
  if (o.has("motion")) read_motion(ctx, o, obstacle.motion);
}

}  // namespace

void read_obstacles(SceneReading& ctx, const MapReader& top) {
  if (!top.has("obstacles")) return;
  const YAML::Node list = top.value("obstacles");
  if (!list.IsSequence()) {
    top.error("obstacles", "expected a list of obstacles (`- type: box ...`), got " +
                               scene_detail::describe_node(list));
    return;
  }
  // Counted after YAML aliases are expanded: `- *rock` is one more obstacle.
  const std::size_t count = list.size();
  if (count > kMaxObstacles) {
    top.error("obstacles", "the scene has " + std::to_string(count) +
                               " obstacles, more than the limit of " +
                               std::to_string(kMaxObstacles));
    ctx.obstacle_errors = true;
    return;
  }
  count_triangles(ctx, list);
  ctx.obstacle_names.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const YAML::Node node = list[i];
    const std::string path = "obstacles[" + std::to_string(i) + "]";
    Obstacle obstacle;
    obstacle.name = path;
    const std::size_t errors_before = ctx.sink.error_count();
    read_obstacle(ctx, node, path, obstacle);
    check_unique_name(ctx, node, path, obstacle.name, i);
    // Every obstacle's triangles share one 32-bit index space in the ObstacleField (counted
    // before building by count_triangles; this is the count after repair).
    ctx.total_triangles += obstacle.kind == ObstacleKind::kBox ? 12 : obstacle.mesh.faces.size();
    if (ctx.total_triangles > kMaxMeshTriangles && !ctx.triangle_limit_reported) {
      ctx.triangle_limit_reported = true;
      ctx.sink.error(ctx.sink.at(node), path,
                     "the scene's meshes hold more than " + std::to_string(kMaxMeshTriangles) +
                         " triangles together (the limit of one scene)");
    }
    if (ctx.sink.error_count() == errors_before) {
      ctx.scene.obstacles.push_back(std::move(obstacle));
    } else {
      ctx.obstacle_errors = true;
    }
  }
}

}  // namespace softplan::scene_detail
