#include "sim/native/elastic_kernels.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>

namespace softplan::native {
namespace {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;
using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Vector9 = Eigen::Matrix<double, 9, 1>;

// The Newton polar iteration is used when det F > kNewtonPolarMinDet ‖F‖³ (a condition number
// the iteration handles in a few steps); else, and when it does not settle, the SVD.
constexpr double kNewtonPolarMinDet = 1e-3;
constexpr int kNewtonPolarIterations = 20;
constexpr double kUnscaledPolarDet = 0.05;  // |det X − 1| below which γ = 1

Vector3 eigen(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 vec(const Vector3& v) { return {v.x(), v.y(), v.z()}; }

Matrix3 cross_matrix(const Vector3& w) {
  Matrix3 m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

// The element's corner gradients: F = Σ_a x_a b_aᵀ, b_{k+1} row k of Dm⁻¹, b_0 = −Σ_k b_{k+1}.
struct Element {
  std::array<std::int32_t, 4> nodes{};
  std::array<Vector3, 4> b;
  double volume = 0.0;
};

Element element_of(const SoftBodyModel& model, std::size_t t) {
  Element e;
  const Tet& tet = model.tets[t];
  const Mat3& d = model.rest_shape_inverse[t];
  for (int k = 0; k < 4; ++k)
    e.nodes[static_cast<std::size_t>(k)] = tet[static_cast<std::size_t>(k)];
  e.b[0].setZero();
  for (int k = 0; k < 3; ++k) {
    const Vec3& row = d.rows[static_cast<std::size_t>(k)];
    e.b[static_cast<std::size_t>(k) + 1] = eigen(row);
    e.b[0] -= e.b[static_cast<std::size_t>(k) + 1];
  }
  e.volume = model.rest_tet_volumes[t];
  return e;
}

// Σ_a y_a b_aᵀ: F for positions, Ḟ for velocities.
Matrix3 gradient_of(const Element& e, std::span<const Vec3> y) {
  Matrix3 f = Matrix3::Zero();
  for (std::size_t a = 0; a < 4; ++a) {
    f.noalias() += eigen(y[static_cast<std::size_t>(e.nodes[a])]) * e.b[a].transpose();
  }
  return f;
}

void scatter(const Element& e, const Matrix3& stress, std::span<Vec3> forces) {
  // f_a = −V0 P b_a.
  for (std::size_t a = 0; a < 4; ++a) {
    forces[static_cast<std::size_t>(e.nodes[a])] -= vec(stress * e.b[a]) * e.volume;
  }
}

// ∂J/∂F: the columns f1 × f2, f2 × f0, f0 × f1.
Matrix3 determinant_gradient(const Matrix3& f) {
  Matrix3 g;
  g.col(0) = f.col(1).cross(f.col(2));
  g.col(1) = f.col(2).cross(f.col(0));
  g.col(2) = f.col(0).cross(f.col(1));
  return g;
}

// μ' = μ and λ' = λ + μ: the energy's second variation at F = I is then μ|ε|² + λ/2 tr(ε)²
// (docs/simulator.md).
double neo_lambda(const SoftBodyModel& model) { return model.lame_lambda + model.lame_mu; }

// The damping stress F S_d with S_d = β [2μ Ė + λ tr(Ė) I], Ė = sym(FᵀḞ) the Green strain rate:
// zero for any rigid motion (Ḟ = ΩF gives a skew FᵀḞ) and torque-free (P_d Fᵀ is symmetric).
Matrix3 damping_stress(const SoftBodyModel& model, const Matrix3& f, const Matrix3& rate) {
  const Matrix3 local = f.transpose() * rate;
  Matrix3 s = model.lame_mu * (local + local.transpose());
  s.diagonal().array() += model.lame_lambda * local.trace();
  return (model.elastic_damping * f) * s;
}

// The linear-elastic stiffness of element e in the frame G (G = R: R K0 Rᵀ; G = F: the damping's
// −∂f_d/∂v), block (a, c): V0 [μ (b_a·b_c) G Gᵀ + μ (G b_c)(G b_a)ᵀ + λ (G b_a)(G b_c)ᵀ], scaled by
// `scale`.
void framed_stiffness(const SoftBodyModel& model, const Element& e, const Matrix3& g, double scale,
                      ElementMatrix& k) {
  const double mu = model.lame_mu * e.volume * scale;
  const double lambda = model.lame_lambda * e.volume * scale;
  const Matrix3 metric = g * g.transpose();
  std::array<Vector3, 4> gb;
  for (std::size_t a = 0; a < 4; ++a) gb[a] = g * e.b[a];
  for (std::size_t a = 0; a < 4; ++a) {
    for (std::size_t c = 0; c < 4; ++c) {
      const Matrix3 block = (mu * e.b[a].dot(e.b[c])) * metric + (mu * gb[c]) * gb[a].transpose() +
                            (lambda * gb[a]) * gb[c].transpose();
      k.block<3, 3>(static_cast<Eigen::Index>(3 * a), static_cast<Eigen::Index>(3 * c)) = block;
    }
  }
}

// dP/dF of the stable Neo-Hookean energy in column-major vec(F) order (i + 3j: row i, column j).
Matrix9 neo_hookean_tangent(const SoftBodyModel& model, const Matrix3& f) {
  const double mu = model.lame_mu;
  const double lambda = neo_lambda(model);
  const double alpha = 1.0 + mu / lambda;
  const Matrix3 g = determinant_gradient(f);
  const Vector9 gv = Eigen::Map<const Vector9>(g.data());
  Matrix9 a = Matrix9::Identity() * mu + (lambda * gv) * gv.transpose();
  // ∂²J/∂F²: block (j, m) the derivative of column j of ∂J/∂F by column m of F.
  const double scale = lambda * (f.determinant() - alpha);
  const std::array<Matrix3, 3> hat{cross_matrix(f.col(0)), cross_matrix(f.col(1)),
                                   cross_matrix(f.col(2))};
  a.block<3, 3>(0, 3) -= scale * hat[2];
  a.block<3, 3>(0, 6) += scale * hat[1];
  a.block<3, 3>(3, 0) += scale * hat[2];
  a.block<3, 3>(3, 6) -= scale * hat[0];
  a.block<3, 3>(6, 0) -= scale * hat[1];
  a.block<3, 3>(6, 3) += scale * hat[0];
  return a;
}

Matrix9 positive_part(const Matrix9& a) {
  const Eigen::SelfAdjointEigenSolver<Matrix9> solver(a);
  const Vector9 clamped = solver.eigenvalues().cwiseMax(0.0);
  return solver.eigenvectors() * clamped.asDiagonal() * solver.eigenvectors().transpose();
}

}  // namespace

Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& f) {
  if (!f.allFinite()) return Matrix3::Identity();
  // Well-shaped elements (det F clearly positive, the usual case): Higham's scaled Newton
  // iteration X ← ½(γX + (γX)⁻ᵀ), γ = |det X|^(−1/3), which converges quadratically to the polar
  // rotation, a few times faster than the SVD.
  const double scale = f.squaredNorm();
  const double det = f.determinant();
  if (det > kNewtonPolarMinDet * scale * std::sqrt(scale)) {
    Matrix3 x = f;
    double det_x = det;
    for (int k = 0; k < kNewtonPolarIterations; ++k) {
      // The scaling speeds up the first iterations of a far-from-orthogonal X; near the answer
      // (det X ≈ 1) it is ≈ 1 and only costs the cube root.
      const double gamma = std::abs(det_x - 1.0) < kUnscaledPolarDet ? 1.0 : std::cbrt(1.0 / det_x);
      // (γX)⁻ᵀ = cof(X) / (γ det X), cof(X) = ∂det/∂X.
      const Matrix3 next = 0.5 * (gamma * x + determinant_gradient(x) * (1.0 / (gamma * det_x)));
      const double change = (next - x).squaredNorm();
      x = next;
      det_x = x.determinant();
      if (change < 1e-28) return x;
      if (!(det_x > 0.0)) break;
    }
  }
  const Eigen::JacobiSVD<Matrix3> svd(f, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 u = svd.matrixU();
  const Matrix3& v = svd.matrixV();
  // A reflection (det F < 0) goes into the smallest singular value (the last column).
  if (u.determinant() * v.determinant() < 0.0) u.col(2) = -u.col(2);
  return u * v.transpose();
}

double energy_density(const SoftBodyModel& model, const Eigen::Matrix3d& f) {
  const double mu = model.lame_mu;
  if (model.elastic_model == ElasticModel::kCorotated) {
    const Matrix3 r = polar_rotation(f);
    const double stretch = (r.transpose() * f).trace() - 3.0;
    return mu * (f - r).squaredNorm() + 0.5 * model.lame_lambda * stretch * stretch;
  }
  const double lambda = neo_lambda(model);
  const double j = f.determinant() - 1.0;
  return 0.5 * mu * (f.squaredNorm() - 3.0) - mu * j + 0.5 * lambda * j * j;
}

Eigen::Matrix3d first_piola_stress(const SoftBodyModel& model, const Eigen::Matrix3d& f) {
  if (model.elastic_model == ElasticModel::kCorotated) {
    const Matrix3 r = polar_rotation(f);
    const double stretch = (r.transpose() * f).trace() - 3.0;
    return 2.0 * model.lame_mu * (f - r) + (model.lame_lambda * stretch) * r;
  }
  const double lambda = neo_lambda(model);
  const double alpha = 1.0 + model.lame_mu / lambda;
  return model.lame_mu * f + (lambda * (f.determinant() - alpha)) * determinant_gradient(f);
}

ElasticPass add_elastic_forces(const SoftBodyModel& model, std::span<const Vec3> x,
                               std::span<const Vec3> v, std::span<Vec3> forces) {
  ElasticPass pass;
  const bool damped = !v.empty() && model.elastic_damping > 0.0;
  const bool corotated = model.elastic_model == ElasticModel::kCorotated;
  const double mu = model.lame_mu;
  const double lambda = corotated ? model.lame_lambda : neo_lambda(model);
  const double alpha = 1.0 + mu / lambda;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const Element e = element_of(model, t);
    const Matrix3 f = gradient_of(e, x);
    const double det = f.determinant();
    if (!(det >= pass.min_volume_ratio)) {
      pass.min_volume_ratio = det;
      pass.smallest_element = static_cast<std::int32_t>(t);
    }
    Matrix3 p;
    Matrix3 r;
    double psi = 0.0;
    if (corotated) r = polar_rotation(f);
    if (corotated) {
      const double stretch = (r.transpose() * f).trace() - 3.0;
      p = 2.0 * mu * (f - r) + (lambda * stretch) * r;
      psi = mu * (f - r).squaredNorm() + 0.5 * lambda * stretch * stretch;
    } else {
      p = mu * f + (lambda * (det - alpha)) * determinant_gradient(f);
      psi = 0.5 * mu * (f.squaredNorm() - 3.0) - mu * (det - 1.0) +
            0.5 * lambda * (det - 1.0) * (det - 1.0);
    }
    if (damped) p += damping_stress(model, f, gradient_of(e, v));
    pass.energy += e.volume * psi;
    scatter(e, p, forces);
  }
  return pass;
}

void add_elastic_damping_forces(const SoftBodyModel& model, std::span<const Vec3> frame,
                                std::span<const Vec3> v, std::span<Vec3> forces) {
  if (!(model.elastic_damping > 0.0)) return;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const Element e = element_of(model, t);
    scatter(e, damping_stress(model, gradient_of(e, frame), gradient_of(e, v)), forces);
  }
}

double elastic_energy(const SoftBodyModel& model, std::span<const Vec3> x) {
  double energy = 0.0;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const Element e = element_of(model, t);
    energy += e.volume * energy_density(model, gradient_of(e, x));
  }
  return energy;
}

