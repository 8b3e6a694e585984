#pragma once
// The in-memory scene: everything one YAML file (`softplan: 1`) describes. SI units throughout:
// metres, seconds, kilograms, newtons, pascals; angles in the file are degrees. Every field has
// the default documented in docs/scene-format.md. Produced by load_scene (scene_loader.hpp); plain
// data, no YAML types.

#include <optional>
#include <string>
#include <vector>

#include "softplan/base/diagnostic.hpp"
#include "softplan/geometry/mat3.hpp"
#include "softplan/geometry/mesh_repair.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/geometry/vec3.hpp"
#include "softplan/scene/obstacle_motion.hpp"

namespace softplan {

struct WorldSettings {
  Aabb bounds{{-5, -5, -5},
              {5, 5, 5}};         // m; the planner samples inside, the body must start inside
  Vec3 gravity{0.0, -9.81, 0.0};  // m/s²
};

enum class ObstacleKind { kPlane, kBox, kSphere, kMesh };

struct Obstacle {
  ObstacleKind kind = ObstacleKind::kBox;
  std::string name;       // from the file, or "obstacles[i]"
  double friction = 0.5;  // Coulomb coefficient; a contact uses the product with the body's
  // kPlane: the half-space dot(normal, x) < offset is solid; normal is unit length.
  Vec3 normal{0, 1, 0};
  double offset = 0.0;
  // kBox: centre, half extents, rotation (box frame -> world).
  Vec3 center;
  Vec3 half_extents{0.5, 0.5, 0.5};
  Mat3 rotation;
  // kSphere: centre (above) and radius.
  double radius = 0.5;
  // kMesh: the triangles in world coordinates (already transformed and repaired, faces grouped
  // by part), the source path, how sides are treated (`sides`), the parts and what was repaired.
  std::string mesh_path;
  TriMesh mesh;
  MeshSides sides = MeshSides::kAuto;
  std::vector<MeshPart> mesh_parts;
  RepairSummary mesh_repairs;
  // Boxes, spheres and meshes: a prescribed translation over time (obstacle_motion.hpp). A moving
  // obstacle is left out of ObstacleField (the static obstacles) and handled by MovingObstacles.
  ObstacleMotion motion;
};

enum class BodyMeshKind { kIcosphere, kEllipsoid, kObj, kFile };
enum class VolumeMethod { kExact, kBoundingEllipsoid };
enum class PressureDistribution { kThirds, kValence };

struct BodySettings {
  BodyMeshKind mesh_kind = BodyMeshKind::kIcosphere;
  int subdivision_level = 3;  // icosphere / ellipsoid
  double radius = 0.5;        // icosphere, m
  Vec3 radii{0.5, 0.5, 0.5};  // ellipsoid, m
  std::string mesh_path;      // obj / file (resolved relative to the scene file)
  double mesh_scale = 1.0;    // obj / file
  TriMesh mesh;               // the validated rest mesh, centred at the origin (vertex centroid)
  Vec3 position;              // initial centroid, m (task.start when there is a task)
  Vec3 velocity;              // initial velocity of every node, m/s
  double mass = 1.0;          // total, kg, spread evenly over the nodes
  double stiffness = 1000.0;  // structural spring constant, N/m
  double damping = 0.05;      // spring damping along the axis, N·s/m
  double bending_stiffness = 0.0;  // N/m; 0 = no bending springs
  double gas_amount = 10.0;        // nRT, J (= Pa·m³): P = nRT / V
  VolumeMethod volume_method = VolumeMethod::kExact;
  PressureDistribution pressure_distribution = PressureDistribution::kThirds;
  double friction = 0.5;     // Coulomb coefficient
  double restitution = 0.0;  // normal velocity kept after a contact, [0, 1]
};

enum class GoalTest { kCentroid, kAnyNode };

// `task.goal_region`: a box or sphere the whole body (every node) must end inside.
enum class GoalRegionKind { kNone, kBox, kSphere };
struct GoalRegion {
  GoalRegionKind kind = GoalRegionKind::kNone;
  Vec3 center;                       // m
  Vec3 half_extents{0.5, 0.5, 0.5};  // kBox, m (axis-aligned)
  double radius = 0.5;               // kSphere, m
};

// `task.goal_orientation`: a body axis (in the rest mesh's frame) that must point along a world
// direction at the goal, within a tolerance. The body's rotation is the best-fit rotation of its
// nodes onto the rest mesh (body_rotation, geometry/measures.hpp). `symmetric`: the axis and its
// opposite count the same (an ellipsoid has no front).
struct GoalOrientation {
  bool enabled = false;
  Vec3 body_axis{1, 0, 0};  // unit, rest frame
  Vec3 direction{1, 0, 0};  // unit, world
  double tolerance_deg = 15.0;
  bool symmetric = true;
};

struct TaskSettings {
  Vec3 start;
  Vec3 goal;                    // with a goal_region and no `goal` key: the region's centre
  double goal_tolerance = 0.1;  // m
  GoalTest goal_test = GoalTest::kCentroid;
  GoalRegion goal_region;  // kind kNone: the goal test above alone
  GoalOrientation goal_orientation;
};

// The built-in planners' ids; what each one is (kinodynamic, multi-query, …) is its entry in the
// planner registry (plan/planner_registry.hpp), which may also hold a caller's planners under
// ids past these.
enum class PlannerKind { kPrm, kLazyPrm, kPrmStar, kRrtConnect, kKinodynamicRrt, kSst, kKpiece };

// `planner.kinodynamic`: the control space, the propagation step and the budget of the
// kinodynamic planners. A control is a force pattern held for a whole number of propagation
// steps: a total attraction force (a 3-vector, at most max_force long), optionally a squeeze
// (N, compressing the body across the force direction) and, with a goal orientation, a torque
// (N·m).
struct KinodynamicSettings {
  double max_force = 0.0;       // N, total; 0: follower.force
  double squeeze_force = 0.0;   // N; 0: no squeeze control
  double max_torque = 0.0;      // N·m; 0: no torque control (used with task.goal_orientation)
  double step_duration = 0.05;  // s, one propagation step (whole simulation steps)
  int min_steps = 1;            // a control lasts min_steps..max_steps propagation steps
  int max_steps = 10;
  int max_propagations = 20000;  // propagation steps in one plan (deterministic budget)
  double goal_bias = 0.05;       // chance of steering toward the goal (kinodynamic_rrt, sst)
  int control_samples = 1;       // controls tried per extension, the closest kept
  double max_speed = 2.0;        // m/s, the sampled states' centroid speed bound
};

// Where new milestones are sampled (OMPL's valid-state samplers; docs/planning.md, "Samplers").
enum class SamplerKind { kUniform, kGaussian, kObstacleBased, kBridgeTest, kMaxClearance };

// What the point-robot loop does when a moving obstacle is predicted in the way of the next
// segment (docs/planning.md, "Moving obstacles"): hold the body at the segment's start until the
// way is clear (at most wait_time, then as kReplan), or take the edge out for wait_time and plan
// around it.
enum class MovingObstaclePolicy { kWait, kReplan };

struct PlannerSettings {
  PlannerKind kind = PlannerKind::kPrm;
  SamplerKind sampler = SamplerKind::kUniform;
  // m, gaussian / bridge_test: spread of a sample pair; 0: derived from the clearance
  // (roadmap_config).
  double sampler_std_dev = 0.0;
  double clearance = 0.1;  // m, the point robot keeps this distance from obstacles
  int initial_milestones = 500;
  int max_milestones = 5000;  // growth budget when start and goal are not connected
  double max_seconds = 0.0;   // s of planning wall time in one run; 0: no limit (deterministic)
  int growth_step = 250;      // milestones added per round while start and goal are unconnected
  int k_nearest = 10;         // prm, lazy_prm (prm_star chooses its own k)
  double motion_resolution = 0.02;  // m, step of the straight-line edge check
  bool shortcut = false;
  int max_replans = 20;
  // A failed segment removes its edge after `edge_attempts` failures; a place (a ball of the
  // body's radius around where it failed) is blocked after `passage_attempts` failures in it,
  // so a passage is tried along other edges before it is sealed (docs/planning.md).
  int edge_attempts = 1;
  int passage_attempts = 3;
  double rrt_range = 0.0;            // m, RRTConnect's longest extension; 0: OMPL's default
  int rrt_max_iterations = 200'000;  // per RRTConnect query
  KinodynamicSettings kinodynamic;
  MovingObstaclePolicy moving_obstacles = MovingObstaclePolicy::kWait;
  double wait_time = 5.0;  // s: the longest wait, and how long an edge stays out (kReplan)
  unsigned seed = 1;
};

enum class FollowerKind { kDrag, kSoftConstraint, kAttractor, kHybrid };

struct FollowerSettings {
  FollowerKind kind = FollowerKind::kHybrid;
  double speed = 0.5;                  // m/s, drag speed / desired speed along the path
  double force = 20.0;                 // N, total attraction (spread over the nodes)
  double constraint_stiffness = 20.0;  // N/m per kg, pull back toward the segment
  double activation_radius = 0.15;     // m, next milestone activates within this distance
  double stall_time = 3.0;             // s without progress ends the follower
  double stall_distance = 0.01;        // m, progress below this over stall_time is a stall
};

enum class Integrator { kSemiImplicitEuler, kRk4, kImplicitEuler };
// The implicit integrator's linear solver (docs/simulator.md, "Integrators"): conjugate gradients
// preconditioned by the diagonal, an incomplete Cholesky factor, or a kept sparse Cholesky
// factor; kAuto picks by node count.
enum class LinearSolverKind { kAuto, kJacobi, kIncompleteCholesky, kCholesky };
enum class ContactMode { kContact, kRepulsion };

// The most steps max_time / dt may ask for (checked at load, and again when dt: auto resolves).
inline constexpr double kMaxSimulationSteps = 1e12;

struct SimulationSettings {
  std::string backend = "native";   // a name of simulator_backend_names() (check_backend_name)
  SourceLocation backend_location;  // where the file set it (the file alone when it did not)
  double dt = 1.0 / 600.0;          // s; with dt_auto, resolved from the model (run::RunContext)
  bool dt_auto = false;             // `dt: auto`: the stable step estimated from the model
  SourceLocation dt_location;       // where `dt: auto` was written (errors of its resolution)
  double dt_safety = 0.7;           // dt: auto takes this fraction of the estimated stable step
  Integrator integrator = Integrator::kSemiImplicitEuler;
  double max_time = 5.0;          // s of simulated time
  double max_wall_seconds = 0.0;  // s of wall time for the whole run; 0: no limit
  double drag = 0.0;  // 1/s, global velocity drag −drag·m·v (does not move equilibria)
  ContactMode contact_mode = ContactMode::kContact;
  double contact_margin = 0.005;        // m, thickness kept between nodes and obstacles
  double repulsion_stiffness = 2000.0;  // N/m, repulsion-field stiffness inside the margin
  bool edge_contacts = true;            // body edges vs obstacle mesh edges
  bool continuous_contacts = true;      // swept node motion against obstacles (no tunnelling)
  double max_speed = 200.0;             // m/s, guard: a faster node means the step blew up
  double max_volume_ratio = 100.0;      // guard: V/V0 above this is a blow-up
  // Implicit integrator: Newton iterations per step and the velocity residual (m/s) they must
  // reach; conjugate-gradient iterations per Newton iteration and their relative residual.
  int newton_iterations = 50;
  double newton_tolerance = 1e-5;
  LinearSolverKind linear_solver = LinearSolverKind::kAuto;
  int cg_iterations = 500;
  double cg_tolerance = 1e-3;
  // Adaptive recovery (run layer, both backends): a guard trip restores the last snapshot (the
  // last milestone; in a free run the checkpoint taken every kRecoveryCheckpointSteps steps),
  // halves dt for the rest of the run and goes on, at most this many times (0: off). An
  // unconverged implicit solve is retried inside the step regardless (StepStats::retries).
  int recovery_halvings = 0;
  unsigned seed = 1;
};

// How the Bullet backend applies the gas pressure (docs/backends.md, "Pressure").
enum class BulletPressure {
  kKpr,     // Bullet's own btSoftBody kPR: n̂_i·A_i·nRT/V per node (normals and areas per node)
  kThirds,  // the exact volume gradient, P·A_f·n̂_f/3 to each corner of each face, via addForce
};

struct BulletSettings {
  BulletPressure pressure = BulletPressure::kKpr;
};

struct ConstraintSettings {
  double max_spring_strain = 0.5;  // (L − L0)/L0 above this breaks the segment
  double min_volume_ratio = 0.5;   // V/V0 below this breaks the segment
};

struct CameraSettings {
  bool automatic = true;  // frame the world bounds
  // Keep the body in view: the camera moves with the body's centroid, keeping the direction and
  // distance it has at the start (`render.camera: follow`).
  bool follow = false;
  Vec3 position{6, 4, 8};
  Vec3 target{0, 0, 0};
  double fov_deg = 45.0;
};

struct RenderSettings {
  CameraSettings camera;
  int width = 640;
  int height = 480;
  double fps = 30.0;
};

struct Scene {
  std::string source_path;  // the YAML file
  std::string name;
  WorldSettings world;
  std::vector<Obstacle> obstacles;
  BodySettings body;
  std::optional<TaskSettings> task;  // the drop scenes have none
  PlannerSettings planner;
  FollowerSettings follower;
  SimulationSettings simulation;
  BulletSettings bullet;
  ConstraintSettings constraints;
  RenderSettings render;
};

}  // namespace softplan
