#pragma once
// Stateless force kernels of the native backend over flat arrays (docs/simulator.md). Every
// function *adds* into `forces` (#V by 3, N); positions (m) and velocities (m/s) are #V by 3.

#include <cstdint>
#include <span>
#include <vector>

#include "sim/soft_body_model.hpp"
#include "sim/worker_pool.hpp"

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

// @name The step's vectorised, threaded kernels (docs/performance.md, "SIMD and threaded kernels")
// Structure-of-arrays passes that give the scalar kernels above bit for bit: a per-spring
// (per-face) pass computes each spring's force into its own slot, with no shared writes, so it
// vectorises (IEEE sqrt and division are exact in any lane) and splits into fixed blocks; a
// per-node pass then adds each node's incident forces in ascending spring (face) order, which is
// the order the scalar scatter adds them in. Blocks are kForceBlock items, whatever the thread
// count.
// @{
inline constexpr std::size_t kForceBlock = 1024;

// Points as one array per coordinate: the passes load them with vector gathers.
struct NodeColumns {
  std::vector<double> x, y, z;
  void assign(std::span<const Vec3> points, WorkerPool* pool);
};

// add_spring_forces over the columns of x and v, bit-identical to it.
class SpringKernel {
 public:
  SpringKernel(std::span<const Spring> springs, std::size_t nodes);
  [[nodiscard]] const SpringArrays& arrays() const { return arrays_; }
  void add_forces(const NodeColumns& x, const NodeColumns& v, std::span<Vec3> forces,
                  WorkerPool* pool);

 private:
  void node_pass(std::size_t begin, std::size_t end, Vec3* f) const;

  SpringArrays arrays_;
  std::vector<std::int32_t> first_, second_;  // each spring's nodes i, j
  std::vector<double> fx_, fy_, fz_;          // F_j of each spring (F_i = −F_j), N
  std::vector<std::uint8_t> active_;          // L² > 0: the scalar loop skips the others
  // Per node, its entries in ascending spring order (CSR over node_begin_): entry e adds F of
  // spring entry_spring_[e] (the node is its j) when entry_run_[e] is 0, else subtracts the sum
  // of the entry_run_[e] consecutive springs from it on whose i the node is, summed from zero
  // first (the scalar loop's run of springs sharing i).
  std::vector<std::int32_t> node_begin_, entry_spring_, entry_run_;
};

// model_volume and add_pressure_forces, bit-identical to them.
class PressureKernel {
 public:
  explicit PressureKernel(const SoftBodyModel& model);
  [[nodiscard]] double volume(const SoftBodyModel& model, std::span<const Vec3> positions,
                              WorkerPool* pool);
  void add_forces(const SoftBodyModel& model, double pressure, const NodeColumns& x,
                  std::span<Vec3> forces, WorkerPool* pool);

 private:
  std::vector<std::int32_t> a_, b_, c_;  // face corners
  std::vector<double> sx_, sy_, sz_;     // per face: its share (thirds) or its force (valence), N
  std::vector<double> terms_;            // per face: 6 × its volume term about the origin node
  std::vector<std::int32_t> node_begin_, node_faces_;  // incident faces per node, ascending
};
// @}

}  // namespace softplan::native
