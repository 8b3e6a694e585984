#pragma once
// Stateless force kernels of the native backend over flat arrays (physics.md). Every function
// *adds* into `forces` (#V by 3, N); positions (m) and velocities (m/s) are #V by 3.

#include <span>

#include "softplan/sim/soft_body_model.hpp"

namespace softplan::native {

// V = (1/6) Σ_f x_a · (x_b × x_c), m³ (divergence theorem; positive for outward winding).
double exact_volume(std::span<const Vec3> positions, std::span<const Face> faces);

// The volume by the model's method (exact, or the seed's bounding ellipsoid), m³.
double model_volume(const SoftBodyModel& model, std::span<const Vec3> positions);

// Hooke plus axial damping: F_i = −[k (L − L0) + c (v_i − v_j)·û] û, F_j = −F_i.
void add_spring_forces(std::span<const Spring> springs, std::span<const Vec3> positions,
                       std::span<const Vec3> velocities, std::span<Vec3> forces);

// Face force P·A·n̂ distributed by the model's rule: kThirds gives each vertex a third (the exact
// gradient P ∂V/∂x_i, momentum conserving); kValence gives vertex i F_f / valence_i (the seed's
// rule, which does not sum to zero on a mixed-valence mesh). pressure in Pa.
void add_pressure_forces(const SoftBodyModel& model, double pressure,
                         std::span<const Vec3> positions, std::span<Vec3> forces);

// m_i g − drag·m_i v_i (drag in 1/s).
void add_gravity_and_drag(std::span<const double> masses, const Vec3& gravity, double drag,
                          std::span<const Vec3> velocities, std::span<Vec3> forces);

// ∂V/∂x_i = (1/6) Σ_{f∋i} (x_b − x_a) × (x_c − x_a) (a third of each incident area vector), m².
// Overwrites `gradient`.
void volume_gradient(std::span<const Vec3> positions, std::span<const Face> faces,
                     std::span<Vec3> gradient);

}  // namespace softplan::native
