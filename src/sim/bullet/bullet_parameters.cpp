#include "sim/bullet/bullet_parameters.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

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

// One tet edge and the volume of one element that holds it.
struct EdgeShare {
  std::int32_t i = 0;
  std::int32_t j = 0;
  double volume = 0.0;  // m³
};

// What Bullet's tet body does only roughly, as the run's warnings (docs/backends.md, "Volumetric
// bodies on Bullet", has the measurements each figure comes from).
// What either kind of body loses to Bullet's own integration and contact handling.
void add_integration_notices(const SimulationSettings& sim, BulletParameters& p) {
  if (sim.integrator != Integrator::kSemiImplicitEuler) {
    p.notices.emplace_back(
        "simulation.integrator: Bullet integrates with its own symplectic Euler and "
        "position-based links");
  }
  if (sim.contact_mode == ContactMode::kRepulsion) {
    p.notices.emplace_back(
        "simulation.contact_mode: Bullet resolves contacts by projection, not by repulsion");
  }
  // `auto` asks for nothing in particular; a count above 1 is a request Bullet cannot honour.
  if (sim.threads > 1) {
    p.notices.emplace_back("simulation.threads " + std::to_string(sim.threads) +
                           ": Bullet steps on one thread (the result is the same)");
  }
}

void add_volumetric_notices(const SimulationSettings& sim, const SoftBodyModel& model,
                            BulletParameters& p) {
  char text[400];
  if (p.poisson_reached > model.poisson_ratio + 1e-3) {
    std::snprintf(text, sizeof text,
                  "body.material.poisson_ratio %.3g: this mesh's Bullet links alone contract "
                  "sideways as a material of Poisson's ratio %.3g, and a volume force can only "
                  "raise it; the Bullet body keeps E with ν %.3g",
                  model.poisson_ratio, p.poisson_reached, p.poisson_reached);
    p.notices.emplace_back(text);
  }
  if (p.volume_capped) {
    std::snprintf(text, sizeof text,
                  "body.material.poisson_ratio %.3g: the volume stiffness that gives it (%.3g Pa) "
                  "is capped at %.3g Pa, the most an explicit Bullet step of this dt keeps "
                  "stable; the Bullet body is more compressible (a smaller dt)",
                  model.poisson_ratio, p.volume_stiffness_asked, p.volume_stiffness);
    p.notices.emplace_back(text);
  }
  p.notices.emplace_back(
      "body.material: on Bullet a tet body is links along its tet edges (E) plus a per-tet "
      "volume force (ν); links resist shear only through the element diagonals, so ν and the "
      "shear response depend on the mesh (a lattice tet_box contracts sideways less than asked: "
      "docs/backends.md, \"Volumetric bodies on Bullet\")");
  if (model.elastic_model == ElasticModel::kNeoHookean) {
    p.notices.emplace_back(
        "body.material.model neo_hookean: Bullet's links are linear springs along the tet "
        "edges; large compressions differ from the native Neo-Hookean body");
  }
  if (model.elastic_damping > 0.0) {
    p.notices.emplace_back(
        "body.material.damping: Bullet's links have no Kelvin-Voigt damping (simulation.drag "
        "damps the Bullet body)");
  }
  if (p.links.saturated) {
    std::snprintf(text, sizeof text,
                  "body.material.youngs_modulus %g Pa needs more than %d Bullet position "
                  "iterations at this dt; the Bullet body is softer (its stiffest link reaches "
                  "%.3g of its stiffness)",
                  model.youngs_modulus, kMaxPositionIterations,
                  p.tet_links.empty() ? 1.0 : p.links.achieved_stiffness / p.links_target);
    p.notices.emplace_back(text);
  }
  add_integration_notices(sim, p);
  if (model.restitution > 0.0) {
    p.notices.emplace_back("body.restitution: Bullet's soft contacts are inelastic");
  }
}

