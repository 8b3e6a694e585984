#include "sim/native/stable_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "sim/backend_parts.hpp"
#include "sim/native/elastic_kernels.hpp"
#include "sim/native/force_kernels.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

// out = K p (N for p in m): springs −k[ûûᵀ + max(0, 1 − L0/L)(I − ûûᵀ)] as a stiffness (sign
// flipped to the positive form), the gas law's Jacobian, the contact stiffness on the diagonal.
void stiffness_product(const SoftBodyModel& model, std::span<const Vec3> x,
                       std::span<const Vec3> gradient, double pressure, double contact_stiffness,
                       std::span<const Vec3> p, std::span<Vec3> out) {
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = p[i] * contact_stiffness;
  const auto springs_of = [&](const std::vector<Spring>& springs) {
    for (const Spring& s : springs) {
      const Vec3 d = x[s.i] - x[s.j];
      const double length = norm(d);
      if (!(length > 0.0)) continue;
      const Vec3 u = d * (1.0 / length);
      const double transverse = std::max(0.0, 1.0 - s.rest_length / length);
      const Vec3 delta = p[s.i] - p[s.j];
      const Vec3 axial = u * dot(u, delta);
      const Vec3 term = (axial + (delta - axial) * transverse) * s.stiffness;
      out[s.i] += term;
      out[s.j] -= term;
    }
  };
  springs_of(model.springs);
  springs_of(model.bending_springs);
  // A volumetric body's elements, linearised about their current rotation (R K0 Rᵀ).
  if (model.volumetric()) native::add_stiffness_product(model, x, p, out);
  if (model.gas_amount == 0.0) return;
  // ∇²(−nRT ln V) p = (nRT/V²) ∇V (∇V·p) − P ∂²V/∂x² p.
  double gp = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) gp += dot(gradient[i], p[i]);
  const double volume = model.gas_amount / pressure;
  const double coupling = model.gas_amount / (volume * volume) * gp;
  for (std::size_t i = 0; i < p.size(); ++i) out[i] += gradient[i] * coupling;
  const double face_scale = -pressure / 6.0;
  for (const Face& f : model.faces) {
    const Vec3& a = x[f[0]];
    const Vec3& pa = p[f[0]];
    const Vec3 term =
        (cross(p[f[1]] - pa, x[f[2]] - a) + cross(x[f[1]] - a, p[f[2]] - pa)) * face_scale;
    out[f[0]] += term;
    out[f[1]] += term;
    out[f[2]] += term;
  }
}

}  // namespace

double largest_stiffness_eigenvalue(const SoftBodyModel& model, std::span<const Vec3> x,
                                    double contact_stiffness, std::span<Vec3> vector,
                                    int iterations) {
  const std::size_t n = model.node_count();
  std::vector<Vec3> gradient(n);
  std::vector<Vec3> product(n);
  double pressure = 0.0;
  if (model.gas_amount != 0.0) {
    native::volume_gradient(x, model.faces, gradient);
    const double volume = native::exact_volume(x, model.faces);
    if (!(volume > 0.0)) return 0.0;
    pressure = model.gas_amount / volume;
  }
  // w lives in mass-weighted coordinates: B = M^(−1/2) K M^(−1/2) is symmetric, and its Rayleigh
  // quotient rises to λ_max.
  double squared = 0.0;
  for (const Vec3& w : vector) squared += dot(w, w);
  if (!(squared > 0.0)) {
    // A fixed start rich in the highest mesh frequencies: neighbouring nodes mostly differ.
    for (std::size_t i = 0; i < n; ++i) {
      const double sign = (i * 2654435761U) % 7 < 3 ? 1.0 : -1.0;
      vector[i] = Vec3{1.0, 0.5 * sign, -0.25} * sign;
    }
  }
  std::vector<Vec3> scaled(n);
  double lambda = 0.0;
  for (int it = 0; it < iterations; ++it) {
    double length = 0.0;
    for (const Vec3& w : vector) length += dot(w, w);
    length = std::sqrt(length);
    if (!(length > 0.0)) return lambda;
    for (std::size_t i = 0; i < n; ++i) {
      vector[i] = vector[i] * (1.0 / length);
      scaled[i] = vector[i] * std::sqrt(model.inverse_masses[i]);
    }
    stiffness_product(model, x, gradient, pressure, contact_stiffness, scaled, product);
    lambda = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 b = product[i] * std::sqrt(model.inverse_masses[i]);
      lambda += dot(vector[i], b);
      vector[i] = b;
    }
  }
  return std::max(0.0, lambda);
}

double semi_implicit_limit(double omega, double gamma) {
  if (!(omega > 0.0)) return std::numeric_limits<double>::infinity();
  const double zeta = gamma / (2.0 * omega);
  return 2.0 * (std::sqrt(zeta * zeta + 1.0) - zeta) / omega;
}

