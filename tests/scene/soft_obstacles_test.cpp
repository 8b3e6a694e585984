// The `soft_obstacles` list and the planner's soft keys: every key and its default, the body's
// reader shared without changing `body`, the sheet, anchors, limits, names, and the placement
// checks (bounds, the body at its start), each error with its message and location.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "geometry/measures.hpp"
#include "scene/soft_obstacle_placement.hpp"
#include "softplan/geometry/mat3.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
namespace {

std::string all_messages(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) out += d.to_string() + "\n";
  return out;
}

std::vector<Diagnostic> errors_of(const Result<Scene>& r) {
  std::vector<Diagnostic> out;
  for (const Diagnostic& d : r.diagnostics())
    if (d.severity == Severity::kError) out.push_back(d);
  return out;
}

Result<Scene> load(const std::string& text) { return load_scene_from_string(text, "soft.yaml"); }

// The one error of a text that must fail.
Diagnostic only_error(const std::string& text) {
  const Result<Scene> r = load(text);
  EXPECT_FALSE(r.ok());
  const std::vector<Diagnostic> errors = errors_of(r);
  EXPECT_EQ(errors.size(), 1u) << all_messages(r.diagnostics());
  return errors.empty() ? Diagnostic{} : errors.front();
}

void expect_error(const std::string& text, const std::string& key, int line, int column,
                  const std::string& fragment) {
  const Diagnostic d = only_error(text);
  EXPECT_EQ(d.key, key) << d.to_string();
  EXPECT_EQ(d.where.line, line) << d.to_string();
  EXPECT_EQ(d.where.column, column) << d.to_string();
  EXPECT_NE(d.message.find(fragment), std::string::npos) << d.to_string();
}

// A world with the body (radius 0.25 at the origin) and room around it.
const std::string kHead = R"(softplan: 1
world: {bounds: {min: [-4, -4, -4], max: [4, 4, 4]}}
body: {mesh: {type: icosphere, level: 2, radius: 0.25}}
)";

// --- keys and defaults -------------------------------------------------------------------------

TEST(SoftObstacles, NoListMeansNoneAndTheDefaultsOfEveryKey) {
  const Result<Scene> none = load(kHead);
  ASSERT_TRUE(none.ok()) << all_messages(none.diagnostics());
  EXPECT_TRUE(none->soft_obstacles.empty());
  EXPECT_EQ(none->planner.soft_obstacles, SoftObstaclePolicy::kCost);
  EXPECT_EQ(none->planner.soft_cost, 1.0);

  const Result<Scene> r = load(kHead + R"(soft_obstacles:
  - {name: blob, position: [2, 0, 0]}
)");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_EQ(r->soft_obstacles.size(), 1u);
  const SoftObstacle& o = r->soft_obstacles[0];
  const BodySettings defaults;
  EXPECT_EQ(o.name, "blob");
  EXPECT_EQ(o.body.position, (Vec3{2, 0, 0}));
  EXPECT_EQ(o.body.velocity, Vec3{});
  EXPECT_EQ(o.body.mesh_kind, BodyMeshKind::kIcosphere);
  EXPECT_EQ(o.body.mesh.vertices.size(), icosphere_vertex_count(defaults.subdivision_level));
  EXPECT_NEAR(norm(vertex_centroid(o.body.mesh.vertices)), 0.0, 1e-12);
  EXPECT_EQ(o.body.mass, defaults.mass);
  EXPECT_EQ(o.body.stiffness, defaults.stiffness);
  EXPECT_EQ(o.body.damping, defaults.damping);
  EXPECT_EQ(o.body.bending_stiffness, defaults.bending_stiffness);
  EXPECT_EQ(o.body.gas_amount, defaults.gas_amount);
  EXPECT_EQ(o.body.volume_method, defaults.volume_method);
  EXPECT_EQ(o.body.pressure_distribution, defaults.pressure_distribution);
  EXPECT_EQ(o.body.friction, defaults.friction);
  EXPECT_EQ(o.body.restitution, defaults.restitution);
  EXPECT_EQ(o.rotation_deg, Vec3{});
  EXPECT_EQ(o.rotation * Vec3(1, 2, 3), (Vec3{1, 2, 3}));
  EXPECT_TRUE(o.anchors.empty());
  EXPECT_FALSE(o.limits.max_spring_strain.has_value());
  EXPECT_FALSE(o.limits.min_volume_ratio.has_value());
  // The item's place in the file: line 5, the `{` of the flow map.
  EXPECT_EQ(o.location.file, "soft.yaml");
  EXPECT_EQ(o.location.line, 5);
  EXPECT_EQ(o.location.column, 5);
}

