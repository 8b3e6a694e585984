#pragma once
// The point-robot planner's view of the scene's soft obstacles (docs/planning.md, "Deformation
// cost"): each obstacle's rest mesh, placed where the simulator places it, as a solid (a closed
// mesh) or a two-sided sheet (a cloth), and an estimate of the elastic energy the body does to it
// when its centroid passes a point or moves along a straight edge.
//
// The body is a ball of its bounding radius r around the point robot. At a point c its overlap
// with an obstacle is the depth δ = r − d(c), d the signed distance from c to the obstacle's rest
// surface (unsigned for a sheet), capped at 2r (the whole ball inside); the energy there is
// indentation_energy(δ), and an edge's energy is the integral of that energy along it per body
// diameter, sampled at the motion resolution. Deterministic: no randomness, a fixed sampling.
// No OMPL here.

#include <memory>
#include <vector>

#include "scene/obstacle_field.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/geometry/vec3.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

// What the estimate needs of one soft obstacle.
struct SoftMaterial {
  double stiffness = 0.0;    // N/m, the structural springs' constant
  double gas_amount = 0.0;   // nRT, J; 0: no gas (a cloth, an open blob)
  double rest_volume = 0.0;  // m³, closed obstacles with gas
};

// The membrane term's scale: a sheet pressed by a ball does not wrap the ball's cap as the term
// assumes, it sags over a much wider area at a much smaller strain. Measured on an anchored drum
// (docs/planning.md, "Deformation cost"): the unscaled term was 35–200 times the simulated
// energy at depths 0.05–0.25 m; scaled by this it is 0.35–2 times.
inline constexpr double kMembraneCalibration = 0.01;

// Whether the obstacle holds gas (a closed mesh with gas_amount > 0).
[[nodiscard]] bool pressurised(const SoftMaterial& material);

// J: the elastic energy of an obstacle of `material` indented to `depth` (m) by a ball of radius
// `radius` (m) (docs/planning.md, "Deformation cost"): a pressurised obstacle's gas compressed by
// the ball's cap inside it; without gas, the membrane stretched over the contact cap. 0 for
// depth ≤ 0; non-decreasing in depth and in stiffness (which a pressurised obstacle's estimate
// does not depend on); finite for any finite input.
[[nodiscard]] double indentation_energy(double depth, double radius, const SoftMaterial& material);

// The rest mesh of scene.soft_obstacles[index] where the simulator puts it: turned by its
// rotation about the origin (the rest centroid), then moved to body.position (as
// build_soft_obstacle_model places it).
[[nodiscard]] TriMesh placed_soft_obstacle_mesh(const SoftObstacle& obstacle);

class DeformationEstimate {
 public:
  // The scene's soft obstacles, for a body of the scene's bounding radius (scene.body's rest mesh;
  // body.radius when it has none).
  explicit DeformationEstimate(const Scene& scene);
  // The same for a body of `body_radius` (m) among `obstacles` (tests).
  DeformationEstimate(const std::vector<SoftObstacle>& obstacles, double body_radius);

  [[nodiscard]] bool empty() const { return materials_.empty(); }
  [[nodiscard]] std::size_t size() const { return materials_.size(); }
  [[nodiscard]] double body_radius() const { return radius_; }

  // What `planner.soft_obstacles: avoid` asks: p is at least `clearance` from every placed rest
  // mesh and inside none (as ObstacleField::is_clear for a rigid mesh obstacle).
  [[nodiscard]] bool is_clear(const Vec3& p, double clearance) const;
  // m: the distance from p to the nearest placed rest mesh (negative inside a closed one), at most
  // `horizon` (the max_clearance sampler's view of the soft obstacles).
  [[nodiscard]] double distance(const Vec3& p, double horizon) const;

  // m: how deep the body centred at c overlaps obstacle `i`, in [0, 2r].
  [[nodiscard]] double depth(std::size_t i, const Vec3& c) const;
  // Whether the body centred at c is predicted to keep every soft obstacle within its `limits`:
  // the membrane strain of the indentation (the energy model's, scaled by √kMembraneCalibration as
  // its energy is by kMembraneCalibration) at most max_spring_strain, and V/V0 after the ball's
  // cap is pushed in at least min_volume_ratio. True for an obstacle without limits. The planner
  // treats a point that fails it as an obstacle: a route that would damage the world is not
  // planned (docs/planning.md, "Deformation cost").
  [[nodiscard]] bool within_limits(const Vec3& c) const;
  // J: indentation_energy summed over the obstacles at c.
  [[nodiscard]] double point_energy(const Vec3& c) const;
  // J: the energy of moving the body's centre straight from p to q: (1 / 2r) ∫ point_energy ds by
  // the midpoint rule on ⌈|q − p| / resolution⌉ equal pieces; 0 without leaving the edge's
  // bounding test when the edge passes no obstacle's bounding sphere within r.
  [[nodiscard]] double edge_energy(const Vec3& p, const Vec3& q, double resolution) const;

 private:
  struct Bound {
    Vec3 center;
    double radius = 0.0;
  };
  std::vector<SoftMaterial> materials_;
  std::vector<SoftObstacleLimits> limits_;  // per obstacle: its `limits`
  std::vector<Bound> bounds_;               // per obstacle: a sphere around its placed rest mesh
  std::vector<ObstacleField> fields_;       // per obstacle: its placed rest mesh, a kMesh obstacle
  double radius_ = 0.0;
};

// The scene's body radius as the estimate takes it: the largest distance of a rest-mesh vertex
// from the origin (the mesh is centred there), body.radius when the mesh is empty.
[[nodiscard]] double planning_body_radius(const Scene& scene);

}  // namespace softplan
