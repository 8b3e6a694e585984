#pragma once
// Soft worlds built in code for the backends' tests (the Bullet soft-world tests and the
// cross-backend parity test): two free balls meeting head-on, a ball on an anchored pillow, a
// curtain in a doorway. Also what the tests measure on them: momentum over every body, centroid
// velocities, and the robot nodes that cross a soft surface within a step.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/material_monitor.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::soft_world {

// The robot's material, shared by the obstacles of the scenes below unless they say otherwise.
inline BodySettings ball_material(double mass = 1.0) {
  BodySettings body;
  body.mass = mass;
  body.stiffness = 1000.0;
  body.damping = 0.05;
  body.gas_amount = 10.0;
  return body;
}

inline SoftObstacle soft_obstacle(std::string name, const BodySettings& material, TriMesh mesh,
                                  const Vec3& position) {
  SoftObstacle o;
  o.name = std::move(name);
  o.body = material;
  o.body.mesh = std::move(mesh);
  o.body.position = position;
  o.location = {"<soft world>", 1, 1};
  return o;
}

inline Scene base_scene(const std::string& backend) {
  Scene scene;
  scene.source_path = "<soft world>";
  scene.world.gravity = {0, 0, 0};
  scene.simulation.backend = backend;
  scene.simulation.dt = 1.0 / 600.0;
  scene.simulation.drag = 0.0;
  return scene;
}

// Two equal level-2 balls (162 nodes, R 0.3 m, 1 kg) 0.1 m apart along x, closing at 2·speed.
inline Scene head_on_scene(const std::string& backend, double speed = 1.0) {
  Scene scene = base_scene(backend);
  scene.body = ball_material();
  scene.body.mesh = make_icosphere(2, 0.3);
  scene.body.position = {-0.35, 0, 0};
  scene.body.velocity = {speed, 0, 0};
  SoftObstacle other =
      soft_obstacle("other_ball", ball_material(), make_icosphere(2, 0.3), {0.35, 0, 0});
  other.body.velocity = {-speed, 0, 0};
  scene.soft_obstacles.push_back(std::move(other));
  return scene;
}

// A ball (R 0.25 m) dropped from 0.15 m above a pillow: a pressurised ellipsoid (semi-axes 0.5,
// 0.2, 0.5 m, 642 nodes, 2 kg) whose bottom nodes (y < 0.05 m) are anchored, over a floor.
inline Scene pillow_scene(const std::string& backend) {
  Scene scene = base_scene(backend);
  scene.world.gravity = {0, -9.81, 0};
  scene.simulation.drag = 6.0;  // settles within the tests' two seconds
  // The pillow's light, stiff nodes need more than explicit integration at this dt on native
  // (semi-implicit Euler blew up in 8 steps); Bullet ignores the key (a notice).
  scene.simulation.integrator = Integrator::kImplicitEuler;
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.normal = {0, 1, 0};
  floor.offset = 0.0;
  floor.name = "floor";
  scene.obstacles.push_back(floor);
  BodySettings pillow = ball_material(2.0);
  pillow.stiffness = 2000.0;
  pillow.gas_amount = 20.0;
  SoftObstacle o = soft_obstacle("pillow", pillow, make_ellipsoid(3, {0.5, 0.2, 0.5}),
                                 {0, 0.2 + scene.simulation.contact_margin, 0});
  o.anchors.push_back({{-1, -1, -1}, {1, 0.05, 1}});
  scene.soft_obstacles.push_back(std::move(o));
  scene.body = ball_material();
  scene.body.mesh = make_icosphere(2, 0.25);
  scene.body.position = {0, 0.4 + 0.25 + 0.15, 0};
  return scene;
}

// The curtain: a doorway 0.9 m wide between two boxes, closed by a sheet (0.9 × 0.8 m, 16 × 16
// quads, 0.2 kg, no gas) hanging from its top edge (anchored) in the plane z = 0; the ball
// (R 0.25 m) starts 0.5 m in front of it at rest on the floor and is pushed through along +z by
// curtain_push() each step.
inline constexpr double kCurtainTop = 0.85;  // m, the sheet's anchored top edge
inline constexpr double kCurtainPush = 6.0;  // N, on the whole ball along +z
inline Scene curtain_scene(const std::string& backend) {
  Scene scene = base_scene(backend);
  scene.world.gravity = {0, -9.81, 0};
  scene.simulation.drag = 0.5;
  // As for the pillow: the cloth's nodes are too light for explicit integration at this dt on
  // native (it blew up in 15 steps); Bullet ignores the key.
  scene.simulation.integrator = Integrator::kImplicitEuler;
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.normal = {0, 1, 0};
  floor.name = "floor";
  scene.obstacles.push_back(floor);
  for (const double side : {-1.0, 1.0}) {
    Obstacle jamb;
    jamb.kind = ObstacleKind::kBox;
    jamb.center = {side * (0.45 + 0.25), 0.6, 0};
    jamb.half_extents = {0.25, 0.6, 0.1};
    jamb.name = side < 0 ? "left_jamb" : "right_jamb";
    scene.obstacles.push_back(jamb);
  }
  BodySettings cloth;
  cloth.mass = 0.2;
  cloth.stiffness = 200.0;
  cloth.damping = 0.02;
  cloth.gas_amount = 0.0;
  // Slightly narrower than the door: the cloth hangs free of the jambs.
  SoftObstacle curtain =
      soft_obstacle("curtain", cloth, make_sheet(0.86, 0.8, 16), {0, kCurtainTop - 0.4, 0});
  curtain.anchors.push_back({{-1, kCurtainTop - 0.01, -0.05}, {1, kCurtainTop + 0.01, 0.05}});
  scene.soft_obstacles.push_back(std::move(curtain));
  scene.body = ball_material();
  scene.body.mesh = make_icosphere(2, 0.25);
  scene.body.position = {0, 0.25 + scene.simulation.contact_margin, -0.5};
  return scene;
}

