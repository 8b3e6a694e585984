#pragma once
// Internal: how the scene's physical parameters become btSoftBody parameters (docs/backends.md
// derives every formula). No Bullet header here, so the mapping is unit-testable on its own.

#include <cstddef>
#include <string>
#include <vector>

#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::bullet {

// Bullet's links are position-based: each of `piterations` Gauss–Seidel passes removes the
// fraction kLST of every link's length error. Measured on icospheres in zero gravity (docs/
// backends.md, "Calibration": 162 to 2 562 nodes, 1 to 32 iterations, dt 1/600 and 1/1000), a
// settled pressurized body behaves as if its links were Hooke springs of stiffness
//   k_eff = C · n · kLST · m_node / (2 dt²),   C = C0 / (1 − a·kLST),
//   a = a0 + (b0 + b1·(n − 1)) / N,            n = piterations, N = node count,
// within ±3% while a·kLST ≤ 1/2. C0·n·kLST is the small-kLST limit (one pass removes kLST of the
// error); a·kLST is Gauss–Seidel compounding corrections within a pass (a0) and across passes
// (b1/N: on a coarse mesh a few passes already converge the slow, global inflation mode).
struct LinkCalibration {
  double c0 = 0.97;  // dimensionless
  double a0 = 0.47;  // dimensionless
  double b0 = 16.0;  // nodes
  double b1 = 10.0;  // nodes per extra iteration
};

// Largest kLST the mapping uses; larger values jitter on coarse meshes (kLST = 1 on a 162-node
// mesh oscillates by ±2.5% of the radius: docs/backends.md, "Reference figures of raw Bullet").
inline constexpr double kMaxLinkStiffness = 0.8;
// Smallest kLST a tet link gets (Bullet divides by it).
inline constexpr double kMinLinkStiffness = 1e-9;
// Largest a·kLST the mapping uses: the fit above was measured up to 0.5.
inline constexpr double kMaxCompounding = 0.5;
// Cap on position iterations; a spring stiffer than this can express saturates (reported).
inline constexpr int kMaxPositionIterations = 64;
// Cap on the sub-steps of one step (substeps_for); a step at the cap says so in its statistics
// (substeps 64) and the run's sub-stepping warning.
inline constexpr int kMaxSubsteps = 64;

// k_eff (N/m) of links with stiffness kLST visited `iterations` times per step of dt seconds
// between nodes of mass node_mass (kg) on a body of node_count nodes.
double equivalent_link_stiffness(double link_stiffness, int iterations, double node_mass,
                                 std::size_t node_count, double dt,
                                 const LinkCalibration& calibration = {});

struct LinkMapping {
  double link_stiffness = 0.0;      // kLST in (0, kMaxLinkStiffness]
  int iterations = 1;               // piterations
  double achieved_stiffness = 0.0;  // N/m, equivalent_link_stiffness of the two above
  bool saturated = false;           // the target needs more than kMaxPositionIterations
};

// Inverse of equivalent_link_stiffness: the fewest iterations n for which a kLST within the
// limits above reaches `stiffness` (N/m), and that kLST. stiffness ≥ 0; node_mass, dt > 0.
LinkMapping map_spring_stiffness(double stiffness, double node_mass, std::size_t node_count,
                                 double dt, const LinkCalibration& calibration = {});

// The kLST reaching `stiffness` at a given iteration count (bending links share the body's
// iterations), clamped to [0, kMaxLinkStiffness].
double link_stiffness_for_iterations(double stiffness, int iterations, double node_mass,
                                     std::size_t node_count, double dt,
                                     const LinkCalibration& calibration = {});

// kDP from the scene's global drag (1/s): Bullet multiplies velocities by (1 − kDP) once per
// step, the exact solution of dv/dt = −drag·v over dt gives exp(−drag·dt).
double damping_coefficient(double drag, double dt);

// Settled V/V0 of the body in zero gravity by uniform scaling (docs/simulator.md):
// s(s − 1) = 3 nRT / (k Σ L0²) over the structural springs, each k times stiffness_scale (the
// share of the requested stiffness the links reach: below 1 when the mapping saturates), V/V0 =
// s³. 1 without gas or springs.
double predicted_inflation(const SoftBodyModel& model, double stiffness_scale = 1.0);
// Up to this V/V0 the Bullet body's settled inflation is within 2% of native's (measured at 162
// and 642 nodes: docs/backends.md, "Inflation beyond the calibrated range").
inline constexpr double kCalibratedInflation = 1.3;