ElasticPass smallest_volume_ratio(const SoftBodyModel& model, std::span<const Vec3> x) {
  ElasticPass pass;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const double det = gradient_of(element_of(model, t), x).determinant();
    if (!(det >= pass.min_volume_ratio)) {
      pass.min_volume_ratio = det;
      pass.smallest_element = static_cast<std::int32_t>(t);
    }
  }
  return pass;
}

void element_stiffness(const SoftBodyModel& model, std::span<const Vec3> x, std::size_t t,
                       ElementMatrix& k) {
  const Element e = element_of(model, t);
  const Matrix3 f = gradient_of(e, x);
  if (model.elastic_model == ElasticModel::kCorotated) {
    framed_stiffness(model, e, polar_rotation(f), 1.0, k);
    return;
  }
  const Matrix9 tangent = positive_part(neo_hookean_tangent(model, f));
  // B (9 × 12): vec(F) entry i + 3j depends on node a's coordinate i through b_a[j].
  Eigen::Matrix<double, 9, 12> b = Eigen::Matrix<double, 9, 12>::Zero();
  for (int a = 0; a < 4; ++a) {
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) b(i + 3 * j, 3 * a + i) = e.b[static_cast<std::size_t>(a)][j];
    }
  }
  k.noalias() = e.volume * (b.transpose() * tangent * b);
}

