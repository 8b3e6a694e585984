#include "sim/bullet/bullet_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace softplan::bullet {

namespace {

double compounding(int iterations, std::size_t node_count, const LinkCalibration& c) {
  return c.a0 + (c.b0 + c.b1 * static_cast<double>(iterations - 1)) /
                    static_cast<double>(std::max<std::size_t>(1, node_count));
}

// kLST/(1 − a·kLST) = 2 dt² k / (C0 · n · m_node): the calibration law solved for kLST.
double solve_link_stiffness(double stiffness, int iterations, double node_mass, double dt, double a,
                            const LinkCalibration& c) {
  const double target =
      2.0 * dt * dt * stiffness / (c.c0 * static_cast<double>(iterations) * node_mass);
  return target / (1.0 + a * target);
}

// The fastest a prescribed obstacle motion moves (m/s).
double peak_speed(const ObstacleMotion& m) {
  switch (m.kind) {
    case MotionKind::kNone:
      return 0.0;
    case MotionKind::kLinear:
      return norm(m.velocity);
    case MotionKind::kOscillate:
      return m.period > 0.0 ? norm(m.amplitude) * 2.0 * std::numbers::pi / m.period : 0.0;
    case MotionKind::kKeyframes:
      break;
  }
  double fastest = 0.0;
  for (std::size_t i = 1; i < m.times.size() && i < m.offsets.size(); ++i) {
    const double span = m.times[i] - m.times[i - 1];
    if (span > 0.0) fastest = std::max(fastest, norm(m.offsets[i] - m.offsets[i - 1]) / span);
  }
  return fastest;
}

}  // namespace

double equivalent_link_stiffness(double link_stiffness, int iterations, double node_mass,
                                 std::size_t node_count, double dt,
                                 const LinkCalibration& calibration) {
  const double a = compounding(iterations, node_count, calibration);
  return calibration.c0 / (1.0 - a * link_stiffness) * static_cast<double>(iterations) *
         link_stiffness * node_mass / (2.0 * dt * dt);
}

double link_stiffness_for_iterations(double stiffness, int iterations, double node_mass,
                                     std::size_t node_count, double dt,
                                     const LinkCalibration& calibration) {
  const double a = compounding(iterations, node_count, calibration);
  return std::clamp(solve_link_stiffness(stiffness, iterations, node_mass, dt, a, calibration), 0.0,
                    kMaxLinkStiffness);
}

LinkMapping map_spring_stiffness(double stiffness, double node_mass, std::size_t node_count,
                                 double dt, const LinkCalibration& calibration) {
  LinkMapping mapping;
  mapping.saturated = true;
  for (int n = 1; n <= kMaxPositionIterations; ++n) {
    const double a = compounding(n, node_count, calibration);
    const double link = solve_link_stiffness(stiffness, n, node_mass, dt, a, calibration);
    mapping.iterations = n;
    if (link <= kMaxLinkStiffness && a * link <= kMaxCompounding) {
      mapping.link_stiffness = link;
      mapping.saturated = false;
      break;
    }
    mapping.link_stiffness = std::min(kMaxLinkStiffness, kMaxCompounding / a);
  }
  mapping.achieved_stiffness = equivalent_link_stiffness(mapping.link_stiffness, mapping.iterations,
                                                         node_mass, node_count, dt, calibration);
  return mapping;
}

double damping_coefficient(double drag, double dt) {
  return drag > 0.0 ? -std::expm1(-drag * dt) : 0.0;
}

double predicted_inflation(const SoftBodyModel& model, double stiffness_scale) {
  double stiffness_moment = 0.0;  // Σ k L0², N·m
  for (const Spring& s : model.springs)
    stiffness_moment += s.stiffness * s.rest_length * s.rest_length;
  stiffness_moment *= stiffness_scale;
  if (!(stiffness_moment > 0.0) || !(model.gas_amount > 0.0)) return 1.0;
  const double c = 3.0 * model.gas_amount / stiffness_moment;
  const double s = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * c));
  return s * s * s;
}

double impact_ratio(double speed, const SoftBodyModel& model) {
  if (!(model.gas_amount > 0.0)) return 0.0;
  return 0.5 * model.total_mass * speed * speed / model.gas_amount;
}

