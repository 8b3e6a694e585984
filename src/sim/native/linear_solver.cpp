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
                           const Eigen::SparseMatrix<double>& pattern, WorkerPool* pool)
    : preconditioner_(preconditioner), pool_(pool) {
  const Eigen::Index n = pattern.rows();
  partials_.assign(2 * block_count(static_cast<std::size_t>(n), kBlock), 0.0);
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

template <typename Part>
std::array<double, 2> LinearSolver::blocked_sums(std::size_t n, const Part& part) {
  const std::size_t blocks = block_count(n, kBlock);
  if (partials_.size() < 2 * blocks) partials_.resize(2 * blocks);
  parallel_blocks(pool_, n, kBlock, [&](std::size_t begin, std::size_t end) {
    double first = 0.0;
    double second = 0.0;
    part(begin, end, first, second);
    partials_[2 * (begin / kBlock)] = first;
    partials_[2 * (begin / kBlock) + 1] = second;
  });
  std::array<double, 2> sums{0.0, 0.0};
  for (std::size_t b = 0; b < blocks; ++b) {
    sums[0] += partials_[2 * b];
    sums[1] += partials_[2 * b + 1];
  }
  return sums;
}

// Preconditioned CG on A + σuuᵀ. Per iteration three passes over the blocks: q = A p with p·q and
// u·p; the x, r (and Jacobi's z) updates with r·r (and r·z); p = z + βp.
// long: the three fused block passes and their ordered reductions stay in one loop body.
LinearSolveStats LinearSolver::iterate(const Eigen::SparseMatrix<double>& matrix, double sigma,
                                       const Eigen::VectorXd& u, const Eigen::VectorXd& b,
                                       double tolerance, int max_iterations, Eigen::VectorXd& x) {
  LinearSolveStats stats;
  const auto n = static_cast<std::size_t>(b.size());
  x.setZero(b.size());
  const double* bv = b.data();
  const double b_norm =
      std::sqrt(blocked_sums(n, [&](std::size_t i0, std::size_t i1, double& s, double&) {
        for (std::size_t i = i0; i < i1; ++i) s += bv[i] * bv[i];
      })[0]);
  if (!(b_norm > 0.0)) {
    stats.converged = true;
    return stats;
  }
  const int* outer = matrix.outerIndexPtr();
  const int* inner = matrix.innerIndexPtr();
  const double* values = matrix.valuePtr();
  const bool rank_one = sigma != 0.0;
  const bool jacobi = preconditioner_ == Preconditioner::kJacobi;
  const double* uv = rank_one ? u.data() : nullptr;
  const double* dv = inverse_diagonal_.data();
  double* xv = x.data();
  double* rv = r_.data();
  double* zv = z_.data();
  double* pv = p_.data();
  double* qv = q_.data();
  const auto dot_rz = [&] {
    return blocked_sums(n, [&](std::size_t i0, std::size_t i1, double& s, double&) {
      for (std::size_t i = i0; i < i1; ++i) s += rv[i] * zv[i];
    })[0];
  };
  r_ = b;
  precondition(r_, z_);
  p_ = z_;
  double rz = dot_rz();
  const double threshold = tolerance * b_norm;
  double r_norm = b_norm;
  while (r_norm > threshold && stats.iterations < max_iterations) {
    const std::array<double, 2> pq =
        blocked_sums(n, [&](std::size_t i0, std::size_t i1, double& p_dot_q, double& u_dot_p) {
          for (std::size_t c = i0; c < i1; ++c) {
            double sum = 0.0;
            for (int k = outer[c]; k < outer[c + 1]; ++k) sum += values[k] * pv[inner[k]];
            qv[c] = sum;
            p_dot_q += pv[c] * sum;
            if (rank_one) u_dot_p += uv[c] * pv[c];
          }
        });
    const double curvature = pq[0] + sigma * pq[1] * pq[1];
    if (!(curvature > 0.0) || !(rz > 0.0)) {
      stats.definite = false;
      break;
    }
    const double alpha = rz / curvature;
    const double rank_one_scale = sigma * pq[1];
    const std::array<double, 2> sums =
        blocked_sums(n, [&](std::size_t i0, std::size_t i1, double& rr, double& rzj) {
          for (std::size_t i = i0; i < i1; ++i) {
            const double qi = rank_one ? qv[i] + uv[i] * rank_one_scale : qv[i];
            xv[i] += alpha * pv[i];
            rv[i] -= alpha * qi;
            rr += rv[i] * rv[i];
            if (jacobi) {
              zv[i] = dv[i] * rv[i];
              rzj += rv[i] * zv[i];
            }
          }
        });
    r_norm = std::sqrt(sums[0]);
    ++stats.iterations;
    if (r_norm <= threshold) break;
    double rz_next = sums[1];
    if (!jacobi) {
      precondition(r_, z_);
      rz_next = dot_rz();
    }
    const double beta = rz_next / rz;
    parallel_blocks(pool_, n, kBlock, [&](std::size_t i0, std::size_t i1) {
      for (std::size_t i = i0; i < i1; ++i) pv[i] = zv[i] + beta * pv[i];
    });
    rz = rz_next;
  }
  stats.residual = r_norm / b_norm;
  stats.converged = stats.definite && r_norm <= threshold;
  return stats;
}

LinearSolveStats LinearSolver::solve(const Eigen::SparseMatrix<double>& given, double sigma,
                                     const Eigen::VectorXd& u, const Eigen::VectorXd& b,
                                     double tolerance, int max_iterations, Eigen::VectorXd& x) {
  // The CG kernels read compressed storage (a BlockHessian's always is).
  if (!given.isCompressed()) {
    compressed_ = given;
    compressed_.makeCompressed();
  }
  const Eigen::SparseMatrix<double>& matrix = given.isCompressed() ? given : compressed_;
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