// The volumetric counterpart of map_parameters: links from the tet edges, no gas.
BulletParameters map_volumetric(const SimulationSettings& sim, const SoftBodyModel& model) {
  BulletParameters p;
  const std::size_t nodes = std::max<std::size_t>(1, model.node_count());
  p.node_mass = model.total_mass / static_cast<double>(nodes);
  p.tet_links = tet_edge_springs(model);
  const TetElasticSplit split = tet_elastic_split(model, p.tet_links);
  for (Spring& s : p.tet_links) s.stiffness *= split.link_scale;
  const double stable = max_volume_stiffness(model, sim.dt);
  p.volume_stiffness_asked = split.volume_stiffness;
  p.volume_stiffness = std::min(split.volume_stiffness, stable);
  p.volume_capped = split.volume_stiffness > stable;
  p.poisson_reached = split.poisson_reached;
  // The link asking the most of a pass (k over its node mass) fixes the shared iteration count.
  std::size_t hardest = 0;
  double most = -1.0;
  std::vector<double> link_mass(p.tet_links.size());
  for (std::size_t e = 0; e < p.tet_links.size(); ++e) {
    const Spring& s = p.tet_links[e];
    link_mass[e] = link_node_mass(model.inverse_masses[static_cast<std::size_t>(s.i)],
                                  model.inverse_masses[static_cast<std::size_t>(s.j)]);
    const double demand = link_mass[e] > 0.0 ? s.stiffness / link_mass[e] : 0.0;
    if (demand > most) {
      most = demand;
      hardest = e;
    }
  }
  if (!p.tet_links.empty() && link_mass[hardest] > 0.0) {
    p.links_target = p.tet_links[hardest].stiffness;
    p.links = map_spring_stiffness(p.links_target, link_mass[hardest], nodes, sim.dt);
  }
  // A link between two fixed nodes moves nothing whatever its kLST, but Bullet divides by kLST
  // (its constant (w_a + w_b)/kLST): such links, and any a zero stiffness would give 0, get a
  // positive one.
  p.tet_link_stiffness.resize(p.tet_links.size());
  for (std::size_t e = 0; e < p.tet_links.size(); ++e) {
    const double own = link_mass[e] > 0.0 ? link_stiffness_for_iterations(
                                                p.tet_links[e].stiffness, p.links.iterations,
                                                link_mass[e], nodes, sim.dt)
                                          : kMaxLinkStiffness;
    p.tet_link_stiffness[e] = std::max(own, kMinLinkStiffness);
  }
  p.damping = damping_coefficient(sim.drag, sim.dt);
  p.pressure = 0.0;
  p.body_friction = std::clamp(model.friction, 0.0, 1.0);
  p.collision_margin = std::max(sim.contact_margin, 1e-4);
  add_volumetric_notices(sim, model, p);
  return p;
}

// A symmetric 6×6 stiffness in Voigt order xx, yy, zz, yz, zx, xy (engineering shears).
using Stiffness6 = std::array<std::array<double, 6>, 6>;

// C = (1/V) Σ k_e L_e² n⊗n⊗n⊗n over the links (V the model's rest volume): the stiffness of
// links that follow a uniform strain (the affine, Cauchy–Born response).
Stiffness6 affine_stiffness(const SoftBodyModel& model, const std::vector<Spring>& links) {
  Stiffness6 c{};
  double volume = 0.0;
  for (const double v : model.rest_tet_volumes) volume += v;
  if (!(volume > 0.0)) return c;
  for (const Spring& s : links) {
    const Vec3 d = model.rest_positions[static_cast<std::size_t>(s.j)] -
                   model.rest_positions[static_cast<std::size_t>(s.i)];
    if (!(s.rest_length > 0.0)) continue;
    const Vec3 n = d / s.rest_length;
    // The link's strain along n is Σ_I n_I ε_I with these factors (shears engineering).
    const std::array<double, 6> f = {n.x * n.x, n.y * n.y, n.z * n.z,
                                     n.y * n.z, n.z * n.x, n.x * n.y};
    const double w = s.stiffness * s.rest_length * s.rest_length / volume;
    for (int a = 0; a < 6; ++a) {
      for (int b = 0; b < 6; ++b) {
        c[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] +=
            w * f[static_cast<std::size_t>(a)] * f[static_cast<std::size_t>(b)];
      }
    }
  }
  return c;
}

// Solves m·x = rhs by Gaussian elimination with partial pivoting (m 6×6, regular).
std::array<double, 6> solve6(Stiffness6 m, std::array<double, 6> rhs) {
  for (std::size_t col = 0; col < 6; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < 6; ++r) {
      if (std::fabs(m[r][col]) > std::fabs(m[pivot][col])) pivot = r;
    }
    std::swap(m[col], m[pivot]);
    std::swap(rhs[col], rhs[pivot]);
    if (m[col][col] == 0.0) return {};
    for (std::size_t r = col + 1; r < 6; ++r) {
      const double factor = m[r][col] / m[col][col];
      for (std::size_t k = col; k < 6; ++k) m[r][k] -= factor * m[col][k];
      rhs[r] -= factor * rhs[col];
    }
  }
  std::array<double, 6> x{};
  for (std::size_t row = 6; row-- > 0;) {
    double sum = rhs[row];
    for (std::size_t k = row + 1; k < 6; ++k) sum -= m[row][k] * x[k];
    x[row] = sum / m[row][row];
  }
  return x;
}

struct UniaxialResponse {
  double youngs = 0.0;   // Pa, mean over the axes of σ/ε along the load
  double poisson = 0.0;  // mean over the axes of −ε_across/ε_along
};

