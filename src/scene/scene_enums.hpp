#pragma once
/// @file
/// The name tables of the scene's enumerations (enum_table.hpp): the scene-file spelling of each
/// value. Adding a value is one row here (plus its implementation in its layer).

#include "scene/enum_table.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

/// The scene-file spellings of ObstacleKind: the values of obstacles[i].type.
inline constexpr EnumName<ObstacleKind> kObstacleKindNames[] = {{"plane", ObstacleKind::kPlane},
                                                                {"box", ObstacleKind::kBox},
                                                                {"sphere", ObstacleKind::kSphere},
                                                                {"mesh", ObstacleKind::kMesh}};
/// ObstacleKind <-> name, over the rows above (obstacles[i].type).
inline constexpr EnumTable<ObstacleKind> kObstacleKinds{kObstacleKindNames};

/// The scene-file spellings of BodyMeshKind: the values of body.mesh.type.
inline constexpr EnumName<BodyMeshKind> kBodyMeshKindNames[] = {
    {"icosphere", BodyMeshKind::kIcosphere},
    {"ellipsoid", BodyMeshKind::kEllipsoid},
    {"obj", BodyMeshKind::kObj},
    {"file", BodyMeshKind::kFile},
    {"tet_file", BodyMeshKind::kTetFile},
    {"tet_box", BodyMeshKind::kTetBox},
    {"tet_ball", BodyMeshKind::kTetBall}};
/// BodyMeshKind <-> name, over the rows above (body.mesh.type).
inline constexpr EnumTable<BodyMeshKind> kBodyMeshKinds{kBodyMeshKindNames};

/// The scene-file spellings of a soft obstacle's mesh kinds: the values of
/// soft_obstacles[i].mesh.type (the body's surface types, and the open `sheet`; a soft obstacle
/// is never volumetric).
inline constexpr EnumName<BodyMeshKind> kSoftObstacleMeshKindNames[] = {
    {"icosphere", BodyMeshKind::kIcosphere},
    {"ellipsoid", BodyMeshKind::kEllipsoid},
    {"obj", BodyMeshKind::kObj},
    {"file", BodyMeshKind::kFile},
    {"sheet", BodyMeshKind::kSheet}};
/// BodyMeshKind <-> name, over the rows above (soft_obstacles[i].mesh.type).
inline constexpr EnumTable<BodyMeshKind> kSoftObstacleMeshKinds{kSoftObstacleMeshKindNames};

/// The scene-file spellings of MeshSides: the values of obstacles[i].sides (mesh obstacles).
inline constexpr EnumName<MeshSides> kMeshSidesNames[] = {
    {"auto", MeshSides::kAuto}, {"solid", MeshSides::kSolid}, {"two_sided", MeshSides::kTwoSided}};
/// MeshSides <-> name, over the rows above (obstacles[i].sides).
inline constexpr EnumTable<MeshSides> kMeshSidesTable{kMeshSidesNames};

/// The scene-file spellings of VolumeMethod: the values of body.volume_method.
inline constexpr EnumName<VolumeMethod> kVolumeMethodNames[] = {
    {"exact", VolumeMethod::kExact}, {"ellipsoid", VolumeMethod::kBoundingEllipsoid}};
/// VolumeMethod <-> name, over the rows above (body.volume_method).
inline constexpr EnumTable<VolumeMethod> kVolumeMethods{kVolumeMethodNames};

/// The scene-file spellings of PressureDistribution: the values of body.pressure_distribution.
inline constexpr EnumName<PressureDistribution> kPressureDistributionNames[] = {
    {"thirds", PressureDistribution::kThirds}, {"valence", PressureDistribution::kValence}};
/// PressureDistribution <-> name, over the rows above (body.pressure_distribution).
inline constexpr EnumTable<PressureDistribution> kPressureDistributions{kPressureDistributionNames};

/// The scene-file spellings of GoalTest: the values of task.goal_test.
inline constexpr EnumName<GoalTest> kGoalTestNames[] = {{"centroid", GoalTest::kCentroid},
                                                        {"any_node", GoalTest::kAnyNode}};
/// GoalTest <-> name, over the rows above (task.goal_test).
inline constexpr EnumTable<GoalTest> kGoalTests{kGoalTestNames};

/// The scene-file spellings of GoalRegionKind: the values of task.goal_region.type (kNone, no
/// region, has no name).
inline constexpr EnumName<GoalRegionKind> kGoalRegionKindNames[] = {
    {"box", GoalRegionKind::kBox}, {"sphere", GoalRegionKind::kSphere}};
/// GoalRegionKind <-> name, over the rows above (task.goal_region.type).
inline constexpr EnumTable<GoalRegionKind> kGoalRegionKinds{kGoalRegionKindNames};

/// The scene-file spellings of PlannerKind: the values of planner.type.
inline constexpr EnumName<PlannerKind> kPlannerKindNames[] = {
    {"prm", PlannerKind::kPrm},
    {"lazy_prm", PlannerKind::kLazyPrm},
    {"prm_star", PlannerKind::kPrmStar},
    {"rrt_connect", PlannerKind::kRrtConnect},
    {"kinodynamic_rrt", PlannerKind::kKinodynamicRrt},
    {"sst", PlannerKind::kSst},
    {"kpiece", PlannerKind::kKpiece}};
