// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `body` section and its mesh
// (generated or from a file), and the keys a soft obstacle shares with it
// (read_soft_obstacles.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "geometry/generators.hpp"
#include "geometry/mesh_import.hpp"
#include "geometry/mesh_repair.hpp"
#include "geometry/mesh_validation.hpp"
#include "geometry/tet_topology.hpp"
#include "scene/scene_enums.hpp"
#include "scene/scene_reading.hpp"
#include "softplan/geometry/mat3.hpp"

namespace softplan::scene_detail {
namespace {

constexpr std::array<std::string_view, 13> kBodyKeys{
    "mesh",     "position",          "velocity",   "mass",          "stiffness",
    "damping",  "bending_stiffness", "gas_amount", "volume_method", "pressure_distribution",
    "friction", "restitution",       "material"};

// Mesh keys written directly under `body` get a pointed message instead of a suggestion.
constexpr std::array<std::string_view, 7> kBodyMeshMisplaced{"type", "level", "radius",    "radii",
                                                             "path", "size",  "resolution"};

const std::vector<std::string_view> kBodyMeshTypes = kBodyMeshKinds.names();
const std::vector<std::string_view> kSoftMeshTypes = kSoftObstacleMeshKinds.names();

constexpr std::array<std::string_view, 3> kIcosphereKeys{"type", "level", "radius"};

constexpr std::array<std::string_view, 3> kEllipsoidKeys{"type", "level", "radii"};

constexpr std::array<std::string_view, 3> kObjMeshKeys{"type", "path", "scale"};

constexpr std::array<std::string_view, 8> kAllBodyMeshKeys{"type", "level", "radius", "radii",
                                                           "path", "scale", "size",   "resolution"};

constexpr std::array<std::string_view, 3> kTetBoxKeys{"type", "size", "resolution"};

constexpr std::array<std::string_view, 3> kTetBallKeys{"type", "radius", "level"};

constexpr std::array<std::string_view, 3> kSheetKeys{"type", "size", "resolution"};

// A soft obstacle's mesh may also be a sheet.
constexpr std::array<std::string_view, 8> kAllSoftMeshKeys{"type", "level", "radius", "radii",
                                                           "path", "scale", "size",   "resolution"};

constexpr int kMaxIcosphereLevel = 8;     // make_icosphere's range
constexpr int kMaxSheetResolution = 256;  // make_sheet's range

// What differs between the robot's mesh and a soft obstacle's: the types allowed and all their
// keys (the others are "misplaced", not unknown).
struct MeshChoices {
  const std::vector<std::string_view>& types;
  const EnumTable<BodyMeshKind>& table;
  Names all_keys;
};

MeshChoices mesh_choices(BodyRole role) {
  if (role == BodyRole::kRobot) return {kBodyMeshTypes, kBodyMeshKinds, kAllBodyMeshKeys};
  return {kSoftMeshTypes, kSoftObstacleMeshKinds, kAllSoftMeshKeys};
}

// The index in `types` of the mesh map's `type`: icosphere when the map names none, nothing
// when the type is not one of them.
std::optional<std::size_t> body_mesh_type(const YAML::Node& node,
                                          const std::vector<std::string_view>& types) {
  std::optional<std::size_t> type_index = 0;
  if (node.IsMap() && node["type"].IsDefined()) {
    type_index.reset();
    if (node["type"].IsScalar()) {
      const auto it = std::find(types.begin(), types.end(), node["type"].Scalar());
      if (it != types.end()) {
        type_index = static_cast<std::size_t>(it - types.begin());
      }
    }
  }
  return type_index;
}

bool names_sheet(const YAML::Node& node) {
  return node.IsMap() && node["type"].IsDefined() && node["type"].IsScalar() &&
         node["type"].Scalar() == "sheet";
}

// `size: [w, h]`, both > 0 (m); false when absent or invalid (reported).
bool read_sheet_size(const MapReader& m, BodySettings& body) {
  if (!m.has("size")) return false;
  const YAML::Node node = m.value("size");
  const std::string key = m.key_path("size");
  DiagnosticSink& sink = m.sink();
  if (!node.IsSequence() || node.size() != 2) {
    sink.error(m.location_of("size"), key,
               "expected a list of 2 numbers [width, height], got " + describe_node(node));
    return false;
  }
  std::array<double, 2> size{};
  bool ok = true;
  for (std::size_t i = 0; i < 2; ++i) {
    const YAML::Node element = node[i];
    if (!parse_double(element, size[i]) || !std::isfinite(size[i]) || !(size[i] > 0.0)) {
      sink.error(sink.at(element), key + "[" + std::to_string(i) + "]",
                 "expected a finite number > 0, got " + describe_node(element));
      ok = false;
    }
  }
  if (!ok) return false;
  body.sheet_width = size[0];
  body.sheet_height = size[1];
  return true;
}

Names body_mesh_keys(BodyMeshKind kind) {
  switch (kind) {
    case BodyMeshKind::kIcosphere:
      return kIcosphereKeys;
    case BodyMeshKind::kEllipsoid:
      return kEllipsoidKeys;
    case BodyMeshKind::kObj:
    case BodyMeshKind::kFile:
      return kObjMeshKeys;
    case BodyMeshKind::kSheet:
      return kSheetKeys;  // soft obstacles only (not in the body's type table)
    case BodyMeshKind::kTetFile:
      return kObjMeshKeys;
    case BodyMeshKind::kTetBox:
      return kTetBoxKeys;
    case BodyMeshKind::kTetBall:
      return kTetBallKeys;
  }
  return {};
}

// A mesh file as the body: imported, scaled, welded (exporters write soups; a body's nodes are
// its welded vertices) and validated. False when it cannot be used (the reasons are reported).
bool read_file_body_mesh(SceneReading& ctx, const MapReader& m, BodySettings& body, TriMesh& mesh) {
  m.read_number("scale", body.mesh_scale, NumberRule::positive());
  if (!m.require("path") || !m.read_string("path", body.mesh_path)) return false;
  const std::string given = body.mesh_path;
  body.mesh_path = resolve_path(ctx.sink.file(), given);
  import_cached(ctx, body.mesh_path, m.key_path("path"));
  if (!forward_import(ctx, body.mesh_path, given, m.location_of("path"), m.key_path("path"))) {
    return false;
  }
  mesh = ctx.imported.at(body.mesh_path).result.value();
  transform_mesh(mesh, Mat3::identity(), body.mesh_scale, Vec3{});
  if (const std::size_t welded = weld_vertices(mesh, default_weld_tolerance(mesh))) {
    ctx.sink.notice(m.location_of("path"), m.key_path("path"),
                    given + ": welded " + std::to_string(welded) + " coincident vertices");
  }
  Result<TriMesh> valid = validate_soft_body_mesh(std::move(mesh), given);
  forward_mesh_diagnostics(ctx.sink, valid.diagnostics(), m.location_of("path"),
                           m.key_path("path"));
  if (!valid) return false;
  mesh = std::move(valid).value();
  return true;
}

// The body's mesh from its map `m` (of type body.mesh_kind). False after an error.
bool build_body_mesh(SceneReading& ctx, const MapReader& m, BodySettings& body, TriMesh& mesh) {
  const std::size_t errors_before = ctx.sink.error_count();
  switch (body.mesh_kind) {
    case BodyMeshKind::kIcosphere:
      m.read_int("level", body.subdivision_level, 0, kMaxIcosphereLevel);
      m.read_number("radius", body.radius, NumberRule::positive());
      if (ctx.sink.error_count() != errors_before) return false;
      mesh = make_icosphere(body.subdivision_level, body.radius);
      return true;
    case BodyMeshKind::kEllipsoid:
      m.read_int("level", body.subdivision_level, 0, kMaxIcosphereLevel);
      if (m.read_vec3("radii", body.radii) &&
          !(body.radii.x > 0 && body.radii.y > 0 && body.radii.z > 0)) {
        m.error("radii", "expected three numbers > 0, got " + vec_text(body.radii));
      }
      if (ctx.sink.error_count() != errors_before) return false;
      mesh = make_ellipsoid(body.subdivision_level, body.radii);
      return true;
    case BodyMeshKind::kObj:
    case BodyMeshKind::kFile:
      return read_file_body_mesh(ctx, m, body, mesh);
    case BodyMeshKind::kSheet:  // soft obstacles only (not in the body's type table)
      read_sheet_size(m, body);
      m.read_int("resolution", body.sheet_resolution, 1, kMaxSheetResolution);
      if (ctx.sink.error_count() != errors_before) return false;
      mesh = make_sheet(body.sheet_width, body.sheet_height, body.sheet_resolution);
      return true;
    case BodyMeshKind::kTetFile:  // volumetric: read_tet_body_mesh
    case BodyMeshKind::kTetBox:
    case BodyMeshKind::kTetBall:
      break;
  }
  return false;
}

bool is_volumetric(BodyMeshKind kind) {
  return kind == BodyMeshKind::kTetFile || kind == BodyMeshKind::kTetBox ||
         kind == BodyMeshKind::kTetBall;
}

// A soft obstacle's mesh map naming a tetrahedral type: the name of that type, else nothing.
std::optional<std::string_view> names_tet_type(const YAML::Node& node) {
  if (!node.IsMap() || !node["type"].IsDefined() || !node["type"].IsScalar()) return std::nullopt;
  const std::optional<BodyMeshKind> kind = kBodyMeshKinds.parse(node["type"].Scalar());
  if (!kind || !is_volumetric(*kind)) return std::nullopt;
  return kBodyMeshKinds.name(*kind);
}

// A volumetric body's tetrahedra, centred at their vertex centroid like every rest mesh, and its
// surface: the boundary over the same vertices (for contact, placement checks and rendering).
bool read_tet_body_mesh(SceneReading& ctx, const MapReader& m, BodySettings& body) {
  TetMesh tets;
  if (!build_tet_body_mesh(ctx, m, body, tets)) return false;
  const Vec3 centre = vertex_centroid(tets.vertices);
  for (Vec3& v : tets.vertices) v = v - centre;
  body.mesh = tet_surface_mesh(tets);
  body.tet_mesh = std::move(tets);
  return true;
}

}  // namespace

bool read_body_mesh(SceneReading& ctx, const MapReader& b, BodySettings& body, BodyRole role) {
  const YAML::Node node = b.value("mesh");
  if (role == BodyRole::kRobot && names_sheet(node)) {
    const MapReader m = b.child("mesh", kAllSoftMeshKeys);
    m.error("type",
            "mesh type `sheet` is for soft obstacles only (an open sheet holds no gas); the "
            "body's mesh is one of " +
                join_names(kBodyMeshTypes));
    return false;
  }
  if (role == BodyRole::kSoftObstacle) {
    if (const std::optional<std::string_view> tet = names_tet_type(node)) {
      const MapReader m = b.child("mesh", kAllSoftMeshKeys);
      m.error("type", "mesh type `" + std::string(*tet) +
                          "` is volumetric: a soft obstacle is a pressurised surface (one of " +
                          join_names(kSoftMeshTypes) + "); only the body may be volumetric");
      return false;
    }
  }
  const MeshChoices choices = mesh_choices(role);
  const std::optional<std::size_t> type_index = body_mesh_type(node, choices.types);
  if (!type_index) {
    const MapReader m = b.child("mesh", choices.all_keys);
    std::size_t ignored = 0;
    m.read_choice("type", choices.types, ignored);
    return false;
  }
  body.mesh_kind = choices.table.entries()[*type_index].value;
  const Names allowed = body_mesh_keys(body.mesh_kind);
  const std::string type_name(choices.types[*type_index]);
  const MapReader m = b.child("mesh", allowed, choices.all_keys,
                              "does not apply to mesh type " + type_name +
                                  " (its keys: " + scene_detail::join_names(allowed) + ")");
  const bool absent = node.IsNull() && node.Mark().is_null();
  if (!absent && !m.is_map()) return false;  // reported by the reader
  if (is_volumetric(body.mesh_kind)) return read_tet_body_mesh(ctx, m, body);
  TriMesh mesh;
  if (!build_body_mesh(ctx, m, body, mesh)) return false;
  // The rest mesh is stored centred; BodySettings::position places its vertex centroid.
  translate_mesh(mesh, -vertex_centroid(mesh.vertices));
  body.mesh = std::move(mesh);
  return true;
}

void read_body_material(const MapReader& b, BodySettings& body) {
  b.read_number("mass", body.mass, NumberRule::positive());
  b.read_number("stiffness", body.stiffness, NumberRule::non_negative());
  b.read_number("damping", body.damping, NumberRule::non_negative());
  b.read_number("bending_stiffness", body.bending_stiffness, NumberRule::non_negative());
  // A sheet is open: it encloses no volume for a gas to fill, so its default is none.
  const bool sheet = body.mesh_kind == BodyMeshKind::kSheet;
  if (sheet) body.gas_amount = 0.0;
  if (b.read_number("gas_amount", body.gas_amount, NumberRule::non_negative()) && sheet &&
      body.gas_amount != 0.0) {
    b.error("gas_amount",
            "a sheet is an open mesh and holds no gas: mesh type sheet needs "
            "gas_amount 0 (its default), got " +
                format_number(body.gas_amount));
  }
  b.read_enum("volume_method", body.volume_method, kVolumeMethods);
  b.read_enum("pressure_distribution", body.pressure_distribution, kPressureDistributions);
  b.read_number("friction", body.friction, NumberRule::non_negative());
  b.read_number("restitution", body.restitution, NumberRule::closed(0.0, 1.0));
}

void read_body(SceneReading& ctx, const MapReader& top) {
  const MapReader b =
      top.child("body", kBodyKeys, kBodyMeshMisplaced,
                "belongs in the `body.mesh` map (`mesh: {type: icosphere, level: 3, "
                "radius: 0.5}`)");
  BodySettings& body = ctx.scene.body;
  ctx.body_mesh_ok = read_body_mesh(ctx, b, body, BodyRole::kRobot);
  if (b.has("position")) {
    if (ctx.scene.task) {
      ctx.sink.error(b.key_location_of("position"), "body.position",
                     "body.position is not allowed with a task: the body starts at task.start "
                     "(remove body.position or set task.start)");
    } else {
      b.read_vec3("position", body.position);
    }
  }
  if (ctx.scene.task) body.position = ctx.scene.task->start;
  ctx.body_position_where = ctx.scene.task ? ctx.task_start : b.location_of("position");
  ctx.body_position_key = ctx.scene.task ? "task.start" : "body.position";
  b.read_vec3("velocity", body.velocity);
  if (!is_volumetric(body.mesh_kind)) {
    // A mesh that failed to read leaves the kind unknown: `material` is judged only beside one
    // that was read.
    if (ctx.body_mesh_ok) refuse_material(b, body);
    read_body_material(b, body);
    return;
  }
  read_solid_material(b, body);
  // Informative only (the model lumps ρV/4 per corner): the total the density gives.
  if (body.material && ctx.body_mesh_ok)
    body.mass = body.material->density * tet_mesh_volume(body.tet_mesh);
}

}  // namespace softplan::scene_detail
