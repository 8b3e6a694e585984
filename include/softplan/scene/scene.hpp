#pragma once
/// @file
/// The in-memory scene: everything one YAML file (`softplan: 1`) describes. SI units throughout:
/// metres, seconds, kilograms, newtons, pascals; angles in the file are degrees. Every field has
/// the default documented in docs/scene-format.md. Produced by load_scene (scene_loader.hpp); plain
/// data, no YAML types.

#include <optional>
#include <string>
#include <vector>

#include "softplan/base/diagnostic.hpp"
#include "softplan/geometry/mat3.hpp"
#include "softplan/geometry/mesh_parts.hpp"
#include "softplan/geometry/tet_mesh.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/geometry/vec3.hpp"
#include "softplan/scene/obstacle_motion.hpp"

namespace softplan {

/// The scene file's `world` map: the bounds and gravity.
struct WorldSettings {
  Aabb bounds{{-5, -5, -5}, {5, 5, 5}};  ///< m; the planner samples inside, the body must start
                                         ///< inside (world.bounds; max > min, within ±1e9 m)
  Vec3 gravity{0.0, -9.81, 0.0};         ///< m/s², world.gravity: the gravitational acceleration
};

/// An obstacle's shape: `obstacles[i].type` (`plane`, `box`, `sphere`, `mesh`).
enum class ObstacleKind { kPlane, kBox, kSphere, kMesh };
/// @var ObstacleKind::kPlane
/// `type: plane`: a solid half-space (normal, offset); cannot move.
//
/// @var ObstacleKind::kBox
/// `type: box`: a rotated box (center, half_extents, rotation).
//
/// @var ObstacleKind::kSphere
/// `type: sphere`: a ball (center, radius).
//
/// @var ObstacleKind::kMesh
/// `type: mesh`: triangles from a mesh file, repaired and split into solids and sheets.

/// One element of the scene's `obstacles` list: a rigid obstacle; only the fields of its kind
/// are used.
struct Obstacle {
  ObstacleKind kind = ObstacleKind::kBox;  ///< obstacles[i].type (required in the file)
  std::string name;                        ///< from the file, or "obstacles[i]"
  double friction = 0.5;  ///< Coulomb coefficient; a contact uses the product with the body's
                          ///< (body.friction); obstacles[i].friction, ≥ 0
  /// @name kPlane
  /// kPlane: the half-space dot(normal, x) < offset is solid; normal is unit length.
  /// @{
  Vec3 normal{0, 1, 0};  ///< `normal`, pointing out of the solid, normalised on load (required)
  double offset = 0.0;   ///< m, `offset` (or n̂·`point`): signed distance of the plane from 0
  /// @}
  /// @name kBox
  /// kBox: centre, half extents, rotation (box frame -> world).
  /// @{
  Vec3 center;                       ///< m, `center` (boxes and spheres; required)
  Vec3 half_extents{0.5, 0.5, 0.5};  ///< m, `half_extents`: half the edge lengths, all > 0
  Mat3 rotation;                     ///< box frame -> world, from `rotation_deg` (degrees)
  /// @}
  /// kSphere: centre (above) and radius.
  double radius = 0.5;  ///< m, `radius` > 0 (required)
  /// @name kMesh
  /// kMesh: the triangles in world coordinates (already transformed and repaired, faces grouped
  /// by part), the source path, how sides are treated (`sides`), the parts and what was repaired.
  /// @{
  std::string mesh_path;  ///< `path`, resolved relative to the scene file
  TriMesh mesh;           ///< world-space triangles, R·(scale·x_file) + translation, repaired
  MeshSides sides = MeshSides::kAuto;  ///< `sides`: auto, solid or two_sided
  std::vector<MeshPart> mesh_parts;    ///< the connected parts (face ranges), each solid or not
  RepairSummary mesh_repairs;          ///< what the loader repaired (reported as a notice)
  /// @}
  /// Boxes, spheres and meshes: a prescribed translation over time (obstacle_motion.hpp). A moving
  /// obstacle is left out of ObstacleField (the static obstacles) and handled by MovingObstacles.
  ObstacleMotion motion;
};

/// Where the body's rest mesh comes from: `body.mesh.type`.
enum class BodyMeshKind {
  kIcosphere,
  kEllipsoid,
  kObj,
  kFile,
  kSheet,
  kTetFile,
  kTetBox,
  kTetBall
};
/// @var BodyMeshKind::kIcosphere
/// `icosphere` (default): a subdivided icosahedron of 10·4^level + 2 nodes.
//
/// @var BodyMeshKind::kEllipsoid
/// `ellipsoid`: an icosphere scaled to the semi-axes `radii`.
//
/// @var BodyMeshKind::kObj
/// `obj`: the same as kFile, the older name, kept for existing scenes.
//
/// @var BodyMeshKind::kFile
/// `file`: a mesh file in any supported format, scaled uniformly.
//
/// @var BodyMeshKind::kSheet
/// `sheet` (soft obstacles only, with gas_amount 0): an open rectangle `size` [w, h] in the local
/// x–y plane, `resolution` × `resolution` quads of two triangles each (a cloth, a curtain).
//
/// @var BodyMeshKind::kTetFile
/// `tet_file`: a tet mesh file (.node/.ele, .msh, .vtk, .vtu): a volumetric body
/// (docs/tet-meshes.md).
//
/// @var BodyMeshKind::kTetBox
/// `tet_box`: a box of tets, `size`, `resolution` cells along its longest side (volumetric).
//
/// @var BodyMeshKind::kTetBall
/// `tet_ball`: a ball of tets, `radius`, refined by `level` (volumetric).
//
/// How the body's volume V is computed: `body.volume_method`.
enum class VolumeMethod { kExact, kBoundingEllipsoid };
/// @var VolumeMethod::kExact
/// `exact` (default): the divergence-theorem volume of the mesh.
//
/// @var VolumeMethod::kBoundingEllipsoid
/// `ellipsoid`: the cheap bounding-box ellipsoid of the original report (blind to dents).
//
/// How a face's pressure force reaches its nodes: `body.pressure_distribution`.
enum class PressureDistribution { kThirds, kValence };
/// @var PressureDistribution::kThirds
/// `thirds` (default): a third to each vertex (conserves momentum).
//
/// @var PressureDistribution::kValence
/// `valence`: by vertex valence, the original report's rule (does not conserve momentum).

/// The constitutive law of a volumetric body's tetrahedra: `body.material.model`.
enum class ElasticModel { kCorotated, kNeoHookean };
/// @var ElasticModel::kCorotated
/// `corotated` (default): linear elasticity in each element's rotated frame (Müller & Gross 2004).
//
/// @var ElasticModel::kNeoHookean
/// `neo_hookean`: stable Neo-Hookean (Smith, de Goes & Kim 2018), defined through inversion.

/// A volumetric body's `body.material`; its mass comes from the density.
struct MaterialSettings {
  ElasticModel model = ElasticModel::kCorotated;  ///< body.material.model
  double youngs_modulus = 1e5;                    ///< E, Pa, > 0
  double poisson_ratio = 0.3;                     ///< ν, in [0, 0.5)
  double density = 1000.0;                        ///< ρ, kg/m³, > 0
  double damping = 0.0;  ///< s, ≥ 0: Kelvin–Voigt time (stress of the strain rate); 0 = none
};

/// The scene file's `body` map: a pressurised surface (springs and gas) or a volumetric body.
struct BodySettings {
  BodyMeshKind mesh_kind = BodyMeshKind::kIcosphere;  ///< body.mesh.type
  int subdivision_level = 3;  ///< icosphere / ellipsoid: body.mesh.level, in [0, 8]
  double radius = 0.5;        ///< icosphere, m: body.mesh.radius, > 0
  Vec3 radii{0.5, 0.5, 0.5};  ///< ellipsoid, m: body.mesh.radii, the semi-axes, all > 0
  std::string mesh_path;      ///< obj / file (resolved relative to the scene file): body.mesh.path
  double mesh_scale = 1.0;    ///< obj / file: body.mesh.scale, uniform, > 0
  double sheet_width = 1.0;   ///< sheet, m: size[0], along local x, > 0
  double sheet_height = 1.0;  ///< sheet, m: size[1], along local y, > 0
  int sheet_resolution = 8;   ///< sheet: quads along each side, in [1, 256]
  Vec3 tet_size{1.0, 1.0, 1.0};  ///< tet_box, m: body.mesh.size, all > 0
  int tet_resolution = 4;        ///< tet_box: body.mesh.resolution, cells along the longest side
  int tet_level = 2;             ///< tet_ball: body.mesh.level, the refinement
  TriMesh mesh;      ///< the rest surface, centred at the vertex centroid (tet_mesh's boundary)
  TetMesh tet_mesh;  ///< a volumetric body's rest tets over mesh's vertices; empty otherwise
  std::optional<MaterialSettings> material;  ///< `body.material`: set for volumetric bodies only
  Vec3 position;                   ///< initial centroid, m (task.start when there is a task)
  Vec3 velocity;                   ///< initial velocity of every node, m/s
  double mass = 1.0;               ///< total, kg, spread evenly over the nodes
  double stiffness = 1000.0;       ///< structural spring constant, N/m
  double damping = 0.05;           ///< spring damping along the axis, N·s/m
  double bending_stiffness = 0.0;  ///< N/m; 0 = no bending springs
  double gas_amount = 10.0;        ///< nRT, J (= Pa·m³): P = nRT / V
  VolumeMethod volume_method = VolumeMethod::kExact;  ///< body.volume_method: exact or ellipsoid
  /// body.pressure_distribution: thirds or valence.
  PressureDistribution pressure_distribution = PressureDistribution::kThirds;
  double friction = 0.5;     ///< Coulomb coefficient
  double restitution = 0.0;  ///< normal velocity kept after a contact, [0, 1]
};

/// One box of a soft obstacle's `anchors` list, in world coordinates: rest nodes inside it
/// (min ≤ x ≤ max on every axis) are pinned in place.
struct AnchorBox {
  Vec3 min;  ///< m, `min`
  Vec3 max;  ///< m, `max` (≥ min on every axis)
};

/// A soft obstacle's `limits`: the damage it may take. An unset limit cannot be broken (no
/// `limits` at all: the obstacle cannot be damaged).
struct SoftObstacleLimits {
  std::optional<double> max_spring_strain;  ///< (L − L0)/L0 above this breaks the segment, > 0
  std::optional<double> min_volume_ratio;   ///< V/V0 below this breaks the segment, in (0, 1)
};

/// One element of the scene's `soft_obstacles` list: a soft body simulated with the robot (every
/// key of `body`), placed at `position`, turned by `rotation_deg` about its rest centroid, pinned
/// by `anchors` and judged by `limits`.
struct SoftObstacle {
  std::string name;   ///< `name`, required, unique among all obstacles (rigid and soft)
  BodySettings body;  ///< every `body` key; body.mesh is the rest mesh centred at the origin,
                      ///< body.position the placed centroid (`position`), velocity zero
  Vec3 rotation_deg;  ///< degrees, `rotation_deg` (x, then y, then z), default 0
  Mat3 rotation;      ///< from rotation_deg: rest frame -> world, about the centroid
  std::vector<AnchorBox> anchors;  ///< `anchors`, world coordinates; empty: nothing pinned
  SoftObstacleLimits limits;       ///< `limits`; unset: the obstacle cannot be damaged
  SourceLocation location;         ///< where the item starts in the file (located errors)
};

/// What must come within task.goal_tolerance of the goal: `task.goal_test`.
enum class GoalTest { kCentroid, kAnyNode };
/// @var GoalTest::kCentroid
/// `centroid` (default): the body's vertex centroid.
//
/// @var GoalTest::kAnyNode
/// `any_node`: any one node.

/// `task.goal_region`: a box or sphere the whole body (every node) must end inside.
enum class GoalRegionKind { kNone, kBox, kSphere };
/// @var GoalRegionKind::kNone
/// No goal_region: the point test (goal_tolerance, goal_test) alone.
//
/// @var GoalRegionKind::kBox
/// `type: box`: an axis-aligned box (center, half_extents).
//
/// @var GoalRegionKind::kSphere
/// `type: sphere`: a ball (center, radius).
//
/// The `task.goal_region` map: a region every node must end inside, instead of the point test.
struct GoalRegion {
  GoalRegionKind kind = GoalRegionKind::kNone;  ///< goal_region.type; kNone: no region
  Vec3 center;                                  ///< m, goal_region.center (required)
  Vec3 half_extents{0.5, 0.5, 0.5};             ///< kBox, m (axis-aligned)
  double radius = 0.5;                          ///< kSphere, m (goal_region.radius > 0)
};

/// `task.goal_orientation`: a body axis (in the rest mesh's frame) that must point along a world
/// direction at the goal, within a tolerance. The body's rotation is the best-fit rotation of its
/// nodes onto the rest mesh (body_rotation, geometry/measures.hpp). `symmetric`: the axis and its
/// opposite count the same (an ellipsoid has no front).
struct GoalOrientation {
  bool enabled = false;         ///< whether the task has a goal_orientation map (false: no test)
  Vec3 body_axis{1, 0, 0};      ///< unit, rest frame
                                ///< (goal_orientation.body_axis, normalised; required)
  Vec3 direction{1, 0, 0};      ///< unit, world
                                ///< (goal_orientation.direction body_axis must point along)
  double tolerance_deg = 15.0;  ///< degrees, the largest angle off `direction`, in (0, 180]
  bool symmetric = true;        ///< whether body_axis and its opposite count the same
};

/// The scene file's `task` map: where the body starts and where it must get to.
struct TaskSettings {
  Vec3 start;                   ///< m, task.start: the initial body centroid (required)
  Vec3 goal;                    ///< with a goal_region and no `goal` key: the region's centre
                                ///< (m, task.goal; inside world.bounds, not inside an obstacle)
  double goal_tolerance = 0.1;  ///< m
                                ///< (task.goal_tolerance > 0: the goal is reached within it)
  GoalTest goal_test = GoalTest::kCentroid;  ///< task.goal_test: centroid or any_node
  GoalRegion goal_region;                    ///< kind kNone: the goal test above alone
  GoalOrientation goal_orientation;          ///< task.goal_orientation; enabled false: none
};

/// The built-in planners' ids; what each one is (kinodynamic, multi-query, ...) is its entry in
/// the planner registry, which may also hold a caller's planners under ids past these.
enum class PlannerKind { kPrm, kLazyPrm, kPrmStar, kRrtConnect, kKinodynamicRrt, kSst, kKpiece };
/// @var PlannerKind::kPrm
/// `prm` (default): OMPL's PRM roadmap for the point robot.
//
/// @var PlannerKind::kLazyPrm
/// `lazy_prm`: OMPL's LazyPRM (edges checked only when a path uses them).
//
/// @var PlannerKind::kPrmStar
/// `prm_star`: OMPL's PRM* (chooses its own k_nearest).
//
/// @var PlannerKind::kRrtConnect
/// `rrt_connect`: OMPL's RRTConnect, one bidirectional tree per query.
//
/// @var PlannerKind::kKinodynamicRrt
/// `kinodynamic_rrt`: OMPL's control-space RRT with the simulator in the loop.
//
/// @var PlannerKind::kSst
/// `sst`: OMPL's SST (stable sparse RRT) with the simulator in the loop.
//
/// @var PlannerKind::kKpiece
/// `kpiece`: OMPL's KPIECE1 (control) with the simulator in the loop.

/// `planner.kinodynamic`: the control space, the propagation step and the budget of the
/// kinodynamic planners. A control is a force pattern held for a whole number of propagation
/// steps: a total attraction force (a 3-vector, at most max_force long), optionally a squeeze
/// (N, compressing the body across the force direction) and, with a goal orientation, a torque
/// (N·m).
struct KinodynamicSettings {
  double max_force = 0.0;        ///< N, total; 0: follower.force
  double squeeze_force = 0.0;    ///< N; 0: no squeeze control
  double max_torque = 0.0;       ///< N·m; 0: no torque control (used with task.goal_orientation)
  double step_duration = 0.05;   ///< s, one propagation step (whole simulation steps)
  int min_steps = 1;             ///< a control lasts min_steps..max_steps propagation steps
  int max_steps = 10;            ///< the longest a control lasts, propagation steps, in [1, 10⁵]
  int max_propagations = 20000;  ///< propagation steps in one plan (deterministic budget)
  double goal_bias = 0.05;       ///< chance of steering toward the goal (kinodynamic_rrt, sst)
  int control_samples = 1;       ///< controls tried per extension, the closest kept
  double max_speed = 2.0;        ///< m/s, the sampled states' centroid speed bound
};

/// Where new milestones are sampled (OMPL's valid-state samplers; docs/planning.md, "Samplers").
enum class SamplerKind { kUniform, kGaussian, kObstacleBased, kBridgeTest, kMaxClearance };
/// @var SamplerKind::kUniform
/// `uniform` (default): rejection sampling in the bounds.
//
/// @var SamplerKind::kGaussian
/// `gaussian`: a pair sampler_std_dev apart, the valid one kept when exactly one is valid
/// (samples near obstacle surfaces).
//
/// @var SamplerKind::kObstacleBased
/// `obstacle_based`: a walk from an invalid state to the first valid one.
//
/// @var SamplerKind::kBridgeTest
/// `bridge_test`: two invalid states sampler_std_dev apart with a valid midpoint (samples inside
/// narrow passages only).
//
/// @var SamplerKind::kMaxClearance
/// `max_clearance`: the clearest of a few valid samples.

/// What the point-robot loop does when a moving obstacle is predicted in the way of the next
/// segment (docs/planning.md, "Moving obstacles"): hold the body at the segment's start until the
/// way is clear (at most wait_time, then as kReplan), or take the edge out for wait_time and plan
/// around it.
enum class MovingObstaclePolicy { kWait, kReplan };
/// @var MovingObstaclePolicy::kWait
/// `wait` (default): hold the body at the segment's start until the way is clear.
//
/// @var MovingObstaclePolicy::kReplan
/// `replan`: take the edge out for planner.wait_time and plan around it.
//

/// How the point-robot planner treats soft obstacles: `planner.soft_obstacles`
/// (docs/planning.md, "Deformation cost").
enum class SoftObstaclePolicy { kCost, kAvoid };
/// @var SoftObstaclePolicy::kCost
/// `cost` (default): a soft obstacle's volume is free space at a cost (planner.soft_cost).
//
/// @var SoftObstaclePolicy::kAvoid
/// `avoid`: soft obstacles are planned around as if rigid.
//

/// The scene file's `planner` map: the point-robot roadmap (or the kinodynamic planner), its
/// budgets and how failed segments are handled. The point robot is the body's centroid.
struct PlannerSettings {
  PlannerKind kind = PlannerKind::kPrm;         ///< planner.type: the OMPL planner
  SamplerKind sampler = SamplerKind::kUniform;  ///< planner.sampler: where milestones are sampled
  /// m, gaussian / bridge_test: spread of a sample pair; 0: derived from the clearance
  /// (roadmap_config).
  double sampler_std_dev = 0.0;
  double clearance = 0.1;        ///< m, the point robot keeps this distance from obstacles
  int initial_milestones = 500;  ///< roadmap size built first, in [2, 10⁸] (what the cache keeps)
  int max_milestones = 5000;     ///< growth budget when start and goal are not connected
  double max_seconds = 0.0;  ///< s of planning wall time in one run; 0: no limit (deterministic)
  int growth_step = 250;     ///< milestones added per round while start and goal are unconnected
  int k_nearest = 10;        ///< prm, lazy_prm (prm_star chooses its own k):
                             ///< neighbours each milestone tries to connect to, in [1, 1000]
  double motion_resolution = 0.02;  ///< m, step of the straight-line edge check
  /// planner.shortcut: shortcut the found path; unset (auto): for rrt_connect only (planning.md)
  std::optional<bool> shortcut;
  /// planner.tree_seed: an unanswered first query is joined by RRTConnect first (planning.md)
  bool tree_seed = true;
  int max_replans = 20;  ///< failed segments allowed (broken limit or stall), in [0, 10⁶]
  /// A failed segment removes its edge after `edge_attempts` failures; a place (a ball of the
  /// body's radius around where it failed) is blocked after `passage_attempts` failures in it,
  /// so a passage is tried along other edges before it is sealed (docs/planning.md).
  int edge_attempts = 1;             ///< failures of one edge before it is removed, in [1, 1000]
  int passage_attempts = 3;          ///< failures within one body radius before the place is sealed
  double rrt_range = 0.0;            ///< m, RRTConnect's longest extension; 0: OMPL's default
  int rrt_max_iterations = 200'000;  ///< per RRTConnect query
  KinodynamicSettings kinodynamic;  ///< planner.kinodynamic: controls and budget (kinodynamic only)
  /// planner.moving_obstacles: what the point-robot loop does about a moving obstacle in the way.
  MovingObstaclePolicy moving_obstacles = MovingObstaclePolicy::kWait;
  double wait_time = 5.0;  ///< s: the longest wait, and how long an edge stays out (kReplan)
  /// planner.soft_obstacles: whether soft obstacles are crossed at a cost or avoided.
  SoftObstaclePolicy soft_obstacles = SoftObstaclePolicy::kCost;
  /// planner.soft_cost, ≥ 0: an edge costs its length plus this × the estimated deformation
  /// energy (J) of passing there; 0: soft obstacles are free space to the planner.
  double soft_cost = 1.0;
  unsigned seed = 1;  ///< planner.seed, in [0, 2³²−1]: same scene + seed = same result
};

/// How the body is driven along the planned path: `follower.type` (docs/followers.md).
enum class FollowerKind { kDrag, kSoftConstraint, kAttractor, kHybrid };
/// @var FollowerKind::kDrag
/// `drag`: one surface node is driven kinematically along the path at follower.speed.
//
/// @var FollowerKind::kSoftConstraint
/// `soft_constraint`: a speed controller along the segment and a critically damped pull back to
/// it, on the centroid, spread by mass.
//
/// @var FollowerKind::kAttractor
/// `attractor`: the active milestone pulls every node (the original report's attractors).
//
/// @var FollowerKind::kHybrid
/// `hybrid` (default): attraction toward the next milestone under a PI speed controller plus the
/// soft constraint's pull back toward the segment.
//

/// The scene file's `follower` map: how the body is driven along the path.
struct FollowerSettings {
  FollowerKind kind = FollowerKind::kHybrid;  ///< follower.type
  double speed = 0.5;                         ///< m/s, drag speed / desired speed along the path
  double force = 20.0;                        ///< N, total attraction (spread over the nodes)
  double constraint_stiffness = 20.0;         ///< N/m per kg, pull back toward the segment
  double activation_radius = 0.15;            ///< m, next milestone activates within this distance
  double stall_time = 3.0;                    ///< s without progress ends the follower
  double stall_distance = 0.01;               ///< m, progress below this over stall_time is a stall
};

/// The time integrator: `simulation.integrator` (docs/simulator.md, "Integrators").
enum class Integrator { kSemiImplicitEuler, kRk4, kImplicitEuler };
/// @var Integrator::kSemiImplicitEuler
/// `semi_implicit_euler` (default): symplectic Euler, explicit; stable only below about 2/ω_max.
//
/// @var Integrator::kRk4
/// `rk4`: classical fourth-order Runge-Kutta, explicit (√2 times semi-implicit Euler's limit).
//
/// @var Integrator::kImplicitEuler
/// `implicit_euler`: backward Euler by Newton iterations and conjugate gradients; no stability
/// limit.
//
/// The implicit integrator's linear solver (docs/simulator.md, "Integrators"): conjugate gradients
/// preconditioned by the diagonal, an incomplete Cholesky factor, or a kept sparse Cholesky
/// factor; kAuto picks by node count.
enum class LinearSolverKind { kAuto, kJacobi, kIncompleteCholesky, kCholesky };
/// @var LinearSolverKind::kAuto
/// `auto` (default): Jacobi while the system is only moderately stiff, else the kept Cholesky
/// factor up to 4000 nodes (Jacobi above): by stiffness and node count.
//
/// @var LinearSolverKind::kJacobi
/// `jacobi`: conjugate gradients preconditioned by the diagonal.
//
/// @var LinearSolverKind::kIncompleteCholesky
/// `incomplete_cholesky`: conjugate gradients preconditioned by Eigen's incomplete Cholesky.
//
/// @var LinearSolverKind::kCholesky
/// `cholesky`: a kept sparse Cholesky factor (Eigen's SimplicialLDLT) as the preconditioner.
//
/// How contacts with obstacles are resolved: `simulation.contact_mode`.
enum class ContactMode { kContact, kRepulsion };
/// @var ContactMode::kContact
/// `contact` (default): projection contacts (nodes are moved out of obstacles).
//
/// @var ContactMode::kRepulsion
/// `repulsion`: a penalty force of simulation.repulsion_stiffness inside the contact margin.

/// The most steps max_time / dt may ask for (checked at load, and again when dt: auto resolves).
inline constexpr double kMaxSimulationSteps = 1e12;

/// The scene file's `simulation` map: the backend, time step, integrator, budgets, contacts,
/// guards and the implicit solver's settings.
struct SimulationSettings {
  std::string backend = "native";   ///< a name of simulator_backend_names() (check_backend_name)
  SourceLocation backend_location;  ///< where the file set it (the file alone when it did not)
  double dt = 1.0 / 600.0;          ///< s; with dt_auto, resolved from the model (run::RunContext)
  bool dt_auto = false;             ///< `dt: auto`: the stable step estimated from the model
  SourceLocation dt_location;       ///< where `dt: auto` was written (errors of its resolution)
  double dt_safety = 0.7;           ///< dt: auto takes this fraction of the estimated stable step
  Integrator integrator = Integrator::kSemiImplicitEuler;  ///< simulation.integrator
  double max_time = 5.0;                                   ///< s of simulated time
  double max_wall_seconds = 0.0;  ///< s of wall time for the whole run; 0: no limit
  double drag = 0.0;  ///< 1/s, global velocity drag −drag·m·v (does not move equilibria)
  ContactMode contact_mode = ContactMode::kContact;  ///< simulation.contact_mode
  double contact_margin = 0.005;        ///< m, thickness kept between nodes and obstacles
  double repulsion_stiffness = 2000.0;  ///< N/m, repulsion-field stiffness inside the margin
  bool edge_contacts = true;            ///< body edges vs obstacle mesh edges
  bool continuous_contacts = true;      ///< swept node motion against obstacles (no tunnelling)
  double max_speed = 200.0;             ///< m/s, guard: a faster node means the step blew up
  double max_volume_ratio = 100.0;      ///< guard: V/V0 above this is a blow-up
  /// @name Implicit integrator
  /// Implicit integrator: Newton iterations per step and the velocity residual (m/s) they must
  /// reach; conjugate-gradient iterations per Newton iteration and their relative residual.
  /// @{
  int newton_iterations = 50;      ///< Newton iterations per step, in [1, 1000]
  double newton_tolerance = 1e-5;  ///< m/s, converged when every node's velocity residual ≤ this
  LinearSolverKind linear_solver = LinearSolverKind::kAuto;  ///< simulation.linear_solver
  int cg_iterations = 500;     ///< conjugate-gradient iterations per Newton iteration, [1, 10⁶]
  double cg_tolerance = 1e-3;  ///< relative residual of each linear solve, in (0, 1)
  /// @}
  /// Adaptive recovery (run layer, both backends): a guard trip restores the last snapshot (the
  /// last milestone; in a free run the checkpoint taken every kRecoveryCheckpointSteps steps),
  /// halves dt for the rest of the run and goes on, at most this many times (0: off). An
  /// unconverged implicit solve is retried inside the step regardless (StepStats::retries).
  int recovery_halvings = 0;
  unsigned seed = 1;  ///< simulation.seed, in [0, 2³²−1]: seed of any randomness in the simulator
  /// simulation.threads: worker threads of one step, in [1, kMaxSimulationThreads], or 0 for
  /// `auto` (the simulator picks; 1 where threads do not pay). Results are bit-identical at any
  /// count (docs/performance.md, "Threads").
  int threads = 0;
};

/// The largest `simulation.threads` a scene may ask for.
inline constexpr int kMaxSimulationThreads = 256;

/// How the Bullet backend applies the gas pressure (docs/backends.md, "Pressure").
enum class BulletPressure {
  kKpr,  ///< Bullet's own btSoftBody kPR: n̂_i·A_i·nRT/V per node (normals and areas per node)
  kThirds,  ///< the exact volume gradient, P·A_f·n̂_f/3 to each corner of each face, via addForce
};

/// The scene file's `bullet` map: settings only the Bullet backend reads (docs/backends.md).
struct BulletSettings {
  BulletPressure pressure = BulletPressure::kKpr;  ///< bullet.pressure: kpr (default) or thirds
};

/// The scene file's `constraints` map: the material limits every path segment must respect; a
/// step beyond one breaks the segment (its edge is removed and the planner replans).
struct ConstraintSettings {
  double max_spring_strain = 0.5;         ///< (L − L0)/L0 above this breaks the segment
  double min_volume_ratio = 0.5;          ///< V/V0 below this breaks the segment
  double max_principal_strain = 0.5;      ///< an element's max |σ − 1| above this breaks it
  double min_element_volume_ratio = 0.2;  ///< an element's det F below this breaks it, (0, 1)
};

/// The `render.camera` setting: `auto`, `follow` or an explicit view.
struct CameraSettings {
  bool automatic = true;  ///< frame the world bounds
                          ///< (false once `position` or `target` is given)
  /// Keep the body in view: the camera moves with the body's centroid, keeping the direction and
  /// distance it has at the start (`render.camera: follow`).
  bool follow = false;
  Vec3 position{6, 4, 8};  ///< m, render.camera.position: the eye
  Vec3 target{0, 0, 0};    ///< m, render.camera.target: the point looked at (≠ position)
  double fov_deg = 45.0;   ///< degrees, render.camera.fov_deg: vertical field of view, (0, 180)
};

/// The scene file's `render` map: the video output of `--frames`.
struct RenderSettings {
  CameraSettings camera;  ///< render.camera
  int width = 640;        ///< px, render.width: image width, in [1, 16384]
  int height = 480;       ///< px, render.height: image height, in [1, 16384]
  double fps = 30.0;      ///< 1/s, render.fps: frames per simulated second, > 0
};

/// Everything one scene file describes (see the file comment); made by load_scene.
struct Scene {
  std::string source_path;  ///< the YAML file
                            ///< (load_scene's path, or source_name; mesh paths resolve from it)
  std::string name;         ///< the scene's `name` (default: the file stem), used in outputs
  WorldSettings world;      ///< `world`: bounds and gravity
  std::vector<Obstacle> obstacles;  ///< `obstacles`, in file order (empty by default)
  /// `soft_obstacles`, in file order (empty by default): simulated with the body
  std::vector<SoftObstacle> soft_obstacles;
  BodySettings body;                 ///< `body`: the soft body
  std::optional<TaskSettings> task;  ///< the drop scenes have none
  PlannerSettings planner;           ///< `planner`: the roadmap planner
  FollowerSettings follower;         ///< `follower`: how the body is driven along the path
  SimulationSettings simulation;     ///< `simulation`: the simulator
  BulletSettings bullet;             ///< `bullet`: the Bullet backend's own settings
  ConstraintSettings constraints;    ///< `constraints`: the material limits
  RenderSettings render;             ///< `render`: video output
};

}  // namespace softplan
