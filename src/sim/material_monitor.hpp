#pragma once
// Backend-independent material monitor: judges every backend by the same code, from positions and
// the model only.

#include <cstdint>
#include <span>
#include <vector>

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/soft_body_model.hpp"

namespace softplan {

// One step of the body against the obstacles (measure_penetration below).
struct PenetrationReading {
  double max_penetration = 0.0;         // m, ≥ 0: the deepest node's penetration
  std::int32_t deepest_node = -1;       // -1 when no node penetrates
  std::vector<std::int32_t> tunnelled;  // the nodes that tunnelled in the step, ascending
  std::int32_t tunnelled_through = -1;  // the obstacle the first of them went through
};

// One soft obstacle's state (measure_soft_obstacle below), judged by its own limits.
struct SoftObstacleReading {
  double max_spring_strain = 0.0;  // max over structural springs of (L − L0)/L0 (tension > 0)
  double volume_ratio = 1.0;       // V / V0; 1 for an open mesh (a sheet encloses nothing)
  double max_displacement = 0.0;   // m, the farthest node from its rest position
  // J, the elastic energy the obstacle holds now: Σ ½ k (L − L0)² over its structural and
  // bending springs plus the gas's isothermal work nRT ln(V0 / V) (0 without a gas). Read from
  // positions only, the same for every backend; the energy damping and friction dissipated is
  // not in it (no backend-independent measure of it exists).
  double elastic_energy = 0.0;
};

struct MaterialReading {
  double max_spring_strain = 0.0;  // max over structural springs of (L − L0)/L0 (tension > 0)
  std::int32_t worst_spring = -1;  // index into model.springs
  double volume = 0.0;             // m³, by the model's volume method
  double volume_ratio = 1.0;       // V / V0
  // The step against the obstacles. measure_material leaves it empty; whoever has the step's
  // segments fills it (follow_segment with FollowLimits::obstacles, the run's step recorder).
  PenetrationReading penetration;
  // The soft obstacles' readings, in Simulator order (empty in a world without any, and from
  // measure_material: the follow layer's soft-world watch fills them).
  std::vector<SoftObstacleReading> soft_obstacles;
  // The first obstacle whose limits the step broke (check_soft_obstacles), -1: none.
  std::int32_t broken_obstacle = -1;
  // A volumetric body's elements (measure_elements, sim/element_strain.hpp); the defaults (0, 1,
  // -1) for a pressure body.
  double max_principal_strain = 0.0;      // max over elements of |σ − 1|
  std::int32_t worst_element = -1;        // index into model.tets
  double min_element_volume_ratio = 1.0;  // min over elements of det F = V/V0
  std::int32_t smallest_element = -1;     // index into model.tets
};

MaterialReading measure_material(const SoftBodyModel& model, std::span<const Vec3> positions);

struct MaterialLimits {
  double max_spring_strain = 0.5;
  double min_volume_ratio = 0.5;
  double max_principal_strain = 0.5;      // volumetric bodies only
  double min_element_volume_ratio = 0.2;  // volumetric bodies only
};

// kTunnelled: a node passed through an obstacle in the step (reading.penetration.tunnelled).
// kSoftObstacleStrain / kSoftObstacleVolume: a soft obstacle broke its own limits
// (reading.broken_obstacle says which).
enum class MaterialViolation {
  kNone,
  kSpringStrain,
  kVolumeLoss,
  kTunnelled,
  kSoftObstacleStrain,
  kSoftObstacleVolume,
  kPrincipalStrain,  // a volumetric body's element past max_principal_strain
  kElementVolume     // a volumetric body's element below min_element_volume_ratio (or inverted)
};

// The first limit the reading breaks: tunnelling first (a body through a wall makes its strain
// and volume meaningless), then strain, then volume, then (volumetric bodies) an element's volume
// ratio (an inverted element makes its strain meaningless), then principal strain.
MaterialViolation check_material(const MaterialReading& reading, const MaterialLimits& limits);

// The soft obstacle `model` at `positions` (SoftObstacleReading's definitions). An open mesh
// (an edge with one face: a sheet) has volume ratio 1 and no gas energy.
SoftObstacleReading measure_soft_obstacle(const SoftBodyModel& model,
                                          std::span<const Vec3> positions);
// Whether every edge of `faces` is shared by exactly two faces (an enclosed volume).
[[nodiscard]] bool is_closed_surface(std::span<const Face> faces);

// The limit a soft obstacle's reading breaks: kSoftObstacleStrain, then kSoftObstacleVolume; an
// unset limit cannot be broken (kNone).
MaterialViolation check_soft_obstacle(const SoftObstacleReading& reading,
                                      const SoftObstacleLimits& limits);

// The honest penetration of one step, from each node's step segment: `before` and `after` are
// the positions before and after the step (#V each; the same span twice for a state without a
// step). The same measure for every backend, trusting none of them (a backend's own sweeps or
// contact response may have failed). Definitions:
//
// - A node *tunnelled* when its segment entered an obstacle (ObstacleField::sweep: the first
//   crossing of a solid's surface from outside, or of a two-sided sheet from either side) and its
//   end point is not inside that obstacle (ObstacleField::inside): it came out on the far side of
//   a solid, or ended on the other side of a sheet (for a sheet every crossing counts). The end
//   point must lie more than kTunnelSlack behind the entry face's plane, so a node that slides
//   along a face or lands exactly on a sheet is not counted. A node that enters a static solid
//   and stays inside is remembered (PenetrationScratch::entries): when a later step takes it out
//   through a face whose outward normal is turned more than 90° from its entry face's, it
//   tunnelled in that step (a penalty contact that lets a body sink through a thin box slowly).
// - A node's *penetration*: for a tunnelled node, the distance from its entry point to its end
//   point (it is at least that far on the wrong side); otherwise its depth inside the obstacles
//   that contain it (−signed distance of contacts(after, margin)): planes, boxes and spheres at
//   any depth, solid mesh parts when their surface is within 2·margin (contacts()'s reach), or
//   at any depth when the node entered the part in this step. A node resting within the margin
//   outside a surface penetrates nothing.
//
// `margin` (m): the run layer passes simulation.contact_margin. Cost (docs/performance.md,
// "Penetration monitor"): one bounds pass over the nodes and one gather() over the body's swept
// box; a body far from every obstacle costs nothing more. Otherwise per node one contacts and one
// sweep query, against the gathered candidates whose bounds reach its segment when they are few,
// through the hierarchy when not; triangles enter the depth query only where a solid mesh part is
// near (a sheet holds no inside); the inside test only for a node whose segment entered
// something. `scratch` keeps buffers between calls (nothing is allocated once they have grown).
inline constexpr double kTunnelSlack = 1e-9;  // m
// A node that ended a step inside a static obstacle it entered from outside: where and through
// which face (outward normal, unit), and where the node was at the end of the last step judged.
// A node that leaves later through a face turned away from this one by more than 90° (a thin
// box's far side, a sphere's far half) tunnelled, however many steps it took.
struct ObstacleEntry {
  std::int32_t obstacle = -1;  // -1: not inside anything it entered
  Vec3 point;                  // m, the entry point
  Vec3 normal;                 // the entry face's outward normal
  Vec3 last;                   // m, the node at the end of the last judged step
};
struct PenetrationScratch {
  FieldCandidates candidates;
  std::vector<Vec3> bounds;
  std::vector<std::int32_t> near;
  std::vector<ObstacleHit> hits;
  std::vector<MovingHit> moving_hits;
  // Per node, carried from step to step (the multi-step tunnelling test). A step whose `before`
  // is not where the last one ended (a restore, another body) forgets the node's entry.
  std::vector<ObstacleEntry> entries;
  std::vector<ObstacleHit> start_hits;
};
// The moving obstacles of the step (may be null) and the step's clock, t0 → t1 (s): each node's
// segment is judged in each moving obstacle's frame by the same definitions.
struct MovingStep {
  const MovingObstacles* obstacles = nullptr;
  double t0 = 0.0;
  double t1 = 0.0;
};
void measure_penetration(const ObstacleField& field, std::span<const Vec3> before,
                         std::span<const Vec3> after, double margin, PenetrationReading& out,
                         PenetrationScratch& scratch, const MovingStep& moving = {});
[[nodiscard]] PenetrationReading measure_penetration(const ObstacleField& field,
                                                     std::span<const Vec3> before,
                                                     std::span<const Vec3> after,
                                                     double margin = 0.0);

// Deepest node inside an obstacle (m, ≥ 0): max over nodes of −signed_distance for every obstacle
// that contains it (solids; one-sided meshes: behind a face). Blind to a node that went through
// an obstacle (it reads as outside): the run layer uses measure_penetration.
double max_penetration(const ObstacleField& field, std::span<const Vec3> positions);

// Mass-weighted centroid, kg-weighted mean of positions (m).
Vec3 mass_centroid(const SoftBodyModel& model, std::span<const Vec3> positions);
// The centroid's velocity: the kg-weighted mean of `velocities` (#V, m/s).
Vec3 mean_velocity(const SoftBodyModel& model, std::span<const Vec3> velocities);

}  // namespace softplan
