#include "sim/native/linear_solver.hpp"

#include <cmath>

namespace softplan::native {
namespace {

// Every pivot of the factor positive: the matrix is definite (a loop, not minCoeff(), whose
// vectorised reduction GCC 12 misreads as a null dereference).
bool all_positive(const Eigen::VectorXd& d) {
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (!(d[i] > 0.0)) return false;
  }
  return d.size() > 0;
}

}  // namespace

LinearSolver::LinearSolver(Preconditioner preconditioner,
                           const Eigen::SparseMatrix<double>& pattern)
    : preconditioner_(preconditioner) {
  const Eigen::Index n = pattern.rows();
  r_.setZero(n);
  z_.setZero(n);
  p_.setZero(n);
  q_.setZero(n);
  inverse_diagonal_.setOnes(n);
  if (preconditioner_ == Preconditioner::kIncompleteCholesky) {
    ic_ = std::make_unique<
        Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>();
  }
  if (preconditioner_ == Preconditioner::kCholesky) {
    ldlt_ = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                                                   Eigen::AMDOrdering<int>>>();
    ldlt_->analyzePattern(pattern);  // once: the pattern never changes
  }
}

void LinearSolver::prepare(const Eigen::SparseMatrix<double>& matrix, double sigma,
                           const Eigen::VectorXd& u) {
  switch (preconditioner_) {
    case Preconditioner::kJacobi: {
      const Eigen::VectorXd diagonal = matrix.diagonal();
      for (Eigen::Index i = 0; i < diagonal.size(); ++i) {
        const double d = diagonal[i] + (sigma != 0.0 ? sigma * u[i] * u[i] : 0.0);
        inverse_diagonal_[i] = d > 0.0 ? 1.0 / d : 1.0;
      }
      break;
    }
    case Preconditioner::kIncompleteCholesky:
      ic_->compute(matrix);
      break;
    case Preconditioner::kCholesky:
      ldlt_->factorize(matrix);
      factor_valid_ = ldlt_->info() == Eigen::Success && all_positive(ldlt_->vectorD());
      ++factorizations_;
      break;
  }
}

void LinearSolver::precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
  switch (preconditioner_) {
    case Preconditioner::kJacobi:
      z = inverse_diagonal_.cwiseProduct(r);
      break;
    case Preconditioner::kIncompleteCholesky:
      z = ic_->solve(r);
      break;
    case Preconditioner::kCholesky:
      z = ldlt_->solve(r);
      break;
  }
}

LinearSolveStats LinearSolver::iterate(const Eigen::SparseMatrix<double>& matrix, double sigma,
                                       const Eigen::VectorXd& u, const Eigen::VectorXd& b,
                                       double tolerance, int max_iterations, Eigen::VectorXd& x) {
  LinearSolveStats stats;
  x.setZero(b.size());
  const double b_norm = b.norm();
  if (!(b_norm > 0.0)) {
    stats.converged = true;
    return stats;
  }
  const auto apply = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) {
    out.noalias() = matrix * in;
    if (sigma != 0.0) out += u * (sigma * u.dot(in));
  };
  r_ = b;
  precondition(r_, z_);
  p_ = z_;
  double rz = r_.dot(z_);
  const double threshold = tolerance * b_norm;
  double r_norm = b_norm;
  while (r_norm > threshold && stats.iterations < max_iterations) {
    apply(p_, q_);
    const double curvature = p_.dot(q_);
    if (!(curvature > 0.0) || !(rz > 0.0)) {
      stats.definite = false;
      break;
    }
    const double alpha = rz / curvature;
    x += alpha * p_;
    r_ -= alpha * q_;
    r_norm = r_.norm();
    ++stats.iterations;
    if (r_norm <= threshold) break;
    precondition(r_, z_);
    const double rz_next = r_.dot(z_);
    p_ = z_ + (rz_next / rz) * p_;
    rz = rz_next;
  }
  stats.residual = r_norm / b_norm;
  stats.converged = stats.definite && r_norm <= threshold;
  return stats;
}

LinearSolveStats LinearSolver::solve(const Eigen::SparseMatrix<double>& matrix, double sigma,
                                     const Eigen::VectorXd& u, const Eigen::VectorXd& b,
                                     double tolerance, int max_iterations, Eigen::VectorXd& x) {
  if (preconditioner_ != Preconditioner::kCholesky) {
    prepare(matrix, sigma, u);
    return iterate(matrix, sigma, u, b, tolerance, max_iterations, x);
  }
  bool refactored = false;
  if (!factor_valid_) {
    prepare(matrix, sigma, u);
    refactored = true;
    if (!factor_valid_) {
      LinearSolveStats stats;
      stats.definite = false;
      stats.refactored = true;
      return stats;
    }
  }
  // A kept factor gets a bounded try; if it preconditions badly, refactor and solve again.
  const int first_cap = refactored ? max_iterations : std::min(max_iterations, kRefreshIterations);
  LinearSolveStats stats = iterate(matrix, sigma, u, b, tolerance, first_cap, x);
  if (!refactored && (!stats.converged || stats.iterations > kRefreshIterations)) {
    const int used = stats.iterations;
    prepare(matrix, sigma, u);
    if (!factor_valid_) {
      stats.definite = false;
      stats.converged = false;
      stats.refactored = true;
      return stats;
    }
    stats = iterate(matrix, sigma, u, b, tolerance, max_iterations, x);
    stats.iterations += used;
    refactored = true;
  }
  stats.refactored = refactored;
  return stats;
}

}  // namespace softplan::native
