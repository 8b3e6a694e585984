#include "geometry/body_rotation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace softplan {

Mat3 best_fit_rotation(std::span<const Vec3> rest, std::span<const Vec3> current,
                       std::span<const double> weights) {
  const std::size_t n = std::min({rest.size(), current.size(), weights.size()});
  double total = 0.0;
  Vec3 rest_mean;
  Vec3 current_mean;
  for (std::size_t i = 0; i < n; ++i) {
    total += weights[i];
    rest_mean += weights[i] * rest[i];
    current_mean += weights[i] * current[i];
  }
  if (!(total > 0.0)) return Mat3::identity();
  rest_mean = rest_mean / total;
  current_mean = current_mean / total;
  // Cross-covariance H = Σ w (q − q̄)(p − p̄)ᵀ; R = U diag(1, 1, det(U Vᵀ)) Vᵀ for H = U S Vᵀ.
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = current[i] - current_mean;
    const Vec3 p = rest[i] - rest_mean;
    h += weights[i] * Eigen::Vector3d(q.x, q.y, q.z) * Eigen::RowVector3d(p.x, p.y, p.z);
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Eigen::Matrix3d r = svd.matrixU() * d * svd.matrixV().transpose();
  Mat3 out;
  for (int i = 0; i < 3; ++i) out.rows[static_cast<std::size_t>(i)] = {r(i, 0), r(i, 1), r(i, 2)};
  return out;
}

double axis_angle_deg(const Vec3& a, const Vec3& b, bool symmetric) {
  const double la = norm(a);
  const double lb = norm(b);
  if (!(la > 0.0) || !(lb > 0.0)) return 180.0;
  double c = std::clamp(dot(a, b) / (la * lb), -1.0, 1.0);
  if (symmetric) c = std::abs(c);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

}  // namespace softplan