// The push of the curtain scene, spread evenly over the robot's nodes.
inline std::vector<Vec3> curtain_push(const Simulator& sim) {
  const std::size_t n = sim.positions().size();
  return std::vector<Vec3>(n, Vec3{0, 0, kCurtainPush / static_cast<double>(n)});
}

// Obstacle k's model; throws when there is none (a test then fails with the exception).
inline const SoftBodyModel& obstacle_model(const Simulator& sim, std::size_t k) {
  const SoftBodyModel* model = sim.soft_obstacle_model(k);
  if (model == nullptr) throw std::out_of_range("no soft obstacle " + std::to_string(k));
  return *model;
}

inline Vec3 momentum_of(const SoftBodyModel& model, std::span<const Vec3> velocities) {
  Vec3 p;
  for (std::size_t i = 0; i < velocities.size(); ++i) p += velocities[i] * model.masses[i];
  return p;
}

// Σ m v over the robot and every soft obstacle, kg·m/s.
inline Vec3 total_momentum(const Simulator& sim) {
  Vec3 p = momentum_of(sim.model(), sim.velocities());
  for (std::size_t k = 0; k < sim.soft_obstacle_count(); ++k)
    p += momentum_of(obstacle_model(sim, k), sim.soft_obstacle_velocities(k));
  return p;
}

inline Vec3 centroid_velocity(const SoftBodyModel& model, std::span<const Vec3> velocities) {
  return momentum_of(model, velocities) / model.total_mass;
}

// Counts the moving nodes whose step crosses a moving surface: node x0 → x1 against triangle
// T0 → T1 (each corner moving linearly), a crossing when the node's signed distance to the
// triangle's plane changes sign between the start (x0 against T0) and the end (x1 against T1)
// and, at the moment the linear interpolation of the two distances vanishes, the node lies
// inside the triangle interpolated to that moment. Nodes farther than `reach` from the surface's
// bounds at both ends are skipped.
class CrossingCounter {
 public:
  explicit CrossingCounter(std::vector<Face> faces, double reach = 0.05)
      : faces_(std::move(faces)), reach_(reach) {}

  int count(std::span<const Vec3> x0, std::span<const Vec3> x1, std::span<const Vec3> surface0,
            std::span<const Vec3> surface1) const {
    Vec3 lo = surface0[0];
    Vec3 hi = surface0[0];
    for (const auto* s : {&surface0, &surface1}) {
      for (const Vec3& p : *s) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
    }
    const auto near = [&](const Vec3& p) {
      return p.x >= lo.x - reach_ && p.x <= hi.x + reach_ && p.y >= lo.y - reach_ &&
             p.y <= hi.y + reach_ && p.z >= lo.z - reach_ && p.z <= hi.z + reach_;
    };
    int crossed = 0;
    for (std::size_t i = 0; i < x0.size(); ++i) {
      if (!near(x0[i]) && !near(x1[i])) continue;
      for (const Face& f : faces_) {
        if (crosses(x0[i], x1[i], f, surface0, surface1)) {
          ++crossed;
          break;
        }
      }
    }
    return crossed;
  }

 private:
  static bool crosses(const Vec3& a, const Vec3& b, const Face& f, std::span<const Vec3> s0,
                      std::span<const Vec3> s1) {
    const auto distance = [&](const Vec3& p, std::span<const Vec3> s) {
      const Vec3 n = cross(s[f[1]] - s[f[0]], s[f[2]] - s[f[0]]);
      const double len = norm(n);
      return len > 0 ? dot(p - s[f[0]], n) / len : 0.0;
    };
    const double d0 = distance(a, s0);
    const double d1 = distance(b, s1);
    if (!(d0 * d1 < 0.0)) return false;
    const double t = d0 / (d0 - d1);
    const Vec3 p = a + (b - a) * t;
    const Vec3 c0 = s0[f[0]] + (s1[f[0]] - s0[f[0]]) * t;
    const Vec3 c1 = s0[f[1]] + (s1[f[1]] - s0[f[1]]) * t;
    const Vec3 c2 = s0[f[2]] + (s1[f[2]] - s0[f[2]]) * t;
    const Vec3 n = cross(c1 - c0, c2 - c0);
    const double area2 = dot(n, n);
    if (!(area2 > 0.0)) return false;
    // Barycentric coordinates of p's projection onto the triangle's plane.
    const double u = dot(cross(c2 - c1, p - c1), n) / area2;
    const double v = dot(cross(c0 - c2, p - c2), n) / area2;
    const double w = 1.0 - u - v;
    return u >= 0.0 && v >= 0.0 && w >= 0.0;
  }

  std::vector<Face> faces_;
  double reach_;
};

// Robot nodes that cross obstacle `k`'s surface in one step of `sim` (positions before and
// after the step, the obstacle's too), added up by the caller over a run.
class TunnelWatch {
 public:
  TunnelWatch(const Simulator& sim, std::size_t k)
      : k_(k), counter_(obstacle_model(sim, k).faces) {}
  // Steps sim by dt (after `forces` are set by the caller) and returns the crossings of this step.
  int step(Simulator& sim, double dt) {
    const std::vector<Vec3> x0(sim.positions().begin(), sim.positions().end());
    const std::span<const Vec3> s = sim.soft_obstacle_positions(k_);
    const std::vector<Vec3> s0(s.begin(), s.end());
    sim.step(dt);
    return counter_.count(x0, sim.positions(), s0, sim.soft_obstacle_positions(k_));
  }

 private:
  std::size_t k_;
  CrossingCounter counter_;
};

}  // namespace softplan::soft_world