// Every `body` key reads the same under soft_obstacles[i] (one reader fills both).
TEST(SoftObstacles, EveryBodyKeyReadsAsInTheBody) {
  const std::string keys = R"(mesh: {type: ellipsoid, level: 1, radii: [0.3, 0.2, 0.1]}
    mass: 2.5
    stiffness: 750
    damping: 0.2
    bending_stiffness: 12
    gas_amount: 4
    volume_method: ellipsoid
    pressure_distribution: valence
    friction: 0.8
    restitution: 0.3
)";
  const Result<Scene> r = load(R"(softplan: 1
world: {bounds: {min: [-4, -4, -4], max: [4, 4, 4]}}
body:
    )" + keys + R"(soft_obstacles:
  - name: twin
    position: [2, 0, 0]
    )" + keys);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const BodySettings& body = r->body;
  const BodySettings& soft = r->soft_obstacles.at(0).body;
  EXPECT_EQ(body.mass, 2.5);
  EXPECT_EQ(body.volume_method, VolumeMethod::kBoundingEllipsoid);
  EXPECT_EQ(soft.mesh_kind, body.mesh_kind);
  EXPECT_EQ(soft.subdivision_level, body.subdivision_level);
  EXPECT_EQ(soft.radii, body.radii);
  EXPECT_EQ(soft.mesh.vertices, body.mesh.vertices);
  EXPECT_EQ(soft.mesh.faces, body.mesh.faces);
  EXPECT_EQ(soft.mass, body.mass);
  EXPECT_EQ(soft.stiffness, body.stiffness);
  EXPECT_EQ(soft.damping, body.damping);
  EXPECT_EQ(soft.bending_stiffness, body.bending_stiffness);
  EXPECT_EQ(soft.gas_amount, body.gas_amount);
  EXPECT_EQ(soft.volume_method, body.volume_method);
  EXPECT_EQ(soft.pressure_distribution, body.pressure_distribution);
  EXPECT_EQ(soft.friction, body.friction);
  EXPECT_EQ(soft.restitution, body.restitution);
}

// The same bad value gives the same message under `body` and under a soft obstacle, and the
// body's own messages (misplaced mesh keys, unknown mesh types) are what they were.
TEST(SoftObstacles, TheSharedReaderKeepsTheBodysMessages) {
  const Diagnostic body_mass = only_error("softplan: 1\nbody: {mass: -1}\n");
  EXPECT_EQ(body_mass.key, "body.mass");
  EXPECT_EQ(body_mass.message, "expected a number > 0, got -1");
  const Diagnostic soft_mass =
      only_error(kHead + "soft_obstacles: [{name: a, position: [2, 0, 0], mass: -1}]\n");
  EXPECT_EQ(soft_mass.key, "soft_obstacles[0].mass");
  EXPECT_EQ(soft_mass.message, body_mass.message);

  const Diagnostic misplaced = only_error("softplan: 1\nbody: {radius: 1}\n");
  EXPECT_EQ(misplaced.message,
            "key `radius` belongs in the `body.mesh` map (`mesh: {type: icosphere, level: 3, "
            "radius: 0.5}`)");
  const Diagnostic soft_misplaced =
      only_error(kHead + "soft_obstacles: [{name: a, position: [2, 0, 0], size: [1, 1]}]\n");
  EXPECT_EQ(soft_misplaced.key, "soft_obstacles[0].size");
  EXPECT_NE(soft_misplaced.message.find("belongs in the item's `mesh` map"), std::string::npos);

  const Diagnostic unknown_type = only_error("softplan: 1\nbody: {mesh: {type: cube}}\n");
  EXPECT_EQ(
      unknown_type.message,
      "expected one of icosphere, ellipsoid, obj, file, tet_file, tet_box, tet_ball, got cube");
  const Diagnostic soft_type =
      only_error(kHead + "soft_obstacles: [{name: a, position: [2, 0, 0], mesh: {type: cube}}]\n");
  EXPECT_EQ(soft_type.message, "expected one of icosphere, ellipsoid, obj, file, sheet, got cube");

  const Diagnostic wrong_key =
      only_error("softplan: 1\nbody: {mesh: {type: icosphere, radii: [1, 1, 1]}}\n");
  EXPECT_EQ(wrong_key.message,
            "key `radii` does not apply to mesh type icosphere (its keys: type, level, radius)");
}

