#pragma once
// The scene loader's readers, one per top-level section of a scene file (read_world.cpp,
// read_obstacles.cpp with read_obstacle_motion.cpp, read_task.cpp, read_body.cpp,
// read_soft_obstacles.cpp, read_planner.cpp, read_follower.cpp, read_simulation.cpp,
// read_constraints.cpp, read_render.cpp), the placement checks made once all are read
// (check_placement.cpp), and what they share (scene_reading.cpp): the sink, the scene being filled,
// one import per mesh file, and what one section leaves for a later one. Each reader reports every
// problem it finds and goes on, so that one load lists all of a file's mistakes. Internal to the
// scene layer.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "geometry/mesh_repair.hpp"
#include "scene/enum_table.hpp"
#include "scene/yaml_reader.hpp"
#include "softplan/base/diagnostic.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::scene_detail {

using Names = std::span<const std::string_view>;

// One import per mesh file and load, however many obstacles (or YAML aliases of one) name it.
struct ImportedMesh {
  Result<TriMesh> result;
  std::string first_key;  // the key that named the file first ("obstacles[0].path")
  bool reported = false;  // its diagnostics were forwarded (at first_key)
};

// A mesh obstacle as built from (file, transform, sides): YAML aliases repeat the same inputs,
// which are then transformed and repaired once.
struct BuiltObstacleMesh {
  std::optional<RepairedMesh> repaired;
  std::string first_key;
};

// One load's state, passed to every reader in the order scene_loader.cpp calls them.
struct SceneReading {
  SceneReading(DiagnosticSink& diagnostics, Scene& target, const EnumTable<PlannerKind>& names)
      : sink(diagnostics), scene(target), planner_names(names) {}

  DiagnosticSink& sink;
  Scene& scene;
  const EnumTable<PlannerKind>& planner_names;  // planner.type: LoadOptions::planners
  std::unordered_map<std::string, std::size_t> obstacle_names;  // name -> first obstacle's index
  std::unordered_map<std::string, ImportedMesh> imported;       // by resolved path
  std::unordered_map<std::string, BuiltObstacleMesh> built;     // by file, transform and sides
  bool skip_mesh_builds = false;  // the scene is over its triangle limit
  bool obstacle_errors = false;
  bool body_mesh_ok = false;
  std::size_t total_triangles = 0;  // of every obstacle so far (boxes count 12)
  bool triangle_limit_reported = false;
  // Where the task's points are, for the body and the placement checks read after it.
  bool task_start_ok = false;
  bool task_goal_ok = false;
  bool task_region_ok = false;
  SourceLocation task_region;
  SourceLocation task_start;
  SourceLocation task_goal;
  SourceLocation body_position_where;
  std::string body_position_key;
  // Soft obstacles: names (-> the first one's index in the file), and where each item read
  // without error has its `position`, parallel to scene.soft_obstacles (placement checks).
  std::unordered_map<std::string, std::size_t> soft_obstacle_names;
  std::vector<SourceLocation> soft_obstacle_position_where;
  std::vector<std::string> soft_obstacle_keys;  // "soft_obstacles[i]", parallel as above
  std::size_t soft_obstacle_nodes = 0;          // of every soft obstacle built so far
  bool soft_node_limit_reported = false;
};

// What a BodySettings is read for: the robot (`body`) or a soft obstacle (soft_obstacles[i]),
// which may also be a `sheet` and must then hold no gas.
enum class BodyRole { kRobot, kSoftObstacle };

// ---- shared by the readers (scene_reading.cpp) ----
std::string vec_text(const Vec3& v);
// Paths in a scene are relative to the scene file's folder.
std::string resolve_path(const std::string& scene_file, const std::string& path);
// Re-locates a geometry diagnostic (about a mesh file) at the scene key that named the file.
void forward_mesh_diagnostics(DiagnosticSink& sink, const std::vector<Diagnostic>& diagnostics,
                              const SourceLocation& where, const std::string& key);
// The import of `resolved`, made on its first use (`key` names the file there).
const ImportedMesh& import_cached(SceneReading& ctx, const std::string& resolved,
                                  const std::string& key);
// The import's diagnostics, at the first key that names the file; a later one that names a
// file that failed gets one line pointing there, not the errors again. True when it is usable.
bool forward_import(SceneReading& ctx, const std::string& resolved, const std::string& given,
                    const SourceLocation& where, const std::string& key);

// ---- one reader per top-level key; `top` is the file's top-level map ----
void read_world(SceneReading& ctx, const MapReader& top);
void read_obstacles(SceneReading& ctx, const MapReader& top);
// obstacles[i].motion, from the obstacle's map `o` (read_obstacle_motion.cpp).
void read_motion(SceneReading& ctx, const MapReader& o, ObstacleMotion& motion);
void read_task(SceneReading& ctx, const MapReader& top);
// After the task: a task's start is the body's position.
void read_body(SceneReading& ctx, const MapReader& top);
// The keys `body` and a soft obstacle share, from the map `b`, with the same rules, defaults and
// messages for both (read_body.cpp): `mesh` (built, validated and centred at the origin; true
// when body.mesh was set) and the material keys mass ... restitution (after the mesh: a sheet
// has its own gas default).
bool read_body_mesh(SceneReading& ctx, const MapReader& b, BodySettings& body, BodyRole role);
void read_body_material(const MapReader& b, BodySettings& body);
// A volumetric body (read_solid_body.cpp): its tetrahedra from the mesh map `m` (of type
// body.mesh_kind, a tet kind; false after an error), uncentred; and, from the body map `b`,
// `material` (required), friction and restitution, refusing the pressure body's keys.
bool build_tet_body_mesh(SceneReading& ctx, const MapReader& m, BodySettings& body, TetMesh& out);
void read_solid_material(const MapReader& b, BodySettings& body);
// A pressure body's map `b` naming `material`: the located error saying it is for solids.
void refuse_material(const MapReader& b, const BodySettings& body);
// After the obstacles (names are unique among rigid and soft ones).
void read_soft_obstacles(SceneReading& ctx, const MapReader& top);
void read_planner(SceneReading& ctx, const MapReader& top);
void read_follower(SceneReading& ctx, const MapReader& top);
void read_simulation(SceneReading& ctx, const MapReader& top);
void read_bullet(SceneReading& ctx, const MapReader& top);
void read_constraints(SceneReading& ctx, const MapReader& top);
void read_render(SceneReading& ctx, const MapReader& top);

// Start, goal and body against the world bounds and the obstacles; after every section.
void check_placement(SceneReading& ctx);

}  // namespace softplan::scene_detail
