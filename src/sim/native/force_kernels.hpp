#pragma once
// Stateless force kernels of the native backend over flat arrays (docs/simulator.md). Every
// function *adds* into `forces` (#V by 3, N); positions (m) and velocities (m/s) are #V by 3.

#include <span>
#include <vector>

#include "sim/soft_body_model.hpp"

namespace softplan::native {

// V = (1/6) Σ_f x_a · (x_b × x_c), m³ (divergence theorem; positive for outward winding).
double exact_volume(std::span<const Vec3> positions, std::span<const Face> faces);

// The volume by the model's method (exact, or the original report's bounding ellipsoid), m³.
double model_volume(const SoftBodyModel& model, std::span<const Vec3> positions);

// Springs as flat arrays for the hot loops: index pairs and rest lengths (16 bytes a spring);
// stiffness and damping as one scalar each when every spring shares them (one material, the usual
// case), else per spring. Built once from the model's springs, in the same order.
struct SpringArrays {
  std::vector<Edge> pairs;           // #S by 2
  std::vector<double> rest_lengths;  // #S, m
  std::vector<double> stiffness;     // #S, N/m; empty when uniform
  std::vector<double> damping;       // #S, N·s/m; empty when uniform
  double uniform_stiffness = 0.0;
  double uniform_damping = 0.0;

  static SpringArrays from(std::span<const Spring> springs);
  [[nodiscard]] bool uniform() const { return stiffness.empty(); }
  [[nodiscard]] std::size_t size() const { return pairs.size(); }
};

// Hooke plus axial damping: F_i = −[k (L − L0) + c (v_i − v_j)·û] û, F_j = −F_i.
void add_spring_forces(const SpringArrays& springs, std::span<const Vec3> positions,
                       std::span<const Vec3> velocities, std::span<Vec3> forces);

// max over springs of (L − L0)/L0 (0 without springs).
double max_spring_strain(const SpringArrays& springs, std::span<const Vec3> positions);

// Face force P·A·n̂ distributed by the model's rule: kThirds gives each vertex a third (the exact
// gradient P ∂V/∂x_i, momentum conserving); kValence gives vertex i F_f / valence_i (the
// original report's rule, which does not sum to zero on a mixed-valence mesh). pressure in Pa.
void add_pressure_forces(const SoftBodyModel& model, double pressure,
                         std::span<const Vec3> positions, std::span<Vec3> forces);

// m_i g − drag·m_i v_i (drag in 1/s), added into `forces`, or written over it when `overwrite`
// (the step then skips clearing the forces first).
void add_gravity_and_drag(std::span<const double> masses, const Vec3& gravity, double drag,
                          std::span<const Vec3> velocities, std::span<Vec3> forces,
                          bool overwrite = false);

// ∂V/∂x_i = (1/6) Σ_{f∋i} (x_b − x_a) × (x_c − x_a) (a third of each incident area vector), m².
// Overwrites `gradient`.
void volume_gradient(std::span<const Vec3> positions, std::span<const Face> faces,
                     std::span<Vec3> gradient);

}  // namespace softplan::native