TEST(SoftObstacles, ASheetIsForSoftObstaclesOnly) {
  expect_error("softplan: 1\nbody:\n  mesh: {type: sheet, size: [1, 1]}\n", "body.mesh.type", 3, 16,
               "mesh type `sheet` is for soft obstacles only");
}

TEST(SoftObstacles, UnknownKeysGetSuggestions) {
  expect_error(kHead + "soft_obstacles:\n  - {name: a, position: [2, 0, 0], stifness: 3}\n",
               "soft_obstacles[0].stifness", 5, 36, "did you mean `stiffness`?");
  expect_error(kHead + "soft_obstacles:\n  - {name: a, position: [2, 0, 0], ancors: []}\n",
               "soft_obstacles[0].ancors", 5, 36, "did you mean `anchors`?");
  expect_error(kHead +
                   "soft_obstacles:\n  - name: a\n    position: [2, 0, 0]\n"
                   "    limits: {max_strain: 0.1}\n",
               "soft_obstacles[0].limits.max_strain", 7, 14,
               "allowed keys: max_spring_strain, min_volume_ratio");
  expect_error(kHead +
                   "soft_obstacles:\n  - name: a\n    position: [2, 0, 0]\n"
                   "    anchors: [{min: [0, 0, 0], max: [1, 1, 1], maxs: 1}]\n",
               "soft_obstacles[0].anchors[0].maxs", 7, 48, "did you mean `max`?");
  expect_error(kHead + "soft_obstacle: []\n", "soft_obstacle", 4, 1,
               "did you mean `soft_obstacles`?");
}

TEST(SoftObstacles, NameAndPositionAreRequired) {
  expect_error(kHead + "soft_obstacles:\n  - {position: [2, 0, 0]}\n", "soft_obstacles[0].name", 5,
               5, "missing required key `name`");
  expect_error(kHead + "soft_obstacles:\n  - {name: a}\n", "soft_obstacles[0].position", 5, 5,
               "missing required key `position`");
  expect_error(kHead + "soft_obstacles: {name: a}\n", "soft_obstacles", 4, 17,
               "expected a list of soft obstacles");
}

// --- names -------------------------------------------------------------------------------------

TEST(SoftObstacles, NamesAreUniqueAmongRigidAndSoftObstacles) {
  expect_error(kHead + R"(obstacles:
  - {type: sphere, name: rock, center: [0, -3, 0], radius: 0.5}
soft_obstacles:
  - {name: rock, position: [2, 0, 0]}
)",
               "soft_obstacles[0].name", 7, 12,
               "duplicate obstacle name `rock` (also obstacles[0]): names are unique among rigid "
               "and soft obstacles");
  expect_error(kHead + R"(soft_obstacles:
  - {name: pad, position: [2, 0, 0]}
  - {name: pad, position: [-2, 0, 0]}
)",
               "soft_obstacles[1].name", 6, 12,
               "duplicate obstacle name `pad` (also soft_obstacles[0])");
  // An unnamed rigid obstacle is named by its place: a soft obstacle may not take it.
  expect_error(kHead + R"(obstacles:
  - {type: sphere, center: [0, -3, 0], radius: 0.5}
soft_obstacles:
  - {name: "obstacles[0]", position: [2, 0, 0]}
)",
               "soft_obstacles[0].name", 7, 12, "duplicate obstacle name `obstacles[0]`");
}

