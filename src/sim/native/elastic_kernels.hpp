#pragma once
// Stateless FEM kernels of the native backend for a volumetric body's linear tetrahedra
// (docs/simulator.md, "Volumetric bodies (FEM)"). Per element F = Ds·Dm⁻¹; the elastic force on
// its corners is −V0 P(F) Dm⁻ᵀ (Sifakis & Barbič 2012), P the first Piola–Kirchhoff stress of
// the model's energy:
//   corotated (Müller & Gross 2004, in the energy form of McAdams et al. 2011):
//     Ψ = μ‖F − R‖² + λ/2 tr(RᵀF − I)², P = 2μ(F − R) + λ tr(RᵀF − I) R, R the polar rotation;
//   stable Neo-Hookean (Smith, de Goes & Kim 2018), with μ' = μ and λ' = λ + μ so that it
//   linearises to the model's Lamé parameters and the rest state is stress-free:
//     Ψ = μ'/2 (tr FᵀF − 3) − μ'(J − 1) + λ'/2 (J − 1)², P = μ'F + λ'(J − α) ∂J/∂F, α = 1 + μ'/λ'.
// Kelvin–Voigt damping (model.elastic_damping = β, s): P_d = F β [2μ Ė + λ tr(Ė) I] with
// Ė = sym(FᵀḞ) the Green strain rate and Ḟ = Vs·Dm⁻¹: at small strain β times the linear-elastic
// stress of the strain rate; a rigid motion of any deformed element is not damped, and the
// damping exerts no torque (it conserves angular momentum), which a stress rotated by R alone
// would not.
// Every function *adds* into its output (#V by 3); positions m, velocities m/s, forces N.

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "sim/soft_body_model.hpp"

namespace softplan::native {

using ElementMatrix = Eigen::Matrix<double, 12, 12>;  // nodes 0..3 by x, y, z

// What a pass over the elements saw: the elastic energy and the smallest det F (V/V0).
struct ElasticPass {
  double energy = 0.0;                 // J, Σ V0 Ψ
  double min_volume_ratio = 1.0;       // min over elements of det F
  std::int32_t smallest_element = -1;  // its element
};

// R of the polar decomposition F = R S: a proper rotation for any F (an inverted F's reflection is
// put into the smallest stretch; a degenerate or non-finite F gives the identity's neighbourhood,
// never a NaN from the decomposition itself).
[[nodiscard]] Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& f);

// Ψ(F) (J/m³) and P(F) (Pa) of the model's energy.
[[nodiscard]] double energy_density(const SoftBodyModel& model, const Eigen::Matrix3d& f);
[[nodiscard]] Eigen::Matrix3d first_piola_stress(const SoftBodyModel& model,
                                                 const Eigen::Matrix3d& f);

// The elastic forces at x, plus the damping forces of the velocities v when v is not empty and
// the model has damping. Returns the energy and the smallest element volume ratio.
ElasticPass add_elastic_forces(const SoftBodyModel& model, std::span<const Vec3> x,
                               std::span<const Vec3> v, std::span<Vec3> forces);

// The damping forces alone for the rates v with F taken at the positions `frame`.
void add_elastic_damping_forces(const SoftBodyModel& model, std::span<const Vec3> frame,
                                std::span<const Vec3> v, std::span<Vec3> forces);

// Σ V0 Ψ at x, J.
[[nodiscard]] double elastic_energy(const SoftBodyModel& model, std::span<const Vec3> x);

// The smallest det F over the elements at x (and its element).
[[nodiscard]] ElasticPass smallest_volume_ratio(const SoftBodyModel& model,
                                                std::span<const Vec3> x);

// −∂f/∂x of element t at x, positive semi-definite: corotated with R frozen (R K0 Rᵀ, stiffness
// warping); Neo-Hookean with dP/dF projected onto its positive semi-definite part.
void element_stiffness(const SoftBodyModel& model, std::span<const Vec3> x, std::size_t t,
                       ElementMatrix& k);

// −∂f_d/∂v of element t with F at `frame` (positive semi-definite; zero without damping).
void element_damping(const SoftBodyModel& model, std::span<const Vec3> frame, std::size_t t,
                     ElementMatrix& k);

// out += K p with K the corotated linearisation at x (R K0 Rᵀ per element, both models: at the
// rest shape it is every model's exact stiffness). For the stable-step estimate.
void add_stiffness_product(const SoftBodyModel& model, std::span<const Vec3> x,
                           std::span<const Vec3> p, std::span<Vec3> out);

// Per node, the diagonal bound Σ_t V0 (λ + 2μ) |b_a|² (N/m) of its elements' rest stiffness
// (b_a the corner's gradient row of Dm⁻¹), added into `stiffness` (#V).
void add_node_stiffness_bound(const SoftBodyModel& model, std::span<double> stiffness);

}  // namespace softplan::native