void element_damping(const SoftBodyModel& model, std::span<const Vec3> frame, std::size_t t,
                     ElementMatrix& k) {
  const Element e = element_of(model, t);
  framed_stiffness(model, e, gradient_of(e, frame), model.elastic_damping, k);
}

void add_stiffness_product(const SoftBodyModel& model, std::span<const Vec3> x,
                           std::span<const Vec3> p, std::span<Vec3> out) {
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const Element e = element_of(model, t);
    const Matrix3 r = polar_rotation(gradient_of(e, x));
    const Matrix3 local = r.transpose() * gradient_of(e, p);
    Matrix3 stress = model.lame_mu * (local + local.transpose());
    stress.diagonal().array() += model.lame_lambda * local.trace();
    const Matrix3 dp = r * stress;
    for (std::size_t a = 0; a < 4; ++a) {
      out[static_cast<std::size_t>(e.nodes[a])] += vec(dp * e.b[a]) * e.volume;
    }
  }
}

void add_node_stiffness_bound(const SoftBodyModel& model, std::span<double> stiffness) {
  const double modulus = model.lame_lambda + 2.0 * model.lame_mu;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const Element e = element_of(model, t);
    for (std::size_t a = 0; a < 4; ++a) {
      stiffness[static_cast<std::size_t>(e.nodes[a])] += e.volume * modulus * e.b[a].squaredNorm();
    }
  }
}

}  // namespace softplan::native