// --- rotation, anchors, limits -----------------------------------------------------------------

TEST(SoftObstacles, RotationTurnsTheRestMeshAboutItsCentroid) {
  const Result<Scene> r = load(kHead + R"(soft_obstacles:
  - name: slab
    mesh: {type: ellipsoid, level: 1, radii: [0.6, 0.2, 0.1]}
    position: [2, 1, 0]
    rotation_deg: [0, 0, 90]
)");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const SoftObstacle& o = r->soft_obstacles.at(0);
  EXPECT_EQ(o.rotation_deg, (Vec3{0, 0, 90}));
  const Mat3 expected = rotation_from_euler_deg({0, 0, 90});
  const Vec3 probe{0.3, -0.7, 1.1};
  EXPECT_EQ(o.rotation * probe, expected * probe);
  // The long axis (x at rest) now lies along y, centred at the position.
  const Aabb box = bounding_box(placed_rest_mesh(o).vertices);
  EXPECT_NEAR(box.max.y - box.min.y, 1.2, 1e-9);
  EXPECT_NEAR(box.max.x - box.min.x, 0.4, 1e-9);
  EXPECT_NEAR(norm(vertex_centroid(placed_rest_mesh(o).vertices) - Vec3{2, 1, 0}), 0.0, 1e-12);
}

TEST(SoftObstacles, AnchorsAndLimitsAreRead) {
  const Result<Scene> r = load(kHead + R"(soft_obstacles:
  - name: curtain
    mesh: {type: sheet, size: [2, 1], resolution: 4}
    position: [2, 0, 0]
    rotation_deg: [0, 90, 0]
    anchors:
      - {min: [1.9, 0.45, -1.1], max: [2.1, 0.55, 1.1]}
      - {min: [1.9, -0.55, -1.1], max: [2.1, -0.45, -0.9]}
    limits: {max_spring_strain: 0.2}
  - name: cushion
    position: [-2, 0, 0]
    limits: {max_spring_strain: 0.3, min_volume_ratio: 0.5}
)");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const SoftObstacle& cushion = r->soft_obstacles.at(1);
  EXPECT_EQ(cushion.limits.max_spring_strain, 0.3);
  EXPECT_EQ(cushion.limits.min_volume_ratio, 0.5);
  const SoftObstacle& o = r->soft_obstacles.at(0);
  ASSERT_EQ(o.anchors.size(), 2u);
  EXPECT_EQ(o.anchors[0].min, (Vec3{1.9, 0.45, -1.1}));
  EXPECT_EQ(o.anchors[1].max, (Vec3{2.1, -0.45, -0.9}));
  EXPECT_EQ(o.limits.max_spring_strain, 0.2);
  EXPECT_FALSE(o.limits.min_volume_ratio.has_value());
  // The top row of the turned sheet (5 nodes, now along z) and one bottom corner.
  const std::vector<std::uint8_t> pinned = anchored_nodes(placed_rest_mesh(o).vertices, o.anchors);
  EXPECT_EQ(std::count(pinned.begin(), pinned.end(), 1), 6);
}

TEST(SoftObstacles, AnAnchorThatPinsNothingIsALocatedError) {
  expect_error(kHead + R"(soft_obstacles:
  - name: blob
    position: [2, 0, 0]
    anchors:
      - {min: [1.5, -1, -1], max: [2.5, -0.45, 1]}
      - {min: [0, 3, 0], max: [1, 3.5, 1]}
)",
               "soft_obstacles[0].anchors[1]", 9, 9,
               "the anchor box [[0, 3, 0], [1, 3.5, 1]] pins no node of soft obstacle `blob` (its "
               "rest nodes span [[1.5");
}

