// The scene format, version 1 (docs/scene-format.md). Reading is strict and exhaustive: every
// section is read even after an error so that one run lists all of a file's mistakes, each with
// file, line, column and dotted key. yaml-cpp exceptions are caught here and become diagnostics.

#include "softplan/scene/scene_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "scene/yaml_reader.hpp"
#include "softplan/base/input_file.hpp"
#include "softplan/geometry/generators.hpp"
#include "softplan/geometry/mat3.hpp"
#include "softplan/geometry/mesh_import.hpp"
#include "softplan/geometry/mesh_repair.hpp"
#include "softplan/geometry/mesh_validation.hpp"
#include "softplan/scene/goal_region.hpp"
#include "softplan/scene/obstacle_field.hpp"
#include "softplan/scene/scene_enums.hpp"

namespace softplan {
namespace {

using scene_detail::DiagnosticSink;
using scene_detail::format_number;
using scene_detail::MapReader;
using scene_detail::NumberRule;

constexpr int kFormatVersion = 1;
// A forwarded mesh validator can report one error per edge; beyond this many only a count.
constexpr std::size_t kMaxMeshDiagnostics = 8;

using Names = std::span<const std::string_view>;

constexpr std::array<std::string_view, 12> kTopKeys{
    "softplan", "name",     "world",      "obstacles", "body",        "task",
    "planner",  "follower", "simulation", "bullet",    "constraints", "render"};
constexpr std::array<std::string_view, 1> kBulletKeys{"pressure"};
constexpr std::array<std::string_view, 2> kWorldKeys{"bounds", "gravity"};
constexpr std::array<std::string_view, 2> kBoundsKeys{"min", "max"};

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
// `motion:` (obstacle_motion.hpp), by type.
constexpr std::array<std::string_view, 9> kAllMotionKeys{"type",      "velocity",  "start_time",
                                                         "end_time",  "amplitude", "period",
                                                         "phase_deg", "times",     "offsets"};
constexpr std::array<std::string_view, 4> kLinearMotionKeys{"type", "velocity", "start_time",
                                                            "end_time"};
constexpr std::array<std::string_view, 4> kOscillateMotionKeys{"type", "amplitude", "period",
                                                               "phase_deg"};
constexpr std::array<std::string_view, 3> kKeyframeMotionKeys{"type", "times", "offsets"};
constexpr std::array<std::string_view, 3> kMotionTypes{"linear", "oscillate", "keyframes"};

constexpr std::array<std::string_view, 12> kBodyKeys{
    "mesh",     "position",          "velocity",   "mass",          "stiffness",
    "damping",  "bending_stiffness", "gas_amount", "volume_method", "pressure_distribution",
    "friction", "restitution"};
// Mesh keys written directly under `body` get a pointed message instead of a suggestion.
constexpr std::array<std::string_view, 5> kBodyMeshMisplaced{"type", "level", "radius", "radii",
                                                             "path"};

const std::vector<std::string_view> kBodyMeshTypes = kBodyMeshKinds.names();
constexpr std::array<std::string_view, 3> kIcosphereKeys{"type", "level", "radius"};
constexpr std::array<std::string_view, 3> kEllipsoidKeys{"type", "level", "radii"};
constexpr std::array<std::string_view, 3> kObjMeshKeys{"type", "path", "scale"};
constexpr std::array<std::string_view, 6> kAllBodyMeshKeys{"type",  "level", "radius",
                                                           "radii", "path",  "scale"};

constexpr std::array<std::string_view, 6> kTaskKeys{"start",     "goal",        "goal_tolerance",
                                                    "goal_test", "goal_region", "goal_orientation"};
constexpr std::array<std::string_view, 4> kGoalRegionKeys{"type", "center", "half_extents",
                                                          "radius"};
constexpr std::array<std::string_view, 4> kGoalOrientationKeys{"body_axis", "direction",
                                                               "tolerance_deg", "symmetric"};
constexpr std::array<std::string_view, 10> kKinodynamicKeys{
    "max_force", "squeeze_force",    "max_torque", "step_duration",   "min_steps",
    "max_steps", "max_propagations", "goal_bias",  "control_samples", "max_speed"};

constexpr std::array<std::string_view, 20> kPlannerKeys{"type",
                                                        "kinodynamic",
                                                        "moving_obstacles",
                                                        "wait_time",
                                                        "sampler",
                                                        "sampler_std_dev",
                                                        "clearance",
                                                        "initial_milestones",
                                                        "max_milestones",
                                                        "max_seconds",
                                                        "k_nearest",
                                                        "motion_resolution",
                                                        "shortcut",
                                                        "max_replans",
                                                        "edge_attempts",
                                                        "passage_attempts",
                                                        "rrt_range",
                                                        "rrt_max_iterations",
                                                        "seed",
                                                        "growth_step"};

constexpr std::array<std::string_view, 7> kFollowerKeys{
    "type",       "speed",         "force", "constraint_stiffness", "activation_radius",
    "stall_time", "stall_distance"};

constexpr std::array<std::string_view, 22> kSimulationKeys{"backend",
                                                           "dt",
                                                           "dt_safety",
                                                           "newton_iterations",
                                                           "newton_tolerance",
                                                           "linear_solver",
                                                           "recovery_halvings",
                                                           "integrator",
                                                           "max_time",
                                                           "max_wall_seconds",
                                                           "drag",
                                                           "contact_mode",
                                                           "contact_margin",
                                                           "repulsion_stiffness",
                                                           "edge_contacts",
                                                           "continuous_contacts",
                                                           "max_speed",
                                                           "max_volume_ratio",
                                                           "cg_iterations",
                                                           "cg_tolerance",
                                                           "seed"};

constexpr std::array<std::string_view, 2> kConstraintKeys{"max_spring_strain", "min_volume_ratio"};
constexpr std::array<std::string_view, 4> kRenderKeys{"camera", "width", "height", "fps"};
constexpr std::array<std::string_view, 5> kCameraKeys{"automatic", "position", "target", "fov_deg",
                                                      "follow"};

constexpr int kMaxIcosphereLevel = 8;  // make_icosphere's range
constexpr int kMaxImageSide = 16384;
constexpr int kMaxCount = 100'000'000;
// Bounds of the expanded scene (issue 17, "input bounds"; docs/scene-format.md). YAML aliases let
// a few bytes name one obstacle many times, so these count obstacles after expansion.
constexpr std::size_t kMaxObstacles = 1'000'000;
// World coordinates beyond this (m) are refused: the planner's state space and the simulator's
// grids work with squared distances and extents, which overflow long before 1e308.
constexpr double kMaxWorldCoordinate = 1e9;
// simulation.max_time / dt is bounded by kMaxSimulationSteps (scene.hpp): the step counter is
// 64-bit and a run that long never ends anyway.

// Whether YAML scalar text reads as a number (what read_number would try to parse).
bool is_number_text(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  (void)std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() || text == ".inf" || text == "-.inf" || text == ".nan";
}

std::string vec_text(const Vec3& v) {
  return "[" + format_number(v.x) + ", " + format_number(v.y) + ", " + format_number(v.z) + "]";
}

bool within(const Vec3& v, double limit) {
  return std::abs(v.x) <= limit && std::abs(v.y) <= limit && std::abs(v.z) <= limit;
}

// The exact bits of a double, for a cache key: equal keys mean equal inputs.
std::string bits_of(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return std::to_string(b);
}

std::string bits_of(const Vec3& v) {
  return bits_of(v.x) + "," + bits_of(v.y) + "," + bits_of(v.z);
}

// Paths in a scene are relative to the scene file's folder.
std::string resolve_path(const std::string& scene_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(scene_file).parent_path() / p).lexically_normal().string();
}

// Re-locates a geometry diagnostic (about a mesh file) at the scene key that named the file.
void forward_mesh_diagnostics(DiagnosticSink& sink, const std::vector<Diagnostic>& diagnostics,
                              const SourceLocation& where, const std::string& key) {
  std::size_t errors = 0;
  for (const Diagnostic& d : diagnostics) {
    if (d.severity == Severity::kError && ++errors > kMaxMeshDiagnostics) continue;
    std::string message = d.message;
    if (!d.where.file.empty()) {
      std::string origin = d.where.file;
      if (d.where.line > 0) origin += ":" + std::to_string(d.where.line);
      if (d.where.line > 0 && d.where.column > 0) origin += ":" + std::to_string(d.where.column);
      message = origin + ": " + message;
    }
    if (d.severity == Severity::kError) {
      sink.error(where, key, std::move(message));
    } else {
      sink.notice(where, key, std::move(message));
    }
  }
  if (errors > kMaxMeshDiagnostics) {
    sink.error(where, key,
               "... and " + std::to_string(errors - kMaxMeshDiagnostics) + " more mesh errors");
  }
}

class SceneParser {
 public:
  SceneParser(DiagnosticSink& sink, Scene& scene, const LoadOptions& options)
      : sink_(sink), scene_(scene), options_(options) {}

