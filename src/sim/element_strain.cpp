#include "sim/element_strain.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace softplan {

Mat3 deformation_gradient(const SoftBodyModel& model, std::span<const Vec3> positions,
                          std::size_t t) {
  const Tet& tet = model.tets[t];
  const Vec3& x0 = positions[static_cast<std::size_t>(tet[0])];
  const Vec3 e1 = positions[static_cast<std::size_t>(tet[1])] - x0;
  const Vec3 e2 = positions[static_cast<std::size_t>(tet[2])] - x0;
  const Vec3 e3 = positions[static_cast<std::size_t>(tet[3])] - x0;
  const Mat3 ds{{Vec3{e1.x, e2.x, e3.x}, Vec3{e1.y, e2.y, e3.y}, Vec3{e1.z, e2.z, e3.z}}};
  return ds * model.rest_shape_inverse[t];
}

double principal_strain(const Mat3& f) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    const Vec3& row = f.rows[static_cast<std::size_t>(r)];
    m(r, 0) = row.x;
    m(r, 1) = row.y;
    m(r, 2) = row.z;
  }
  if (!m.allFinite()) return std::nan("");
  // σ² are the eigenvalues of the right Cauchy–Green tensor C = FᵀF (symmetric, ≥ 0).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m.transpose() * m,
                                                              Eigen::EigenvaluesOnly);
  double worst = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double sigma = std::sqrt(std::max(solver.eigenvalues()(k), 0.0));
    worst = std::max(worst, std::abs(sigma - 1.0));
  }
  return worst;
}

ElementReading measure_elements(const SoftBodyModel& model, std::span<const Vec3> positions,
                                std::span<double> element_strain) {
  ElementReading reading;
  if (positions.size() != model.node_count()) return reading;
  reading.max_principal_strain = -1.0;  // any real strain is ≥ 0
  reading.min_volume_ratio = 2.0;
  bool first_volume = true;
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    const Mat3 f = deformation_gradient(model, positions, t);
    const double strain = principal_strain(f);
    const double ratio = dot(f.rows[0], cross(f.rows[1], f.rows[2]));
    if (!element_strain.empty()) element_strain[t] = strain;
    // `!(a <= b)` so that a NaN is reported rather than hidden.
    if (!(strain <= reading.max_principal_strain)) {
      reading.max_principal_strain = strain;
      reading.worst_element = static_cast<std::int32_t>(t);
    }
    if (first_volume || !(ratio >= reading.min_volume_ratio)) {
      reading.min_volume_ratio = ratio;
      reading.smallest_element = static_cast<std::int32_t>(t);
      first_volume = false;
    }
  }
  if (reading.worst_element < 0) reading.max_principal_strain = 0.0;
  if (reading.smallest_element < 0) reading.min_volume_ratio = 1.0;
  return reading;
}

}  // namespace softplan