TEST(SoftObstacles, AnchorBoxesMustNotBeInverted) {
  expect_error(kHead + R"(soft_obstacles:
  - name: blob
    position: [2, 0, 0]
    anchors: [{min: [1, 0, 0], max: [3, -1, 0]}]
)",
               "soft_obstacles[0].anchors[0].max", 7, 37,
               "max [3, -1, 0] must be >= min [1, 0, 0] on every axis");
  expect_error(kHead +
                   "soft_obstacles: [{name: a, position: [2, 0, 0], anchors: {min: [0, 0, "
                   "0]}}]\n",
               "soft_obstacles[0].anchors", 4, 58, "expected a list of boxes");
}

TEST(SoftObstacles, LimitsOutOfRangeAreLocatedErrors) {
  const std::string item = kHead + "soft_obstacles:\n  - name: a\n    position: [2, 0, 0]\n";
  expect_error(item + "    limits: {max_spring_strain: 0}\n",
               "soft_obstacles[0].limits.max_spring_strain", 7, 33, "expected a number > 0, got 0");
  expect_error(item + "    limits: {min_volume_ratio: 1}\n",
               "soft_obstacles[0].limits.min_volume_ratio", 7, 32,
               "expected a number in (0, 1), got 1");
  expect_error(item + "    limits: {min_volume_ratio: 0}\n",
               "soft_obstacles[0].limits.min_volume_ratio", 7, 32,
               "expected a number in (0, 1), got 0");
  expect_error(item + "    limits: {max_spring_strain: -0.5}\n",
               "soft_obstacles[0].limits.max_spring_strain", 7, 33, "got -0.5");
}

// --- the sheet ---------------------------------------------------------------------------------

TEST(SoftObstacles, SheetKeysDefaultsAndItsGas) {
  const Result<Scene> r = load(kHead + R"(soft_obstacles:
  - {name: cloth, position: [2, 0, 0], mesh: {type: sheet}}
  - {name: cloth2, position: [-2, 0, 0], mesh: {type: sheet, size: [0.5, 2], resolution: 3}, gas_amount: 0}
)");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const BodySettings& a = r->soft_obstacles.at(0).body;
  EXPECT_EQ(a.mesh_kind, BodyMeshKind::kSheet);
  EXPECT_EQ(a.sheet_width, 1.0);
  EXPECT_EQ(a.sheet_height, 1.0);
  EXPECT_EQ(a.sheet_resolution, 8);
  EXPECT_EQ(a.mesh.vertices.size(), 81u);
  EXPECT_EQ(a.mesh.faces.size(), 128u);
  // A sheet holds no gas: its default gas_amount is 0, not the body's 10.
  EXPECT_EQ(a.gas_amount, 0.0);
  const BodySettings& b = r->soft_obstacles.at(1).body;
  EXPECT_EQ(b.sheet_width, 0.5);
  EXPECT_EQ(b.sheet_height, 2.0);
  EXPECT_EQ(b.sheet_resolution, 3);
  EXPECT_EQ(b.mesh.vertices.size(), 16u);
  EXPECT_NEAR(surface_area(b.mesh), 1.0, 1e-12);
}

