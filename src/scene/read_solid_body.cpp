// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): a volumetric body's keys: its
// tetrahedral mesh (tet_file, tet_box, tet_ball) and `body.material`, and the pressure body's
// keys it refuses.
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>

#include "geometry/tet_generators.hpp"
#include "geometry/tet_io.hpp"
#include "scene/scene_enums.hpp"
#include "scene/scene_reading.hpp"

namespace softplan::scene_detail {
namespace {

// tet_box: 6·64³ ≈ 1.6 M tets at most (a cube), well past what a run steps in useful time but
// still a bounded allocation for a scene a few bytes long.
constexpr int kMaxTetBoxResolution = 64;
constexpr int kMaxTetBallLevel = 6;  // make_tet_ball's range

constexpr std::array<std::string_view, 5> kMaterialKeys{"model", "youngs_modulus", "poisson_ratio",
                                                        "density", "damping"};

// ν = 0.5 is incompressible: λ = Eν / ((1 + ν)(1 − 2ν)) is infinite there.
const NumberRule kPoissonRule{0.0, 0.5, true, false, true, true};

// A pressure body's keys that mean nothing for a volumetric one, each with what to write instead.
struct RefusedKey {
  std::string_view key;
  std::string_view why;
};
constexpr std::array<RefusedKey, 7> kPressureOnlyKeys{{
    {"mass", "mass comes from material.density (density × the mesh's volume)"},
    {"stiffness", "a volumetric body's stiffness is material.youngs_modulus"},
    {"damping",
     "body.damping is the springs' damping of a pressure body; a volumetric body's is "
     "material.damping"},
    {"bending_stiffness", "a volumetric body has no bending springs (material.youngs_modulus)"},
    {"gas_amount", "a volumetric body holds no gas"},
    {"volume_method", "a volumetric body holds no gas, so there is no volume to measure for it"},
    {"pressure_distribution", "a volumetric body holds no gas, so no pressure to distribute"},
}};

TetMesh tet_box(const MapReader& m, BodySettings& body, bool& ok) {
  if (m.read_vec3("size", body.tet_size) &&
      !(body.tet_size.x > 0 && body.tet_size.y > 0 && body.tet_size.z > 0)) {
    m.error("size", "expected three numbers > 0, got " + vec_text(body.tet_size));
    ok = false;
  }
  m.read_int("resolution", body.tet_resolution, 1, kMaxTetBoxResolution);
  return ok ? make_tet_box(body.tet_size, body.tet_resolution) : TetMesh{};
}

// tet_file: read and validated by read_tet_file (its errors located in the file), then scaled.
bool read_tet_file_mesh(SceneReading& ctx, const MapReader& m, BodySettings& body, TetMesh& out) {
  m.read_number("scale", body.mesh_scale, NumberRule::positive());
  if (!m.require("path") || !m.read_string("path", body.mesh_path)) return false;
  body.mesh_path = resolve_path(ctx.sink.file(), body.mesh_path);
  Result<TetMesh> mesh = read_tet_file(body.mesh_path);
  forward_mesh_diagnostics(ctx.sink, mesh.diagnostics(), m.location_of("path"), m.key_path("path"));
  if (!mesh) return false;
  out = std::move(mesh).value();
  for (Vec3& v : out.vertices) v = v * body.mesh_scale;
  return true;
}

}  // namespace

bool build_tet_body_mesh(SceneReading& ctx, const MapReader& m, BodySettings& body, TetMesh& out) {
  const std::size_t errors_before = ctx.sink.error_count();
  bool ok = true;
  switch (body.mesh_kind) {
    case BodyMeshKind::kTetFile:
      return read_tet_file_mesh(ctx, m, body, out);
    case BodyMeshKind::kTetBox:
      out = tet_box(m, body, ok);
      break;
    case BodyMeshKind::kTetBall:
      m.read_number("radius", body.radius, NumberRule::positive());
      m.read_int("level", body.tet_level, 0, kMaxTetBallLevel);
      if (ctx.sink.error_count() == errors_before) out = make_tet_ball(body.radius, body.tet_level);
      break;
    case BodyMeshKind::kIcosphere:  // surface kinds: read_body.cpp
    case BodyMeshKind::kEllipsoid:
    case BodyMeshKind::kObj:
    case BodyMeshKind::kFile:
    case BodyMeshKind::kSheet:
      return false;
  }
  return ctx.sink.error_count() == errors_before && !out.tets.empty();
}

void read_solid_material(const MapReader& b, BodySettings& body) {
  for (const RefusedKey& refused : kPressureOnlyKeys) {
    if (b.has(refused.key)) {
      b.error(refused.key, "`" + std::string(refused.key) +
                               "` is a key of a pressure body, not of a volumetric one (mesh "
                               "type " +
                               std::string(kBodyMeshKinds.name(body.mesh_kind)) +
                               "): " + std::string(refused.why));
    }
  }
  b.read_number("friction", body.friction, NumberRule::non_negative());
  b.read_number("restitution", body.restitution, NumberRule::closed(0.0, 1.0));
  if (!b.has("material")) {
    b.sink().error(b.location(), b.key_path("material"),
                   "missing required key `material` in " + b.path() +
                       ": a volumetric body (mesh "
                       "type " +
                       std::string(kBodyMeshKinds.name(body.mesh_kind)) +
                       ") needs `material: {model, youngs_modulus, poisson_ratio, density}`");
    return;
  }
  const MapReader m = b.child("material", kMaterialKeys);
  if (!m.is_map()) return;
  MaterialSettings material;
  m.read_enum("model", material.model, kElasticModels);
  m.read_number("youngs_modulus", material.youngs_modulus, NumberRule::positive());
  m.read_number("poisson_ratio", material.poisson_ratio, kPoissonRule);
  m.read_number("density", material.density, NumberRule::positive());
  m.read_number("damping", material.damping, NumberRule::non_negative());
  body.material = material;
}

void refuse_material(const MapReader& b, const BodySettings& body) {
  if (!b.has("material")) return;
  b.error("material",
          "`material` is for volumetric bodies (mesh types tet_file, tet_box, "
          "tet_ball); mesh type " +
              std::string(kBodyMeshKinds.name(body.mesh_kind)) +
              " is a pressurised surface (mass, stiffness, gas_amount)");
}

}  // namespace softplan::scene_detail