  void parse(const YAML::Node& root) {
    MapReader top(sink_, root, "", kTopKeys);
    if (!top.is_map()) return;
    read_version(top);
    top.read_string("name", scene_.name);
    read_world(top.child("world", kWorldKeys));
    read_obstacles(top);
    read_task(top);
    read_body(top);
    read_planner(top.child("planner", kPlannerKeys));
    read_follower(top.child("follower", kFollowerKeys));
    read_simulation(top.child("simulation", kSimulationKeys));
    top.child("bullet", kBulletKeys)
        .read_enum("pressure", scene_.bullet.pressure, kBulletPressures);
    read_constraints(top.child("constraints", kConstraintKeys));
    read_render(top.child("render", kRenderKeys));
    check_placement();
  }

 private:
  void read_version(const MapReader& top) {
    if (!top.has("softplan")) {
      sink_.error(top.location(), "softplan",
                  "missing required key `softplan` (the format version): start the file with "
                  "`softplan: " +
                      std::to_string(kFormatVersion) + "`");
      return;
    }
    std::int64_t version = 0;
    if (!scene_detail::parse_integer(top.value("softplan"), version)) {
      top.error("softplan", "expected the format version, an integer (`softplan: " +
                                std::to_string(kFormatVersion) + "`), got " +
                                scene_detail::describe_node(top.value("softplan")));
      return;
    }
    if (version != kFormatVersion) {
      top.error("softplan", "unsupported format version " + std::to_string(version) +
                                "; this build reads version " + std::to_string(kFormatVersion));
    }
  }

  void read_world(const MapReader& world) {
    if (world.has("bounds")) {
      const MapReader bounds = world.child("bounds", kBoundsKeys);
      Aabb box = scene_.world.bounds;
      const bool has_min = bounds.require("min") && bounds.read_vec3("min", box.min) &&
                           check_world_coordinates(bounds, "min", box.min);
      const bool has_max = bounds.require("max") && bounds.read_vec3("max", box.max) &&
                           check_world_coordinates(bounds, "max", box.max);
      if (has_min && has_max) {
        const Vec3 extent = box.max - box.min;
        if (is_finite(extent) && extent.x > 0 && extent.y > 0 && extent.z > 0) {
          scene_.world.bounds = box;
        } else {
          bounds.error("max", "expected max > min in every coordinate, got min " +
                                  vec_text(box.min) + " and max " + vec_text(box.max));
        }
      }
    }
    world.read_vec3("gravity", scene_.world.gravity);
  }

  static bool check_world_coordinates(const MapReader& bounds, std::string_view key,
                                      const Vec3& v) {
    if (within(v, kMaxWorldCoordinate)) return true;
    bounds.error(key, "expected every coordinate within [-1e9, 1e9] m, got " + vec_text(v));
    return false;
  }