double rk4_limit(double omega, double gamma) {
  return std::sqrt(2.0) * semi_implicit_limit(omega, gamma);
}

StableStepEstimate estimate_stable_step(const SoftBodyModel& model,
                                        const SimulationSettings& simulation,
                                        std::span<const Vec3> x, std::span<Vec3> vector,
                                        int iterations) {
  StableStepEstimate e;
  const double contact =
      simulation.contact_mode == ContactMode::kRepulsion ? simulation.repulsion_stiffness : 0.0;
  const double lambda = largest_stiffness_eigenvalue(model, x, contact, vector, iterations);
  e.iterations = iterations;
  e.omega_max = std::sqrt(lambda);
  double damping_per_stiffness = 0.0;  // s: c/k, the largest
  const auto ratio_of = [&](const std::vector<Spring>& springs) {
    for (const Spring& s : springs) {
      if (s.stiffness > 0.0)
        damping_per_stiffness = std::max(damping_per_stiffness, s.damping / s.stiffness);
    }
  };
  ratio_of(model.springs);
  ratio_of(model.bending_springs);
  // Kelvin–Voigt: the damping force is β K v, so c/k = β for every element mode.
  if (model.volumetric())
    damping_per_stiffness = std::max(damping_per_stiffness, model.elastic_damping);
  e.damping_rate = lambda * damping_per_stiffness + simulation.drag;
  e.semi_implicit_dt = semi_implicit_limit(e.omega_max, e.damping_rate);
  // Bullet steps its links like semi-implicit Euler whatever `integrator` says.
  const Integrator integrator = backend_traits(simulation.backend).honours_integrator
                                    ? simulation.integrator
                                    : Integrator::kSemiImplicitEuler;
  switch (integrator) {
    case Integrator::kSemiImplicitEuler:
      e.stable_dt = e.semi_implicit_dt;
      e.dt = simulation.dt_safety * e.stable_dt;
      break;
    case Integrator::kRk4:
      e.stable_dt = rk4_limit(e.omega_max, e.damping_rate);
      e.dt = simulation.dt_safety * e.stable_dt;
      break;
    case Integrator::kImplicitEuler:
      e.stable_dt = std::numeric_limits<double>::infinity();
      e.dt = std::min(kImplicitMaxDt, kImplicitExplicitRatio * e.semi_implicit_dt);
      break;
  }
  // A body without stiffness (no springs, no gas): any step is stable; take the implicit cap.
  if (!std::isfinite(e.dt)) e.dt = kImplicitMaxDt;
  return e;
}

std::optional<Diagnostic> resolve_auto_dt(Scene& scene, const SoftBodyModel& model,
                                          std::vector<Diagnostic>& notices,
                                          std::optional<StableStepEstimate>& estimate) {
  SimulationSettings& sim = scene.simulation;
  std::vector<Vec3> mode(model.node_count());
  estimate = estimate_stable_step(model, sim, model.rest_positions, mode, kAutoDtIterations);
  const SourceLocation where =
      sim.dt_location.file.empty() ? SourceLocation{scene.source_path, 0, 0} : sim.dt_location;
  const double dt = std::min(estimate->dt, sim.max_time);
  char text[256];
  if (!(dt > 0.0) || !(sim.max_time / dt <= kMaxSimulationSteps)) {
    std::snprintf(text, sizeof text,
                  "auto estimated %g s, which makes more than 1e12 steps of max_time %g s "
                  "(the body is too stiff for its mass: lower body.stiffness or max_time)",
                  dt, sim.max_time);
    return make_error(where, "simulation.dt", text);
  }
  sim.dt = dt;
  if (std::isfinite(estimate->stable_dt)) {
    std::snprintf(text, sizeof text,
                  "auto: %.4g s, %g of the estimated stable step %.4g s (fastest mode %.4g "
                  "rad/s)",
                  dt, sim.dt_safety, estimate->stable_dt, estimate->omega_max);
  } else {
    std::snprintf(text, sizeof text,
                  "auto: %.4g s for backward Euler (min(%g s, %g x the semi-implicit limit "
                  "%.4g s))",
                  dt, kImplicitMaxDt, kImplicitExplicitRatio, estimate->semi_implicit_dt);
  }
  notices.push_back(make_notice(where, "simulation.dt", text));
  return std::nullopt;
}

Result<Scene> resolve_scene_dt(Scene scene) {
  if (!scene.simulation.dt_auto) return scene;
  Result<SoftBodyModel> model = build_soft_body_model(scene);
  if (!model.ok()) return Result<Scene>::failure(model.diagnostics());
  std::vector<Diagnostic> notices;
  std::optional<StableStepEstimate> estimate;
  if (std::optional<Diagnostic> bad = resolve_auto_dt(scene, model.value(), notices, estimate))
    return *bad;
  return Result<Scene>(std::move(scene), std::move(notices));
}

}  // namespace softplan
