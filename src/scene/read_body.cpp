// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `body` section and its mesh
// (generated or from a file).
#include <algorithm>
#include <optional>
#include <string>
#include <string_view>

#include "geometry/generators.hpp"
#include "geometry/mesh_import.hpp"
#include "geometry/mesh_repair.hpp"
#include "geometry/mesh_validation.hpp"
#include "scene/scene_enums.hpp"
#include "scene/scene_reading.hpp"
#include "softplan/geometry/mat3.hpp"

namespace softplan::scene_detail {
namespace {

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

constexpr int kMaxIcosphereLevel = 8;  // make_icosphere's range

// The index in kBodyMeshTypes of `body.mesh.type`: icosphere when the map names none, nothing
// when the type is not one of them.
std::optional<std::size_t> body_mesh_type(const YAML::Node& node) {
  std::optional<std::size_t> type_index = 0;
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
  return type_index;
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
      break;  // soft obstacles only (not in the body's type table)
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
    case BodyMeshKind::kSheet:
      break;  // soft obstacles only (not in the body's type table)
  }
  return false;
}

void read_body_mesh(SceneReading& ctx, const MapReader& b) {
  BodySettings& body = ctx.scene.body;
  const YAML::Node node = b.value("mesh");
  const std::optional<std::size_t> type_index = body_mesh_type(node);
  if (!type_index) {
    const MapReader m = b.child("mesh", kAllBodyMeshKeys);
    std::size_t ignored = 0;
    m.read_choice("type", kBodyMeshTypes, ignored);
    return;
  }
  body.mesh_kind = kBodyMeshKinds.entries()[*type_index].value;
  const Names allowed = body_mesh_keys(body.mesh_kind);
  const std::string type_name(kBodyMeshTypes[*type_index]);
  const MapReader m = b.child("mesh", allowed, kAllBodyMeshKeys,
                              "does not apply to mesh type " + type_name +
                                  " (its keys: " + scene_detail::join_names(allowed) + ")");
  const bool absent = node.IsNull() && node.Mark().is_null();
  if (!absent && !m.is_map()) return;  // reported by the reader
  TriMesh mesh;
  if (!build_body_mesh(ctx, m, body, mesh)) return;
  // The rest mesh is stored centred; BodySettings::position places its vertex centroid.
  translate_mesh(mesh, -vertex_centroid(mesh.vertices));
  body.mesh = std::move(mesh);
  ctx.body_mesh_ok = true;
}

}  // namespace

void read_body(SceneReading& ctx, const MapReader& top) {
  const MapReader b =
      top.child("body", kBodyKeys, kBodyMeshMisplaced,
                "belongs in the `body.mesh` map (`mesh: {type: icosphere, level: 3, "
                "radius: 0.5}`)");
  BodySettings& body = ctx.scene.body;
  read_body_mesh(ctx, b);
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

}  // namespace softplan::scene_detail