  void read_obstacles(const MapReader& top) {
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
      obstacle_errors_ = true;
      return;
    }
    count_triangles(list);
    obstacle_names_.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
      const YAML::Node node = list[i];
      const std::string path = "obstacles[" + std::to_string(i) + "]";
      Obstacle obstacle;
      obstacle.name = path;
      const std::size_t errors_before = sink_.error_count();
      read_obstacle(node, path, obstacle);
      check_unique_name(node, path, obstacle.name, i);
      // Every obstacle's triangles share one 32-bit index space in the ObstacleField (counted
      // before building by count_triangles; this is the count after repair).
      total_triangles_ += obstacle.kind == ObstacleKind::kBox ? 12 : obstacle.mesh.faces.size();
      if (total_triangles_ > kMaxMeshTriangles && !triangle_limit_reported_) {
        triangle_limit_reported_ = true;
        sink_.error(sink_.at(node), path,
                    "the scene's meshes hold more than " + std::to_string(kMaxMeshTriangles) +
                        " triangles together (the limit of one scene)");
      }
      if (sink_.error_count() == errors_before) {
        scene_.obstacles.push_back(std::move(obstacle));
      } else {
        obstacle_errors_ = true;
      }
    }
  }

  // The triangles of every obstacle, each instance counted (a mesh named by 10 000 aliases counts
  // 10 000 times), before any obstacle is built: a scene over the limit is refused up front, at
  // the obstacle that crosses it, and no mesh is then transformed or repaired. Each mesh file is
  // imported here once (the cache), and importing stops at the limit.
  void count_triangles(const YAML::Node& list) {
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
            import_cached(resolve_path(sink_.file(), file.Scalar()), path + ".path");
        if (mesh.result.ok()) total += mesh.result->faces.size();
      }
      if (total > kMaxMeshTriangles) {
        triangle_limit_reported_ = true;
        skip_mesh_builds_ = true;
        sink_.error(sink_.at(node), path,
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
  void check_unique_name(const YAML::Node& node, const std::string& path, const std::string& name,
                         std::size_t index) {
    const auto [it, inserted] = obstacle_names_.emplace(name, index);
    if (!inserted) {
      const YAML::Node name_node = node.IsMap() ? node["name"] : YAML::Node();
      sink_.error(sink_.at(name_node.IsDefined() ? name_node : node), path + ".name",
                  "duplicate obstacle name `" + name + "` (also obstacles[" +
                      std::to_string(it->second) + "])");
    }
  }

  // One import per mesh file and load, however many obstacles (or YAML aliases of one) name it.
  struct ImportedMesh {
    Result<TriMesh> result;
    std::string first_key;  // the key that named the file first ("obstacles[0].path")
    bool reported = false;  // its diagnostics were forwarded (at first_key)
  };

  const ImportedMesh& import_cached(const std::string& resolved, const std::string& key) {
    auto it = imported_.find(resolved);
    if (it == imported_.end()) {
      it = imported_.emplace(resolved, ImportedMesh{import_mesh(resolved), key}).first;
    }
    return it->second;
  }

  // The import's diagnostics, at the first key that names the file; a later one that names a
  // file that failed gets one line pointing there, not the errors again.
  bool forward_import(const std::string& resolved, const std::string& given,
                      const SourceLocation& where, const std::string& key) {
    auto it = imported_.find(resolved);
    if (it == imported_.end()) return false;
    ImportedMesh& mesh = it->second;
    if (!mesh.reported) {
      mesh.reported = true;
      mesh.first_key = key;
      forward_mesh_diagnostics(sink_, mesh.result.diagnostics(), where, key);
    } else if (!mesh.result.ok()) {
      sink_.error(where, key,
                  given + ": the mesh file cannot be used (its errors are reported at " +
                      mesh.first_key + ")");
    }
    return mesh.result.ok();
  }

  // A mesh obstacle as built from (file, transform, sides): YAML aliases repeat the same inputs,
  // which are then transformed and repaired once.
  struct BuiltObstacleMesh {
    std::optional<RepairedMesh> repaired;
    std::string first_key;
  };

  void read_obstacle(const YAML::Node& node, const std::string& path, Obstacle& obstacle) {
    // The type decides which keys are allowed, so it is looked up before the strict read.
    std::optional<std::size_t> type_index;
    if (node.IsMap() && node["type"].IsDefined() && node["type"].IsScalar()) {
      const auto it =
          std::find(kObstacleTypes.begin(), kObstacleTypes.end(), node["type"].Scalar());
      if (it != kObstacleTypes.end()) {
        type_index = static_cast<std::size_t>(it - kObstacleTypes.begin());
      }
    }
    if (!type_index) {
      // Unknown type: accept every obstacle key, so that only the type is reported.
      MapReader reader(sink_, node, path, kAllObstacleKeys);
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
    const MapReader o(sink_, node, path, allowed, kAllObstacleKeys,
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
        read_mesh_obstacle(o, obstacle);
        break;
    }
    if (o.has("motion")) read_motion(o, obstacle.motion);
  }

  // obstacles[i].motion: {type: linear | oscillate | keyframes, ...} (obstacle_motion.hpp).
  void read_motion(const MapReader& o, ObstacleMotion& motion) {
    const YAML::Node node = o.value("motion");
    // The type picks the keys; without a valid one a reader of every motion key reports why
    // (once: the typed reader below is built only when the type is known).
    std::size_t type = kMotionTypes.size();
    if (node.IsMap() && node["type"] && node["type"].IsScalar()) {
      const auto it = std::find(kMotionTypes.begin(), kMotionTypes.end(), node["type"].Scalar());
      type = static_cast<std::size_t>(it - kMotionTypes.begin());
    }
    if (type == kMotionTypes.size()) {
      const MapReader any = o.child("motion", kAllMotionKeys);
      std::size_t ignored = 0;
      if (any.is_map() && any.require("type")) any.read_choice("type", kMotionTypes, ignored);
      return;
    }
    const std::span<const std::string_view> allowed =
        type == 0   ? std::span<const std::string_view>(kLinearMotionKeys)
        : type == 1 ? std::span<const std::string_view>(kOscillateMotionKeys)
                    : std::span<const std::string_view>(kKeyframeMotionKeys);
    const std::string type_name(kMotionTypes[type]);
    const MapReader m(sink_, node, o.key_path("motion"), allowed, kAllMotionKeys,
                      "does not apply to motion type " + type_name +
                          " (its keys: " + scene_detail::join_names(allowed) + ")");
    ObstacleMotion out;
    bool ok = true;
    if (type == 0) {
      out.kind = MotionKind::kLinear;
      ok = m.require("velocity") && m.read_vec3("velocity", out.velocity);
      m.read_number("start_time", out.start_time, NumberRule::non_negative());
      if (m.read_number("end_time", out.end_time, NumberRule::non_negative()) &&
          out.end_time <= out.start_time) {
        m.error("end_time", "end_time (" + scene_detail::format_number(out.end_time) +
                                " s) must be after start_time (" +
                                scene_detail::format_number(out.start_time) + " s)");
        ok = false;
      }
    } else if (type == 1) {
      out.kind = MotionKind::kOscillate;
      ok = m.require("amplitude") && m.read_vec3("amplitude", out.amplitude);
      ok = m.require("period") && m.read_number("period", out.period, NumberRule::positive()) && ok;
      m.read_number("phase_deg", out.phase_deg, NumberRule::any());
    } else {
      out.kind = MotionKind::kKeyframes;
      ok = read_keyframes(m, out);
    }
    if (ok) motion = std::move(out);
  }

  // keyframes: `times` (s, strictly increasing, at least two) and as many `offsets` (m).
  bool read_keyframes(const MapReader& m, ObstacleMotion& out) {
    if (!m.require("times") || !m.require("offsets")) return false;
    const YAML::Node times = m.value("times");
    const YAML::Node offsets = m.value("offsets");
    if (!times.IsSequence() || times.size() < 2) {
      m.error("times",
              "expected a list of at least 2 times (s), got " + scene_detail::describe_node(times));
      return false;
    }
    bool ok = true;
    for (std::size_t i = 0; i < times.size(); ++i) {
      double t = 0.0;
      const std::string key = m.key_path("times") + "[" + std::to_string(i) + "]";
      if (!scene_detail::parse_double(times[i], t) || !std::isfinite(t)) {
        sink_.error(sink_.at(times[i]), key,
                    "expected a finite number, got " + scene_detail::describe_node(times[i]));
        ok = false;
      } else if (!out.times.empty() && !(t > out.times.back())) {
        sink_.error(sink_.at(times[i]), key,
                    "times must increase: " + scene_detail::format_number(t) + " s after " +
                        scene_detail::format_number(out.times.back()) + " s");
        ok = false;
      }
      out.times.push_back(t);
    }
    if (!offsets.IsSequence() || offsets.size() != times.size()) {
      m.error("offsets", "expected a list of " + std::to_string(times.size()) +
                             " offsets [x, y, z] (one per time), got " +
                             scene_detail::describe_node(offsets));
      return false;
    }
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      Vec3 d;
      ok = scene_detail::read_vec3_node(sink_, offsets[i],
                                        m.key_path("offsets") + "[" + std::to_string(i) + "]", d) &&
           ok;
      out.offsets.push_back(d);
    }
    return ok;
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

  void read_mesh_obstacle(const MapReader& o, Obstacle& obstacle) {
    Vec3 translation;
    Vec3 rotation_deg;
    double scale = 1.0;
    o.read_vec3("translation", translation);
    o.read_vec3("rotation_deg", rotation_deg);
    o.read_number("scale", scale, NumberRule::positive());
    o.read_enum("sides", obstacle.sides, kMeshSidesTable);
    if (!o.require("path") || !o.read_string("path", obstacle.mesh_path)) return;
    const std::string given = obstacle.mesh_path;
    const std::string resolved = resolve_path(sink_.file(), given);
    obstacle.mesh_path = resolved;
    const SourceLocation where = o.location_of("path");
    const std::string key = o.key_path("path");
    // Over the scene's triangle limit (reported by count_triangles) nothing more is imported or
    // built; what was imported still reports its errors.
    if (!skip_mesh_builds_) import_cached(resolved, key);
    if (!forward_import(resolved, given, where, key) || skip_mesh_builds_) return;
    const std::string build_key =
        resolved + '\n' + std::to_string(static_cast<int>(obstacle.sides)) + '\n' +
        bits_of(rotation_deg) + '\n' + bits_of(scale) + '\n' + bits_of(translation);
    if (const auto built = built_.find(build_key); built != built_.end()) {
      if (!built->second.repaired) {
        sink_.error(where, key,
                    given + ": the mesh cannot be used (its errors are reported at " +
                        built->second.first_key + ")");
        return;
      }
      obstacle.mesh = built->second.repaired->mesh;
      obstacle.mesh_parts = built->second.repaired->parts;
      obstacle.mesh_repairs = built->second.repaired->summary;
      return;
    }
    TriMesh mesh = imported_.at(resolved).result.value();
    transform_mesh(mesh, rotation_from_euler_deg(rotation_deg), scale, translation);
    Result<RepairedMesh> repaired = repair_obstacle_mesh(std::move(mesh), obstacle.sides, given);
    forward_mesh_diagnostics(sink_, repaired.diagnostics(), where, key);
    BuiltObstacleMesh& entry = built_[build_key];
    entry.first_key = key;
    if (repaired) {
      obstacle.mesh = repaired->mesh;
      obstacle.mesh_parts = repaired->parts;
      obstacle.mesh_repairs = repaired->summary;
      entry.repaired = std::move(repaired).value();
    }
  }

  void read_task(const MapReader& top) {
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
    task_start_ = start_ok ? t.location_of("start") : t.location();
    task_goal_ = goal_ok ? t.location_of("goal") : t.location();
    task_start_ok_ = start_ok;
    task_goal_ok_ = goal_ok;
    task_region_ok_ = region_ok;
    if (region_ok) task_region_ = t.location_of("goal_region");
    scene_.task = task;
  }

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
        any.error("half_extents",
                  "expected three numbers > 0, got " + vec_text(region.half_extents));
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
  static void check_goal_in_region(const MapReader& t, const TaskSettings& task, bool goal_ok) {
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

  // A required non-zero 3-vector, normalised.
  static bool read_unit_vec3(const MapReader& m, std::string_view key, Vec3& out) {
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

  void read_body(const MapReader& top) {
    const MapReader b =
        top.child("body", kBodyKeys, kBodyMeshMisplaced,
                  "belongs in the `body.mesh` map (`mesh: {type: icosphere, level: 3, "
                  "radius: 0.5}`)");
    BodySettings& body = scene_.body;
    read_body_mesh(b);
    if (b.has("position")) {
      if (scene_.task) {
        sink_.error(b.key_location_of("position"), "body.position",
                    "body.position is not allowed with a task: the body starts at task.start "
                    "(remove body.position or set task.start)");
      } else {
        b.read_vec3("position", body.position);
      }
    }
    if (scene_.task) body.position = scene_.task->start;
    body_position_where_ = scene_.task ? task_start_ : b.location_of("position");
    body_position_key_ = scene_.task ? "task.start" : "body.position";
    b.read_vec3("velocity", body.velocity);
    b.read_number("mass", body.mass, NumberRule::positive());
    b.read_number("stiffness", body.stiffness, NumberRule::non_negative());
    b.read_number("damping", body.damping, NumberRule::non_negative());
    b.read_number("bending_stiffness", body.bending_stiffness, NumberRule::non_negative());
    b.read_number("gas_amount", body.gas_amount, NumberRule::non_negative());
    b.read_enum("volume_method", body.volume_method, kVolumeMethods);
    b.read_enum("pressure_distribution", body.pressure_distribution, kPressureDistributions);
    b.read_number("friction", body.friction, NumberRule::non_negative());
    b.read_number("restitution", body.restitution, NumberRule::closed(0.0, 1.0));
  }

  void read_body_mesh(const MapReader& b) {
    BodySettings& body = scene_.body;
    const YAML::Node node = b.value("mesh");
    std::optional<std::size_t> type_index = 0;  // icosphere unless said otherwise
    if (node.IsMap() && node["type"].IsDefined()) {
      type_index.reset();
      if (node["type"].IsScalar()) {
        const auto it =
            std::find(kBodyMeshTypes.begin(), kBodyMeshTypes.end(), node["type"].Scalar());
        if (it != kBodyMeshTypes.end()) {
          type_index = static_cast<std::size_t>(it - kBodyMeshTypes.begin());
        }
      }
    }
    if (!type_index) {
      const MapReader m = b.child("mesh", kAllBodyMeshKeys);
      std::size_t ignored = 0;
      m.read_choice("type", kBodyMeshTypes, ignored);
      return;
    }
    body.mesh_kind = kBodyMeshKinds.entries()[*type_index].value;
    Names allowed;
    switch (body.mesh_kind) {
      case BodyMeshKind::kIcosphere:
        allowed = kIcosphereKeys;
        break;
      case BodyMeshKind::kEllipsoid:
        allowed = kEllipsoidKeys;
        break;
      case BodyMeshKind::kObj:
      case BodyMeshKind::kFile:
        allowed = kObjMeshKeys;
        break;
    }
    const std::string type_name(kBodyMeshTypes[*type_index]);
    const MapReader m = b.child("mesh", allowed, kAllBodyMeshKeys,
                                "does not apply to mesh type " + type_name +
                                    " (its keys: " + scene_detail::join_names(allowed) + ")");
    const bool absent = node.IsNull() && node.Mark().is_null();
    if (!absent && !m.is_map()) return;  // reported by the reader
    const std::size_t errors_before = sink_.error_count();
    TriMesh mesh;
    switch (body.mesh_kind) {
      case BodyMeshKind::kIcosphere:
        m.read_int("level", body.subdivision_level, 0, kMaxIcosphereLevel);
        m.read_number("radius", body.radius, NumberRule::positive());
        if (sink_.error_count() != errors_before) return;
        mesh = make_icosphere(body.subdivision_level, body.radius);
        break;
      case BodyMeshKind::kEllipsoid:
        m.read_int("level", body.subdivision_level, 0, kMaxIcosphereLevel);
        if (m.read_vec3("radii", body.radii) &&
            !(body.radii.x > 0 && body.radii.y > 0 && body.radii.z > 0)) {
          m.error("radii", "expected three numbers > 0, got " + vec_text(body.radii));
        }
        if (sink_.error_count() != errors_before) return;
        mesh = make_ellipsoid(body.subdivision_level, body.radii);
        break;
      case BodyMeshKind::kObj:
      case BodyMeshKind::kFile: {
        m.read_number("scale", body.mesh_scale, NumberRule::positive());
        if (!m.require("path") || !m.read_string("path", body.mesh_path)) return;
        const std::string given = body.mesh_path;
        body.mesh_path = resolve_path(sink_.file(), given);
        import_cached(body.mesh_path, m.key_path("path"));
        if (!forward_import(body.mesh_path, given, m.location_of("path"), m.key_path("path"))) {
          return;
        }
        mesh = imported_.at(body.mesh_path).result.value();
        transform_mesh(mesh, Mat3::identity(), body.mesh_scale, Vec3{});
        // Exporters write soups; a body's nodes are its welded vertices.
        if (const std::size_t welded = weld_vertices(mesh, default_weld_tolerance(mesh))) {
          sink_.notice(m.location_of("path"), m.key_path("path"),
                       given + ": welded " + std::to_string(welded) + " coincident vertices");
        }
        Result<TriMesh> valid = validate_soft_body_mesh(std::move(mesh), given);
        forward_mesh_diagnostics(sink_, valid.diagnostics(), m.location_of("path"),
                                 m.key_path("path"));
        if (!valid) return;
        mesh = std::move(valid).value();
        break;
      }
    }
    // The rest mesh is stored centred; BodySettings::position places its vertex centroid.
    translate_mesh(mesh, -vertex_centroid(mesh.vertices));
    body.mesh = std::move(mesh);
    body_mesh_ok_ = true;
  }

  void read_planner(const MapReader& p) {
    PlannerSettings& s = scene_.planner;
    p.read_enum("type", s.kind, options_.planners);
    p.read_enum("sampler", s.sampler, kSamplerKinds);
    p.read_number("sampler_std_dev", s.sampler_std_dev, NumberRule::non_negative());
    p.read_number("clearance", s.clearance, NumberRule::non_negative());
    p.read_int("initial_milestones", s.initial_milestones, 2, kMaxCount);
    const bool max_given = p.read_int("max_milestones", s.max_milestones, 2, kMaxCount);
    if (s.max_milestones < s.initial_milestones) {
      p.error(max_given ? "max_milestones" : "initial_milestones",
              "max_milestones (" + std::to_string(s.max_milestones) +
                  ") must be >= initial_milestones (" + std::to_string(s.initial_milestones) + ")");
    }
    p.read_int("growth_step", s.growth_step, 1, kMaxCount);
    p.read_number("max_seconds", s.max_seconds, NumberRule::non_negative());
    if (p.read_int("k_nearest", s.k_nearest, 1, 1000) && s.kind == PlannerKind::kPrmStar)
      p.sink().notice(p.location_of("k_nearest"), p.key_path("k_nearest"),
                      "planner.k_nearest has no effect with prm_star (it connects to "
                      "k = e(1 + 1/3) log n neighbours)");
    p.read_number("motion_resolution", s.motion_resolution, NumberRule::positive());
    p.read_bool("shortcut", s.shortcut);
    p.read_int("max_replans", s.max_replans, 0, 1'000'000);
    p.read_int("edge_attempts", s.edge_attempts, 1, 1000);
    p.read_int("passage_attempts", s.passage_attempts, 1, 1000);
    p.read_number("rrt_range", s.rrt_range, NumberRule::non_negative());
    p.read_int("rrt_max_iterations", s.rrt_max_iterations, 1, 100'000'000);
    read_kinodynamic(p.child("kinodynamic", kKinodynamicKeys), s.kinodynamic);
    p.read_enum("moving_obstacles", s.moving_obstacles, kMovingObstaclePolicies);
    p.read_number("wait_time", s.wait_time, NumberRule::positive());
    p.read_unsigned("seed", s.seed);
  }

  static void read_kinodynamic(const MapReader& k, KinodynamicSettings& s) {
    k.read_number("max_force", s.max_force, NumberRule::non_negative());
    k.read_number("squeeze_force", s.squeeze_force, NumberRule::non_negative());
    k.read_number("max_torque", s.max_torque, NumberRule::non_negative());
    k.read_number("step_duration", s.step_duration, NumberRule::positive());
    k.read_int("min_steps", s.min_steps, 1, 100'000);
    const bool max_given = k.read_int("max_steps", s.max_steps, 1, 100'000);
    if (s.max_steps < s.min_steps)
      k.error(max_given ? "max_steps" : "min_steps", "max_steps (" + std::to_string(s.max_steps) +
                                                         ") must be >= min_steps (" +
                                                         std::to_string(s.min_steps) + ")");
    k.read_int("max_propagations", s.max_propagations, 1, 100'000'000);
    k.read_number("goal_bias", s.goal_bias, NumberRule::closed(0.0, 1.0));
    k.read_int("control_samples", s.control_samples, 1, 1000);
    k.read_number("max_speed", s.max_speed, NumberRule::positive());
  }

  void read_follower(const MapReader& f) {
    FollowerSettings& s = scene_.follower;
    f.read_enum("type", s.kind, kFollowerKinds);
    f.read_number("speed", s.speed, NumberRule::positive());
    f.read_number("force", s.force, NumberRule::non_negative());
    f.read_number("constraint_stiffness", s.constraint_stiffness, NumberRule::non_negative());
    f.read_number("activation_radius", s.activation_radius, NumberRule::positive());
    f.read_number("stall_time", s.stall_time, NumberRule::positive());
    f.read_number("stall_distance", s.stall_distance, NumberRule::non_negative());
  }

  void read_simulation(const MapReader& m) {
    SimulationSettings& s = scene_.simulation;
    // Any name is read here; check_backend_name judges it against the backend registry (sim
    // layer) before anything runs, at this location.
    if (m.read_string("backend", s.backend)) s.backend_location = m.location_of("backend");
    // `dt: auto` (the stable step estimated from the model once it is built) or seconds.
    const bool dt_auto =
        m.has("dt") && m.value("dt").IsScalar() && m.value("dt").Scalar() == "auto";
    if (dt_auto) {
      s.dt_auto = true;
      s.dt_location = m.location_of("dt");
    }
    bool dt_given = false;
    if (!dt_auto && m.has("dt") && m.value("dt").IsScalar() &&
        !is_number_text(m.value("dt").Scalar())) {
      m.error("dt",
              "expected a number of seconds > 0 or `auto`, got `" + m.value("dt").Scalar() + "`");
    } else if (!dt_auto) {
      dt_given = m.read_number("dt", s.dt, NumberRule::positive());
    }
    m.read_number("dt_safety", s.dt_safety, NumberRule::open_closed(0.0, 1.0));
    m.read_enum("integrator", s.integrator, kIntegrators);
    const bool max_time_given = m.read_number("max_time", s.max_time, NumberRule::positive());
    // With dt: auto, dt is not known yet: resolve_auto_dt makes these checks once it is.
    if (s.dt_auto) {
    } else if ((dt_given || max_time_given) && s.dt > s.max_time) {
      m.error(dt_given ? "dt" : "max_time", "dt (" + format_number(s.dt) +
                                                " s) must not exceed max_time (" +
                                                format_number(s.max_time) + " s)");
    } else if (dt_given || max_time_given) {
      // At least one step (dt <= max_time, above) and at most kMaxSimulationSteps.
      const double steps = s.max_time / s.dt;
      if (!(steps <= kMaxSimulationSteps)) {
        m.error(dt_given ? "dt" : "max_time",
                "max_time / dt = " + format_number(s.max_time) + " s / " + format_number(s.dt) +
                    " s gives " + format_number(steps) +
                    " steps, more than the limit of 1e12 (raise dt or lower max_time)");
      }
    }
    m.read_number("max_wall_seconds", s.max_wall_seconds, NumberRule::non_negative());
    m.read_number("drag", s.drag, NumberRule::non_negative());
    m.read_enum("contact_mode", s.contact_mode, kContactModes);
    m.read_number("contact_margin", s.contact_margin, NumberRule::non_negative());
    m.read_number("repulsion_stiffness", s.repulsion_stiffness, NumberRule::non_negative());
    m.read_bool("edge_contacts", s.edge_contacts);
    m.read_bool("continuous_contacts", s.continuous_contacts);
    // Swept contacts stop a node at the surface it crosses; a repulsion force has no such step,
    // so the key would be ignored there: its default follows the mode and `true` is refused.
    if (s.contact_mode == ContactMode::kRepulsion) {
      if (m.has("continuous_contacts") && s.continuous_contacts)
        m.error("continuous_contacts",
                "swept contacts apply to contact_mode: contact only; with contact_mode: "
                "repulsion set it to false or leave it out");
      s.continuous_contacts = false;
    }
    m.read_number("max_speed", s.max_speed, NumberRule::positive());
    m.read_number("max_volume_ratio", s.max_volume_ratio, NumberRule::greater_than(1.0));
    m.read_int("newton_iterations", s.newton_iterations, 1, 1000);
    m.read_number("newton_tolerance", s.newton_tolerance, NumberRule::positive());
    m.read_enum("linear_solver", s.linear_solver, kLinearSolvers);
    m.read_int("recovery_halvings", s.recovery_halvings, 0, 10);
    m.read_int("cg_iterations", s.cg_iterations, 1, 1'000'000);
    m.read_number("cg_tolerance", s.cg_tolerance, NumberRule::open(0.0, 1.0));
    m.read_unsigned("seed", s.seed);
  }

  void read_constraints(const MapReader& c) {
    ConstraintSettings& s = scene_.constraints;
    c.read_number("max_spring_strain", s.max_spring_strain, NumberRule::positive());
    c.read_number("min_volume_ratio", s.min_volume_ratio, NumberRule::open_closed(0.0, 1.0));
  }

  void read_render(const MapReader& r) {
    RenderSettings& s = scene_.render;
    if (r.has("camera") && r.value("camera").IsScalar()) {
      // The presets: `auto` frames the world bounds, `follow` also moves with the body.
      const std::string preset = r.value("camera").Scalar();
      if (preset == "auto" || preset == "follow") {
        s.camera.automatic = true;
        s.camera.follow = preset == "follow";
      } else {
        r.error("camera",
                "expected auto, follow or a map {position, target, fov_deg, follow}, "
                "got " +
                    scene_detail::describe_node(r.value("camera")));
      }
    } else if (r.has("camera")) {
      const MapReader c = r.child("camera", kCameraKeys);
      c.read_bool("follow", s.camera.follow);
      const bool position = c.read_vec3("position", s.camera.position);
      const bool target = c.read_vec3("target", s.camera.target);
      // An explicit camera placement means "use it", unless `automatic` says otherwise.
      if (c.has("position") || c.has("target")) s.camera.automatic = false;
      c.read_bool("automatic", s.camera.automatic);
      c.read_number("fov_deg", s.camera.fov_deg, NumberRule::open(0.0, 180.0));
      if (position && target && !s.camera.automatic &&
          !(norm(s.camera.position - s.camera.target) > 0.0)) {
        c.error("target",
                "the camera target must differ from its position " + vec_text(s.camera.position));
      }
    }
    r.read_int("width", s.width, 1, kMaxImageSide);
    r.read_int("height", s.height, 1, kMaxImageSide);
    r.read_number("fps", s.fps, NumberRule::positive());
  }

  // Start, goal and body against the world bounds and the obstacles.
  void check_placement() {
    const Aabb& bounds = scene_.world.bounds;
    const std::string bounds_text =
        "world.bounds [" + vec_text(bounds.min) + ", " + vec_text(bounds.max) + "]";
    bool start_inside = true;
    if (scene_.task) {
      if (task_start_ok_ && !contains(bounds, scene_.task->start)) {
        sink_.error(task_start_, "task.start",
                    "start " + vec_text(scene_.task->start) + " is outside " + bounds_text);
        start_inside = false;
      }
      if (task_goal_ok_ && !contains(bounds, scene_.task->goal)) {
        sink_.error(task_goal_, "task.goal",
                    "goal " + vec_text(scene_.task->goal) + " is outside " + bounds_text);
      }
      // With a broken obstacle the field would be incomplete: those errors come first.
      if (!obstacle_errors_ && !scene_.obstacles.empty()) {
        const ObstacleField field(scene_.obstacles);
        if (task_start_ok_) {
          check_clear(field, scene_.task->start, task_start_, "task.start");
          check_planner_clearance(field, scene_.task->start, task_start_, "task.start");
        }
        if (task_goal_ok_) {
          check_clear(field, scene_.task->goal, task_goal_, "task.goal");
          check_planner_clearance(field, scene_.task->goal, task_goal_, "task.goal");
        }
      }
    }
    if (scene_.task && task_region_ok_ && body_mesh_ok_) check_region_holds_body();
    // A start outside the bounds is reported once, not again as a body that does not fit.
    const bool position_ok = scene_.task ? task_start_ok_ && start_inside : true;
    if (body_mesh_ok_ && position_ok) {
      const Aabb body = bounding_box(scene_.body.mesh.vertices);
      const Vec3 lo = body.min + scene_.body.position;
      const Vec3 hi = body.max + scene_.body.position;
      if (!contains(bounds, lo) || !contains(bounds, hi)) {
        sink_.error(body_position_where_, body_position_key_,
                    "the body at " + vec_text(scene_.body.position) + " spans [" + vec_text(lo) +
                        ", " + vec_text(hi) + "], which does not fit inside " + bounds_text);
      }
    }
  }

  // The goal test wants every node inside the region: a region the body at rest cannot fit in
  // (turned by any multiple of 90° about the axes, or anywhere in a sphere) would burn the whole
  // budget on a goal no run can reach.
  void check_region_holds_body() {
    const GoalRegion& region = scene_.task->goal_region;
    const std::vector<Vec3>& rest = scene_.body.mesh.vertices;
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
      sink_.error(task_region_, "task.goal_region",
                  problem + " (the goal test wants every node inside the region)");
  }

  static std::string size_text(const std::array<double, 3>& d) {
    return format_number(d[0]) + " x " + format_number(d[1]) + " x " + format_number(d[2]);
  }

  void check_clear(const ObstacleField& field, const Vec3& p, const SourceLocation& where,
                   const std::string& key) {
    if (field.is_clear(p, 0.0)) return;
    std::string which = "an obstacle";
    if (const auto hit = field.nearest(p, 1e-6);
        hit && hit->obstacle >= 0 &&
        static_cast<std::size_t>(hit->obstacle) < scene_.obstacles.size()) {
      which = "obstacle `" + scene_.obstacles[static_cast<std::size_t>(hit->obstacle)].name + "`";
    }
    sink_.error(where, key, vec_text(p) + " is inside " + which);
  }

  // The planner's point robot must be able to stand there: the run would refuse it otherwise
  // (validate and run reject the same scenes, here, located).
  void check_planner_clearance(const ObstacleField& field, const Vec3& p,
                               const SourceLocation& where, const std::string& key) {
    const double clearance = scene_.planner.clearance;
    if (!field.is_clear(p, 0.0) || field.is_clear(p, clearance)) return;
    std::string which = "an obstacle";
    if (const auto hit = field.nearest(p, clearance);
        hit && hit->obstacle >= 0 &&
        static_cast<std::size_t>(hit->obstacle) < scene_.obstacles.size()) {
      which = "obstacle `" + scene_.obstacles[static_cast<std::size_t>(hit->obstacle)].name + "`";
    }
    sink_.error(where, key,
                vec_text(p) + " is within planner.clearance (" + format_number(clearance) +
                    " m) of " + which + ": the planner cannot start or end there");
  }

  DiagnosticSink& sink_;
  Scene& scene_;
  std::unordered_map<std::string, std::size_t> obstacle_names_;  // name -> first obstacle's index
  std::unordered_map<std::string, ImportedMesh> imported_;       // by resolved path
  std::unordered_map<std::string, BuiltObstacleMesh> built_;     // by file, transform and sides
  bool skip_mesh_builds_ = false;  // the scene is over its triangle limit
  bool obstacle_errors_ = false;
  bool body_mesh_ok_ = false;
  std::size_t total_triangles_ = 0;  // of every obstacle so far (boxes count 12)
  bool triangle_limit_reported_ = false;
  bool task_start_ok_ = false;
  bool task_goal_ok_ = false;
  bool task_region_ok_ = false;
  SourceLocation task_region_;
  SourceLocation task_start_;
  SourceLocation task_goal_;
  SourceLocation body_position_where_;
  std::string body_position_key_;
  const LoadOptions& options_;
};

}  // namespace

namespace scene_detail {

Result<Scene> load_scene_tree(const std::string& yaml_text, const std::string& source_name,
                              const TreeEdit& edit, const LoadOptions& options) {
  std::vector<Diagnostic> diagnostics;
  DiagnosticSink sink(source_name, diagnostics);
  Scene scene;
  scene.source_path = source_name;
  scene.simulation.backend_location = SourceLocation{source_name, 0, 0};
  scene.name = std::filesystem::path(source_name).stem().string();
  try {
    Result<YAML::Node> document = load_one_document(yaml_text, source_name);
    if (!document.ok()) return Result<Scene>::failure(document.diagnostics());
    YAML::Node root = document.value();
    if (edit) {
      std::vector<Diagnostic> problems;
      edit(root, problems);
      if (!problems.empty()) return Result<Scene>::failure(std::move(problems));
    }
    if (root.IsNull()) {
      sink.error(SourceLocation{source_name, 0, 0}, "",
                 "the scene is empty; a scene file starts with `softplan: 1`");
    } else {
      SceneParser parser(sink, scene, options);
      parser.parse(root);
    }
  } catch (const YAML::Exception& e) {
    sink.error(sink.at(e.mark), "", "YAML syntax error: " + e.msg);
  } catch (const std::exception& e) {
    sink.error(SourceLocation{source_name, 0, 0}, "",
               std::string("cannot load scene: ") + e.what());
  }
  scene_detail::sort_in_file_order(diagnostics);
  if (has_errors(diagnostics)) return Result<Scene>::failure(std::move(diagnostics));
  return Result<Scene>(std::move(scene), std::move(diagnostics));
}

}  // namespace scene_detail

Result<Scene> load_scene_from_string(const std::string& yaml_text, const std::string& source_name,
                                     const LoadOptions& options) {
  return scene_detail::load_scene_tree(yaml_text, source_name, {}, options);
}

Result<std::string> read_scene_file(const std::string& path) {
  const SourceLocation where{path, 0, 0};
  try {
    // Before anything opens it: opening a FIFO blocks, a device never ends, a directory is no
    // file, and an oversize file is refused before it is read.
    if (const std::optional<std::string> problem = check_input_file(path, InputKind::kScene)) {
      if (*problem == "does not exist") {
        return make_error(where, "", "cannot open scene file (missing or unreadable)");
      }
      return make_error(where, "", *problem);
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(where, "", "cannot open scene file (missing or unreadable)");
    // Read in chunks up to the limit: the file may have grown since it was checked.
    const std::uint64_t limit = input_byte_limit(InputKind::kScene);
    std::string text;
    std::array<char, 1 << 16> chunk{};
    while (in) {
      in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
      text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
      if (text.size() > limit) {
        return make_error(where, "",
                          "grew past the " + std::to_string(limit) +
                              "-byte limit for a scene while being read (set "
                              "SOFTPLAN_MAX_SCENE_BYTES to raise it)");
      }
    }
    if (in.bad()) return make_error(where, "", "cannot read scene file");
    return text;
  } catch (const std::exception& e) {
    return make_error(SourceLocation{path, 0, 0}, "",
                      std::string("cannot load scene: ") + e.what());
  }
}

Result<Scene> load_scene(const std::string& path, const LoadOptions& options) {
  Result<std::string> text = read_scene_file(path);
  if (!text.ok()) return Result<Scene>::failure(text.diagnostics());
  return load_scene_from_string(text.value(), path, options);
}

}  // namespace softplan