TEST(SoftObstacles, SheetErrors) {
  const std::string item = kHead + "soft_obstacles:\n  - name: c\n    position: [2, 0, 0]\n";
  expect_error(item + "    mesh: {type: sheet}\n    gas_amount: 3\n",
               "soft_obstacles[0].gas_amount", 8, 17,
               "a sheet is an open mesh and holds no gas: mesh type sheet needs gas_amount 0");
  expect_error(item + "    mesh: {type: sheet, resolution: 0}\n",
               "soft_obstacles[0].mesh.resolution", 7, 37,
               "expected an integer in [1, 256], got 0");
  expect_error(item + "    mesh: {type: sheet, resolution: 257}\n",
               "soft_obstacles[0].mesh.resolution", 7, 37, "got 257");
  expect_error(item + "    mesh: {type: sheet, size: [1, 0]}\n", "soft_obstacles[0].mesh.size[1]",
               7, 35, "expected a finite number > 0, got 0");
  expect_error(item + "    mesh: {type: sheet, size: [1, 1, 1]}\n", "soft_obstacles[0].mesh.size",
               7, 31, "expected a list of 2 numbers [width, height]");
  expect_error(item + "    mesh: {type: sheet}\n    limits: {min_volume_ratio: 0.5}\n",
               "soft_obstacles[0].limits.min_volume_ratio", 8, 32,
               "a sheet encloses no volume, so min_volume_ratio cannot apply to it");
  expect_error(item + "    mesh: {type: sheet, radius: 1}\n", "soft_obstacles[0].mesh.radius", 7,
               25, "does not apply to mesh type sheet (its keys: type, size, resolution)");
}

// --- placement ---------------------------------------------------------------------------------

TEST(SoftObstacles, OutsideTheBoundsIsALocatedError) {
  expect_error(kHead + "soft_obstacles:\n  - {name: far, position: [3.8, 0, 0]}\n",
               "soft_obstacles[0].position", 5, 27,
               "soft obstacle `far` at [3.8, 0, 0] spans [[3.3");
}

TEST(SoftObstacles, OverlappingTheBodyAtItsStartIsALocatedError) {
  // The body (radius 0.25) starts at task.start; the blob (radius 0.5) holds it whole.
  const std::string task = R"(softplan: 1
world: {bounds: {min: [-4, -4, -4], max: [4, 4, 4]}}
task: {start: [0, 0, 0], goal: [3, 0, 0]}
body: {mesh: {type: icosphere, level: 2, radius: 0.25}}
soft_obstacles:
)";
  const Diagnostic inside = only_error(task + "  - {name: blob, position: [0.1, 0, 0]}\n");
  EXPECT_EQ(inside.key, "soft_obstacles[0].position");
  EXPECT_EQ(inside.where.line, 6);
  EXPECT_NE(inside.message.find("soft obstacle `blob` overlaps the body at its start (task.start "
                                "[0, 0, 0]): node 0 of the body at"),
            std::string::npos)
      << inside.message;
  EXPECT_NE(inside.message.find("is inside soft obstacle `blob`"), std::string::npos);
  // Surfaces closer than the contact margin, not touching.
  const Diagnostic near =
      only_error(task +
                 "  - {name: blob, position: [0.7525, 0, 0], mesh: {level: 4}}\n"
                 "simulation: {contact_margin: 0.01}\n");
  EXPECT_NE(near.message.find("m of "), std::string::npos) << near.message;
  EXPECT_NE(near.message.find("(simulation.contact_margin 0.01 m)"), std::string::npos);
  // The same place with a smaller margin is clear.
  const Result<Scene> clear = load(task +
                                   "  - {name: blob, position: [0.7525, 0, 0], mesh: {level: 4}}\n"
                                   "simulation: {contact_margin: 0.0001}\n");
  EXPECT_TRUE(clear.ok()) << all_messages(clear.diagnostics());
}

