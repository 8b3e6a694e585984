#pragma once
/// @file
/// The name tables of the scene's enumerations (enum_table.hpp): the scene-file spelling of each
/// value. Adding a value is one row here (plus its implementation in its layer).

#include "softplan/scene/enum_table.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

inline constexpr EnumName<ObstacleKind> kObstacleKindNames[] = {{"plane", ObstacleKind::kPlane},
                                                                {"box", ObstacleKind::kBox},
                                                                {"sphere", ObstacleKind::kSphere},
                                                                {"mesh", ObstacleKind::kMesh}};
inline constexpr EnumTable<ObstacleKind> kObstacleKinds{kObstacleKindNames};

inline constexpr EnumName<BodyMeshKind> kBodyMeshKindNames[] = {
    {"icosphere", BodyMeshKind::kIcosphere},
    {"ellipsoid", BodyMeshKind::kEllipsoid},
    {"obj", BodyMeshKind::kObj},
    {"file", BodyMeshKind::kFile}};
inline constexpr EnumTable<BodyMeshKind> kBodyMeshKinds{kBodyMeshKindNames};

inline constexpr EnumName<MeshSides> kMeshSidesNames[] = {
    {"auto", MeshSides::kAuto}, {"solid", MeshSides::kSolid}, {"two_sided", MeshSides::kTwoSided}};
inline constexpr EnumTable<MeshSides> kMeshSidesTable{kMeshSidesNames};

inline constexpr EnumName<VolumeMethod> kVolumeMethodNames[] = {
    {"exact", VolumeMethod::kExact}, {"ellipsoid", VolumeMethod::kBoundingEllipsoid}};
inline constexpr EnumTable<VolumeMethod> kVolumeMethods{kVolumeMethodNames};

inline constexpr EnumName<PressureDistribution> kPressureDistributionNames[] = {
    {"thirds", PressureDistribution::kThirds}, {"valence", PressureDistribution::kValence}};
inline constexpr EnumTable<PressureDistribution> kPressureDistributions{kPressureDistributionNames};

inline constexpr EnumName<GoalTest> kGoalTestNames[] = {{"centroid", GoalTest::kCentroid},
                                                        {"any_node", GoalTest::kAnyNode}};
inline constexpr EnumTable<GoalTest> kGoalTests{kGoalTestNames};

inline constexpr EnumName<GoalRegionKind> kGoalRegionKindNames[] = {
    {"box", GoalRegionKind::kBox}, {"sphere", GoalRegionKind::kSphere}};
inline constexpr EnumTable<GoalRegionKind> kGoalRegionKinds{kGoalRegionKindNames};

inline constexpr EnumName<PlannerKind> kPlannerKindNames[] = {
    {"prm", PlannerKind::kPrm},
    {"lazy_prm", PlannerKind::kLazyPrm},
    {"prm_star", PlannerKind::kPrmStar},
    {"rrt_connect", PlannerKind::kRrtConnect},
    {"kinodynamic_rrt", PlannerKind::kKinodynamicRrt},
    {"sst", PlannerKind::kSst},
    {"kpiece", PlannerKind::kKpiece}};
inline constexpr EnumTable<PlannerKind> kPlannerKinds{kPlannerKindNames};

inline constexpr EnumName<MovingObstaclePolicy> kMovingObstaclePolicyNames[] = {
    {"wait", MovingObstaclePolicy::kWait}, {"replan", MovingObstaclePolicy::kReplan}};
inline constexpr EnumTable<MovingObstaclePolicy> kMovingObstaclePolicies{
    kMovingObstaclePolicyNames};

inline constexpr EnumName<SamplerKind> kSamplerKindNames[] = {
    {"uniform", SamplerKind::kUniform},
    {"gaussian", SamplerKind::kGaussian},
    {"obstacle_based", SamplerKind::kObstacleBased},
    {"bridge_test", SamplerKind::kBridgeTest},
    {"max_clearance", SamplerKind::kMaxClearance}};
inline constexpr EnumTable<SamplerKind> kSamplerKinds{kSamplerKindNames};

inline constexpr EnumName<FollowerKind> kFollowerKindNames[] = {
    {"drag", FollowerKind::kDrag},
    {"soft_constraint", FollowerKind::kSoftConstraint},
    {"attractor", FollowerKind::kAttractor},
    {"hybrid", FollowerKind::kHybrid}};
inline constexpr EnumTable<FollowerKind> kFollowerKinds{kFollowerKindNames};

inline constexpr EnumName<Integrator> kIntegratorNames[] = {
    {"semi_implicit_euler", Integrator::kSemiImplicitEuler},
    {"rk4", Integrator::kRk4},
    {"implicit_euler", Integrator::kImplicitEuler}};
inline constexpr EnumTable<Integrator> kIntegrators{kIntegratorNames};

inline constexpr EnumName<LinearSolverKind> kLinearSolverNames[] = {
    {"auto", LinearSolverKind::kAuto},
    {"jacobi", LinearSolverKind::kJacobi},
    {"incomplete_cholesky", LinearSolverKind::kIncompleteCholesky},
    {"cholesky", LinearSolverKind::kCholesky}};
inline constexpr EnumTable<LinearSolverKind> kLinearSolvers{kLinearSolverNames};

inline constexpr EnumName<BulletPressure> kBulletPressureNames[] = {
    {"kpr", BulletPressure::kKpr}, {"thirds", BulletPressure::kThirds}};
inline constexpr EnumTable<BulletPressure> kBulletPressures{kBulletPressureNames};

inline constexpr EnumName<ContactMode> kContactModeNames[] = {
    {"contact", ContactMode::kContact}, {"repulsion", ContactMode::kRepulsion}};
inline constexpr EnumTable<ContactMode> kContactModes{kContactModeNames};

}  // namespace softplan