BulletParameters map_parameters(const Scene& scene, const SoftBodyModel& model) {
  BulletParameters p = map_parameters(scene.simulation, model);
  // The body's own speed plus the fastest obstacle's bound on the closing speed of an impact.
  double speed = norm(scene.body.velocity);
  double obstacle_speed = 0.0;
  for (const Obstacle& o : scene.obstacles) {
    obstacle_speed = std::max(obstacle_speed, peak_speed(o.motion));
  }
  speed += obstacle_speed;
  const double ratio = impact_ratio(speed, model);
  if (ratio > kMaxImpactRatio) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "at %.3g m/s the body's kinetic energy is %.0f times its gas's nRT (more than "
                  "%.0f): a head-on impact crushes it flat, where Bullet's result depends on the "
                  "step and may turn the body inside out (docs/backends.md, \"Impacts\"); a "
                  "slower start, more gas or a smaller dt",
                  speed, ratio, kMaxImpactRatio);
    p.notices.emplace_back(text);
  }
  return p;
}

int substeps_for(double dt, double fastest_speed, double acceleration, double max_travel,
                 int max_substeps) {
  if (!(max_travel > 0.0) || !std::isfinite(max_travel)) return 1;
  const double travel = fastest_speed * dt + 0.5 * acceleration * dt * dt;
  if (!(travel > max_travel)) return 1;
  if (!std::isfinite(travel)) return max_substeps;
  return static_cast<int>(std::min<double>(max_substeps, std::ceil(travel / max_travel)));
}

BulletParameters map_parameters(const SimulationSettings& sim, const SoftBodyModel& model) {
  BulletParameters p;
  const double node_count = static_cast<double>(std::max<std::size_t>(1, model.node_count()));
  p.node_mass = model.total_mass / node_count;

  // The model's springs carry the scene's stiffness; Bullet has one material per link class, so
  // the mean is used (all structural springs share body.stiffness).
  double structural = 0.0;
  for (const Spring& s : model.springs) structural += s.stiffness;
  structural /= static_cast<double>(std::max<std::size_t>(1, model.springs.size()));
  p.links = map_spring_stiffness(structural, p.node_mass, model.node_count(), sim.dt);
  if (p.links.saturated) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "body.stiffness %g N/m needs more than %d Bullet position iterations at this "
                  "dt; the Bullet body is softer (%.3g N/m)",
                  structural, kMaxPositionIterations, p.links.achieved_stiffness);
    p.notices.emplace_back(text);
  }
  if (!model.bending_springs.empty()) {
    double bending = 0.0;
    for (const Spring& s : model.bending_springs) bending += s.stiffness;
    bending /= static_cast<double>(model.bending_springs.size());
    p.bending_link_stiffness = link_stiffness_for_iterations(
        bending, p.links.iterations, p.node_mass, model.node_count(), sim.dt);
  }
  p.damping = damping_coefficient(sim.drag, sim.dt);
  p.pressure = model.gas_amount;
  p.body_friction = std::clamp(model.friction, 0.0, 1.0);
  // Bullet bodies rest at their margin above a surface; the scene's contact margin plays the
  // same role natively. A zero margin makes Bullet's SDF contact miss nodes entirely.
  p.collision_margin = std::max(sim.contact_margin, 1e-4);

  if (model.volume_method != VolumeMethod::kExact) {
    p.notices.emplace_back(
        "body.volume_method: Bullet's pressure always uses the exact enclosed volume");
  }
  if (sim.integrator != Integrator::kSemiImplicitEuler) {
    p.notices.emplace_back(
        "simulation.integrator: Bullet integrates with its own symplectic Euler and "
        "position-based links");
  }
  if (sim.contact_mode == ContactMode::kRepulsion) {
    p.notices.emplace_back(
        "simulation.contact_mode: Bullet resolves contacts by projection, not by repulsion");
  }
  // From the stiffness the links reach: a capped body is softer and inflates further than the
  // scene's stiffness says (1e6 N/m reached as 1.7e3 N/m, nRT 600 J: V/V0 2.90 predicted, 2.56
  // settled; the scene's stiffness predicts 1.00: docs/backends.md, "Warnings and --strict").
  const double reached = structural > 0.0 ? p.links.achieved_stiffness / structural : 1.0;
  const double inflation = predicted_inflation(model, std::min(1.0, reached));
  if (inflation > kCalibratedInflation) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "the body is predicted to inflate to V/V0 %.2f; beyond %.1f Bullet's settled "
                  "inflation falls short of the native backend's by more than 2%% (-10%% at 3.0; "
                  "docs/backends.md)",
                  inflation, kCalibratedInflation);
    p.notices.emplace_back(text);
  }
  if (model.restitution > 0.0) {
    p.notices.emplace_back("body.restitution: Bullet's soft contacts are inelastic");
  }
  return p;
}

}  // namespace softplan::bullet
