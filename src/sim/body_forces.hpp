#pragma once
// Force patterns on the whole body, written into per-node external forces (N, #V entries, added
// to what is there). Each is free of any net force or torque it does not name, so a pattern moves
// the body without deforming it (or, the squeeze, deforms it without moving it). Used by the
// followers' orientation assist and the kinodynamic planners' controls.

#include <span>

#include "sim/soft_body_model.hpp"
#include "softplan/geometry/vec3.hpp"

namespace softplan {

// A total force spread by mass: F_i = m_i / M · F (every node accelerates alike).
void add_uniform_force(const SoftBodyModel& model, const Vec3& total, std::span<Vec3> forces);

// A pure torque τ (N·m) about the centroid c: F_i = m_i α × r_i with r_i = x_i − c and
// α = τ / I, I = (2/3) Σ m_i |r_i|² (the isotropic moment of inertia of the node cloud). The net
// force is α × Σ m_i r_i = 0, and Σ r_i × F_i = τ for an isotropic cloud.
void add_torque(const SoftBodyModel& model, std::span<const Vec3> positions, const Vec3& centroid,
                const Vec3& torque, std::span<Vec3> forces);

// Compresses the body across `axis` (unit): F_i = −s · (m_i / M) · r⊥_i / R̄ with r⊥_i the part of
// r_i normal to the axis and R̄ the mass-weighted mean |r⊥|; s (N) is the total inward force. Net
// force zero (Σ m_i r_i = 0); the body gets longer along the axis as the gas pushes back.
void add_squeeze(const SoftBodyModel& model, std::span<const Vec3> positions, const Vec3& centroid,
                 const Vec3& axis, double strength, std::span<Vec3> forces);

// (2/3) Σ m_i |x_i − c|²: the isotropic moment of inertia of the node cloud about c (kg·m²).
[[nodiscard]] double isotropic_inertia(const SoftBodyModel& model, std::span<const Vec3> positions,
                                       const Vec3& centroid);

// The body's angular velocity about its centroid (rad/s): I⁻¹ Σ m_i r_i × v_i with the isotropic
// I of add_torque.
[[nodiscard]] Vec3 angular_velocity(const SoftBodyModel& model, std::span<const Vec3> positions,
                                    std::span<const Vec3> velocities, const Vec3& centroid);

}  // namespace softplan