// The response of C + kappa·(I⊗I) to a unit uniaxial stress along x, y and z, averaged.
UniaxialResponse uniaxial_response(Stiffness6 c, double kappa) {
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = 0; b < 3; ++b) c[a][b] += kappa;
  }
  UniaxialResponse mean;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    std::array<double, 6> load{};
    load[axis] = 1.0;
    const std::array<double, 6> strain = solve6(c, load);
    if (!(strain[axis] > 0.0)) return {};
    mean.youngs += 1.0 / strain[axis] / 3.0;
    mean.poisson -= (strain[(axis + 1) % 3] + strain[(axis + 2) % 3]) / (2.0 * strain[axis]) / 3.0;
  }
  return mean;
}

}  // namespace

std::vector<Spring> tet_edge_springs(const SoftBodyModel& model) {
  std::vector<EdgeShare> shares;
  shares.reserve(model.tets.size() * 6);
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const Tet& tet = model.tets[t];
    const double volume = t < model.rest_tet_volumes.size() ? model.rest_tet_volumes[t] : 0.0;
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) {
        const std::int32_t u = tet[static_cast<std::size_t>(a)];
        const std::int32_t v = tet[static_cast<std::size_t>(b)];
        shares.push_back({std::min(u, v), std::max(u, v), volume});
      }
    }
  }
  std::sort(shares.begin(), shares.end(), [](const EdgeShare& x, const EdgeShare& y) {
    return x.i != y.i ? x.i < y.i : x.j < y.j;
  });
  std::vector<Spring> springs;
  for (std::size_t k = 0; k < shares.size();) {
    Spring s;
    s.i = shares[k].i;
    s.j = shares[k].j;
    double volume = 0.0;
    for (; k < shares.size() && shares[k].i == s.i && shares[k].j == s.j; ++k)
      volume += shares[k].volume;
    s.rest_length = norm(model.rest_positions[static_cast<std::size_t>(s.j)] -
                         model.rest_positions[static_cast<std::size_t>(s.i)]);
    s.stiffness =
        s.rest_length > 0.0 ? model.youngs_modulus * volume / (s.rest_length * s.rest_length) : 0.0;
    springs.push_back(s);
  }
  return springs;
}

TetElasticSplit tet_elastic_split(const SoftBodyModel& model, const std::vector<Spring>& links) {
  TetElasticSplit split;
  const Stiffness6 links_c = affine_stiffness(model, links);
  const double e = model.youngs_modulus;
  const double target = model.poisson_ratio;
  if (!(e > 0.0)) return split;
  // ν of C + r·E·(I⊗I) grows with r; bisect r on [0, 1e4] (ν 0.4999 needs r ≈ 1.7e3).
  UniaxialResponse at_zero = uniaxial_response(links_c, 0.0);
  split.poisson_reached = at_zero.poisson;
  if (!(at_zero.youngs > 0.0)) return split;
  double lo = 0.0;
  double hi = 1e4;
  if (target > at_zero.poisson) {
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      (uniaxial_response(links_c, mid * e).poisson < target ? lo : hi) = mid;
    }
  }
  const double r = target > at_zero.poisson ? 0.5 * (lo + hi) : 0.0;
  const UniaxialResponse fitted = uniaxial_response(links_c, r * e);
  split.link_scale = e / fitted.youngs;
  split.volume_stiffness = r * e * split.link_scale;
  split.poisson_reached = fitted.poisson;
  return split;
}

double max_volume_stiffness(const SoftBodyModel& model, double dt) {
  double cap = std::numeric_limits<double>::infinity();
  const auto& x = model.rest_positions;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const Tet& tet = model.tets[t];
    const auto at = [&](int k) {
      return x[static_cast<std::size_t>(tet[static_cast<std::size_t>(k)])];
    };
    const Vec3 b = at(1) - at(0);
    const Vec3 c = at(2) - at(0);
    const Vec3 d = at(3) - at(0);
    const std::array<Vec3, 4> grad = {-(cross(c, d) + cross(d, b) + cross(b, c)) / 6.0,
                                      cross(c, d) / 6.0, cross(d, b) / 6.0, cross(b, c) / 6.0};
    double weighted = 0.0;  // Σ w_j |∂V/∂x_j|², m⁴/kg
    for (int k = 0; k < 4; ++k) {
      weighted += model.inverse_masses[static_cast<std::size_t>(tet[static_cast<std::size_t>(k)])] *
                  squared_norm(grad[static_cast<std::size_t>(k)]);
    }
    if (!(weighted > 0.0)) continue;
    const double volume = model.rest_tet_volumes[t];
    cap = std::min(cap, kVolumeStepLimit * kVolumeStepLimit * volume / (dt * dt * weighted));
  }
  return cap;
}

double link_node_mass(double inverse_mass_a, double inverse_mass_b) {
  const double w = inverse_mass_a + inverse_mass_b;
  return w > 0.0 ? 2.0 / w : 0.0;
}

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
  if (model.volumetric()) return map_volumetric(sim, model);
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
  add_integration_notices(sim, p);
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