TEST(SoftObstacles, ASheetThroughTheBodyOverlapsIt) {
  // A coarse sheet through the body's middle: no sheet node is near the body (the body sits in
  // the middle of one quad), but the sheet crosses the body's surface.
  const std::string head = R"(softplan: 1
world: {bounds: {min: [-4, -4, -4], max: [4, 4, 4]}}
body: {mesh: {type: icosphere, level: 2, radius: 0.25}}
soft_obstacles:
)";
  const Diagnostic crossing =
      only_error(head +
                 "  - {name: curtain, position: [0, 0, 0.05], mesh: {type: sheet, size: [3, 3], "
                 "resolution: 1}}\n");
  EXPECT_EQ(crossing.key, "soft_obstacles[0].position");
  EXPECT_NE(crossing.message.find("soft obstacle `curtain` overlaps the body at its start "
                                  "(body.position [0, 0, 0])"),
            std::string::npos)
      << crossing.message;
  // A sheet wholly inside the body: its nodes are inside the body's volume.
  const Diagnostic within = only_error(
      head + "  - {name: patch, position: [0, 0, 0], mesh: {type: sheet, size: [0.1, 0.1]}}\n");
  EXPECT_NE(within.message.find("of soft obstacle `patch` at"), std::string::npos)
      << within.message;
  EXPECT_NE(within.message.find("is inside the body"), std::string::npos) << within.message;
  // Beside the body, further than the margin: fine.
  const Result<Scene> beside = load(
      head + "  - {name: curtain, position: [0, 0, 0.3], mesh: {type: sheet, size: [3, 3]}}\n");
  EXPECT_TRUE(beside.ok()) << all_messages(beside.diagnostics());
}

// The planner may cross a soft obstacle at a cost, and end in one: a goal inside a soft
// obstacle is no error (a goal inside a rigid one is).
TEST(SoftObstacles, AGoalInsideASoftObstacleIsAllowed) {
  const Result<Scene> r = load(R"(softplan: 1
world: {bounds: {min: [-4, -4, -4], max: [4, 4, 4]}}
task: {start: [-2, 0, 0], goal: [2, 0, 0]}
body: {mesh: {type: icosphere, level: 2, radius: 0.25}}
soft_obstacles:
  - {name: organ, position: [2, 0, 0], mesh: {radius: 0.8}}
)");
  EXPECT_TRUE(r.ok()) << all_messages(r.diagnostics());
}

// --- planner -----------------------------------------------------------------------------------

TEST(SoftObstacles, PlannerSoftKeys) {
  const Result<Scene> r = load("softplan: 1\nplanner: {soft_cost: 2.5, soft_obstacles: avoid}\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->planner.soft_cost, 2.5);
  EXPECT_EQ(r->planner.soft_obstacles, SoftObstaclePolicy::kAvoid);
  // soft_cost means nothing when soft obstacles are avoided: a notice says so.
  ASSERT_EQ(r.diagnostics().size(), 1u) << all_messages(r.diagnostics());
  EXPECT_EQ(r.diagnostics()[0].severity, Severity::kNotice);
  EXPECT_EQ(r.diagnostics()[0].key, "planner.soft_cost");
  const Result<Scene> zero = load("softplan: 1\nplanner: {soft_cost: 0, soft_obstacles: cost}\n");
  ASSERT_TRUE(zero.ok());
  EXPECT_TRUE(zero.diagnostics().empty());
  EXPECT_EQ(zero->planner.soft_cost, 0.0);
  expect_error("softplan: 1\nplanner: {soft_cost: -1}\n", "planner.soft_cost", 2, 22,
               "expected a number >= 0, got -1");
  expect_error("softplan: 1\nplanner: {soft_obstacles: ignore}\n", "planner.soft_obstacles", 2, 27,
               "expected one of cost, avoid, got ignore");
}

// --- limits of one scene -----------------------------------------------------------------------

TEST(SoftObstacles, AliasesOverTheNodeLimitAreRefused) {
  // Sixteen 256 x 256 sheets (66 049 nodes each) pass 2^20 nodes: refused at the item that does.
  std::string text = kHead +
                     "soft_obstacles:\n  - &big {name: b0, position: [2, 0, 0], mesh: "
                     "{type: sheet, resolution: 256}}\n";
  for (int i = 1; i < 16; ++i) text += "  - *big\n";
  const Result<Scene> r = load(text);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(
      all_messages(r.diagnostics())
          .find("soft_obstacles[15]: the soft obstacles' meshes hold more than 1048576 nodes"),
      std::string::npos)
      << all_messages(r.diagnostics());
  EXPECT_EQ(all_messages(r.diagnostics()).find("soft_obstacles[14]: the soft"), std::string::npos);
}

}  // namespace
}  // namespace softplan
