#pragma once
// The linear solves of the implicit integrator: (A + σ u uᵀ) x = b with A sparse symmetric positive
// definite (a BlockHessian) and a rank-one term that is dense (the gas law's P'(V) ∇V ∇Vᵀ, which
// couples every node to every other). Preconditioned conjugate gradients on that operator, the
// rank-one term applied in O(n), with one of three preconditioners (docs/simulator.md,
// "Implicit Euler"):
//   - kJacobi: the inverse diagonal;
//   - kIncompleteCholesky: Eigen's IncompleteCholesky (no fill), recomputed for every matrix;
//   - kCholesky: Eigen's SimplicialLDLT of A, its symbolic analysis done once for the pattern and
//     its numeric factor *kept across solves* while it preconditions well: a fresh factor solves
//     A exactly (CG then ends in two iterations, the rank-one term being the only difference); a
//     factor of an older matrix is a very good preconditioner of a slowly changing one, and it is
//     refreshed when a solve needs more than kRefreshIterations iterations or is not definite.
// The CG loop's matrix-vector products, vector updates and dot products run over fixed blocks of
// kBlock unknowns (parallel_blocks on the simulator's pool), every reduction a per-block partial
// summed in block order: the result is bit-identical at any thread count. The matrix-vector
// product gathers each column (the matrix stores both triangles and is symmetric, so column c
// dotted with p is row c of A p): a block writes only its own rows.

#include <Eigen/Core>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/worker_pool.hpp"

namespace softplan::native {

enum class Preconditioner { kJacobi, kIncompleteCholesky, kCholesky };

struct LinearSolveStats {
  int iterations = 0;      // CG iterations
  double residual = 0.0;   // ‖b − (A + σuuᵀ)x‖ / ‖b‖ at the end
  bool converged = false;  // residual ≤ tolerance within the iteration cap
  bool definite = true;    // false: a direction of non-positive curvature (or a factor pivot ≤ 0)
  bool refactored = false;  // the Cholesky factor was (re)computed for this solve
};

class LinearSolver {
 public:
  // A fresh factor is kept while solves with it take at most this many iterations.
  static constexpr int kRefreshIterations = 12;
  // Unknowns per block of the CG kernels (fixed: the partition never depends on the threads).
  static constexpr std::size_t kBlock = 1536;

  // `pool` (or null: serial) runs the CG kernels' blocks; it must outlive the solver.
  LinearSolver(Preconditioner preconditioner, const Eigen::SparseMatrix<double>& pattern,
               WorkerPool* pool = nullptr);

  // Solves from x = 0. `matrix_changed`: A differs from the matrix of the last solve (the
  // Jacobi and incomplete-Cholesky preconditioners are then recomputed; a Cholesky factor is kept
  // unless it preconditions badly). `u` may be empty when σ = 0.
  LinearSolveStats solve(const Eigen::SparseMatrix<double>& matrix, double sigma,
                         const Eigen::VectorXd& u, const Eigen::VectorXd& b, double tolerance,
                         int max_iterations, Eigen::VectorXd& x);

  // Drops the kept Cholesky factor (the next solve refactors).
  void invalidate() { factor_valid_ = false; }
  [[nodiscard]] Preconditioner preconditioner() const { return preconditioner_; }
  [[nodiscard]] std::int64_t factorizations() const { return factorizations_; }

 private:
  void prepare(const Eigen::SparseMatrix<double>& matrix, double sigma, const Eigen::VectorXd& u);
  void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const;
  // Σ over the fixed blocks of [0, n) of part(begin, end), in block order (two sums at once:
  // part adds into its two arguments).
  template <typename Part>
  std::array<double, 2> blocked_sums(std::size_t n, const Part& part);
  LinearSolveStats iterate(const Eigen::SparseMatrix<double>& matrix, double sigma,
                           const Eigen::VectorXd& u, const Eigen::VectorXd& b, double tolerance,
                           int max_iterations, Eigen::VectorXd& x);

  Preconditioner preconditioner_;
  Eigen::VectorXd inverse_diagonal_;
  std::unique_ptr<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>> ic_;
  std::unique_ptr<
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>>>
      ldlt_;
  bool factor_valid_ = false;
  std::int64_t factorizations_ = 0;
  WorkerPool* pool_ = nullptr;
  // CG scratch, sized once; partials_: two per block.
  Eigen::VectorXd r_, z_, p_, q_;
  std::vector<double> partials_;
  Eigen::SparseMatrix<double> compressed_;  // a copy of an uncompressed matrix argument
};

}  // namespace softplan::native