/// PlannerKind <-> name, over the rows above (planner.type).
inline constexpr EnumTable<PlannerKind> kPlannerKinds{kPlannerKindNames};

/// The scene-file spellings of MovingObstaclePolicy: the values of planner.moving_obstacles.
inline constexpr EnumName<MovingObstaclePolicy> kMovingObstaclePolicyNames[] = {
    {"wait", MovingObstaclePolicy::kWait}, {"replan", MovingObstaclePolicy::kReplan}};
/// MovingObstaclePolicy <-> name, over the rows above (planner.moving_obstacles).
inline constexpr EnumTable<MovingObstaclePolicy> kMovingObstaclePolicies{
    kMovingObstaclePolicyNames};

/// The scene-file spellings of SoftObstaclePolicy: the values of planner.soft_obstacles.
inline constexpr EnumName<SoftObstaclePolicy> kSoftObstaclePolicyNames[] = {
    {"cost", SoftObstaclePolicy::kCost}, {"avoid", SoftObstaclePolicy::kAvoid}};
/// SoftObstaclePolicy <-> name, over the rows above (planner.soft_obstacles).
inline constexpr EnumTable<SoftObstaclePolicy> kSoftObstaclePolicies{kSoftObstaclePolicyNames};

/// The scene-file spellings of SamplerKind: the values of planner.sampler.
inline constexpr EnumName<SamplerKind> kSamplerKindNames[] = {
    {"uniform", SamplerKind::kUniform},
    {"gaussian", SamplerKind::kGaussian},
    {"obstacle_based", SamplerKind::kObstacleBased},
    {"bridge_test", SamplerKind::kBridgeTest},
    {"max_clearance", SamplerKind::kMaxClearance}};
/// SamplerKind <-> name, over the rows above (planner.sampler).
inline constexpr EnumTable<SamplerKind> kSamplerKinds{kSamplerKindNames};

/// The scene-file spellings of FollowerKind: the values of follower.type.
inline constexpr EnumName<FollowerKind> kFollowerKindNames[] = {
    {"drag", FollowerKind::kDrag},
    {"soft_constraint", FollowerKind::kSoftConstraint},
    {"attractor", FollowerKind::kAttractor},
    {"hybrid", FollowerKind::kHybrid}};
/// FollowerKind <-> name, over the rows above (follower.type).
inline constexpr EnumTable<FollowerKind> kFollowerKinds{kFollowerKindNames};

/// The scene-file spellings of Integrator: the values of simulation.integrator.
inline constexpr EnumName<Integrator> kIntegratorNames[] = {
    {"semi_implicit_euler", Integrator::kSemiImplicitEuler},
    {"rk4", Integrator::kRk4},
    {"implicit_euler", Integrator::kImplicitEuler}};
/// Integrator <-> name, over the rows above (simulation.integrator).
inline constexpr EnumTable<Integrator> kIntegrators{kIntegratorNames};

/// The scene-file spellings of LinearSolverKind: the values of simulation.linear_solver.
inline constexpr EnumName<LinearSolverKind> kLinearSolverNames[] = {
    {"auto", LinearSolverKind::kAuto},
    {"jacobi", LinearSolverKind::kJacobi},
    {"incomplete_cholesky", LinearSolverKind::kIncompleteCholesky},
    {"cholesky", LinearSolverKind::kCholesky}};
/// LinearSolverKind <-> name, over the rows above (simulation.linear_solver).
inline constexpr EnumTable<LinearSolverKind> kLinearSolvers{kLinearSolverNames};

/// The scene-file spellings of BulletPressure: the values of bullet.pressure.
inline constexpr EnumName<BulletPressure> kBulletPressureNames[] = {
    {"kpr", BulletPressure::kKpr}, {"thirds", BulletPressure::kThirds}};
/// BulletPressure <-> name, over the rows above (bullet.pressure).
inline constexpr EnumTable<BulletPressure> kBulletPressures{kBulletPressureNames};

/// The scene-file spellings of ContactMode: the values of simulation.contact_mode.
inline constexpr EnumName<ContactMode> kContactModeNames[] = {
    {"contact", ContactMode::kContact}, {"repulsion", ContactMode::kRepulsion}};
/// ContactMode <-> name, over the rows above (simulation.contact_mode).
inline constexpr EnumTable<ContactMode> kContactModes{kContactModeNames};

/// The scene-file spellings of ElasticModel: the values of body.material.model.
inline constexpr EnumName<ElasticModel> kElasticModelNames[] = {
    {"corotated", ElasticModel::kCorotated}, {"neo_hookean", ElasticModel::kNeoHookean}};
/// ElasticModel <-> name, over the rows above (body.material.model).
inline constexpr EnumTable<ElasticModel> kElasticModels{kElasticModelNames};

}  // namespace softplan