struct BulletParameters {
  LinkMapping links;                    // structural springs
  double bending_link_stiffness = 0.0;  // kLST of the bending links (0: none)
  double damping = 0.0;                 // kDP
  double pressure = 0.0;                // kPR = nRT, J
  double body_friction = 0.5;           // kDF, multiplied by each obstacle's friction
  double collision_margin = 0.005;      // m, the soft body's collision shape margin
  double node_mass = 0.0;               // kg, mean node mass used by the mapping
  std::vector<std::string> notices;     // what this scene asks for that Bullet does only roughly
  // A volumetric body's links: one per unique tet edge (tet_edge_springs), each with its own kLST
  // (its own Bullet material); `links` then holds the mapping of the most demanding link (the
  // iteration count every link shares). Empty for a pressure body.
  std::vector<Spring> tet_links;
  std::vector<double> tet_link_stiffness;  // kLST per entry of tet_links
  double links_target = 0.0;               // N/m, the stiffness `links` was asked for
  // Pa: the bulk stiffness κ the backend adds per tet as an explicit force (−κ (J − 1) ∂V/∂x, J =
  // V/V0), the λ − μ that central links cannot give (tet_volume_stiffness); 0 for a pressure body.
  double volume_stiffness = 0.0;
  bool volume_capped = false;           // κ was capped by the step's stability (ν is then lower)
  double volume_stiffness_asked = 0.0;  // Pa, κ before the cap
  double poisson_reached = 0.0;         // ν of the fitted links and κ (tet_elastic_split)
};

// A volumetric body's tet edges as springs, i < j, sorted: k_e = E · Σ_{t ∋ e} V_t / L_e² (Van
// Gelder's stiffness for tetrahedra; docs/backends.md, "Volumetric bodies on Bullet", shows that a
// network of such springs whose edge directions are spread evenly has Young's modulus E and
// Poisson's ratio 1/4 under a uniform strain). Rest lengths from the model's rest positions.
std::vector<Spring> tet_edge_springs(const SoftBodyModel& model);

// The share of E·ΣV/L² the tet links get, and the bulk stiffness κ added per tet, for the
// model's E and ν. Central links are a Cauchy solid (for evenly spread edge directions λ = μ =
// 2E/5, ν = 1/4); a lattice mesh's links are anisotropic (a tet_box's contract sideways with ν ≈
// 0.03). So both numbers are fitted to the links' own affine (Cauchy–Born) stiffness
// C = (1/V) Σ k_e L_e² n⊗n⊗n⊗n plus κ·(I⊗I): the uniaxial response along x, y and z, averaged,
// gets Young's modulus E and Poisson's ratio ν (docs/backends.md, "Volumetric bodies on
// Bullet"). A ν below the links' own keeps κ = 0 and E (`poisson_reached` says what it is).
struct TetElasticSplit {
  double link_scale = 1.0;
  double volume_stiffness = 0.0;  // Pa
  double poisson_reached = 0.0;   // the fitted stiffness's mean ν along the axes
};
TetElasticSplit tet_elastic_split(const SoftBodyModel& model, const std::vector<Spring>& links);

// The largest volume stiffness (Pa) an explicit step of dt keeps stable on `model`'s tets: per
// tet, ω² ≤ κ/V0 · Σ_j w_j |∂V/∂x_j|² with dt·ω at most kVolumeStepLimit (several tets share a
// node and the links stiffen it too, hence the margin below symplectic Euler's 2; measured stable
// on tet_box blocks at 1). Infinite when no tet has a free node.
double max_volume_stiffness(const SoftBodyModel& model, double dt);
inline constexpr double kVolumeStepLimit = 1.0;

// The Bullet mass of a link between nodes of inverse masses wa and wb: Bullet's link correction
// uses (wa + wb), which is that of two equal nodes of mass 2 / (wa + wb) (the calibration's node
// mass). 0 when both nodes are fixed.
double link_node_mass(double inverse_mass_a, double inverse_mass_b);

// Every Bullet parameter for the simulation settings (their dt) and model. Pure function.
BulletParameters map_parameters(const SimulationSettings& settings, const SoftBodyModel& model);
// The same, plus what only the scene tells: an impact the body cannot absorb (impact_ratio).
BulletParameters map_parameters(const Scene& scene, const SoftBodyModel& model);

// Kinetic energy of the body at `speed` (m/s, relative to the obstacles) over its gas's nRT.
// Bullet's contacts stop impacting nodes (impact_contacts.hpp), but a head-on impact whose energy
// is many times nRT crushes the body flat, where the result depends on the step: a 162-node ball
// (k 100 N/m, nRT 10 J) thrown at a box, plane or mesh survived every obstacle up to 45·nRT
// (30 m/s, min V/V0 0.01–0.04) and went unstable on the plane and the mesh from 61·nRT (35 m/s;
// docs/backends.md, "Impacts"). 0 without gas (nothing to compare with).
double impact_ratio(double speed, const SoftBodyModel& model);
// The largest impact_ratio a run starts without a warning (the measured limit above).
inline constexpr double kMaxImpactRatio = 45.0;

// Sub-steps for one step of dt: the fewest n for which no node moves more than `max_travel` (m)
// in dt/n, given the fastest node speed (m/s) and the acceleration bound (m/s²) at the start of
// the step; at most max_substeps. max_travel ≤ 0 or infinite: 1.
int substeps_for(double dt, double fastest_speed, double acceleration, double max_travel,
                 int max_substeps);

}  // namespace softplan::bullet
