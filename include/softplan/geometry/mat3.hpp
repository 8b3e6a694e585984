#pragma once
/// @file
/// Mat3: a row-major 3x3 matrix, used for rigid rotations of obstacles.

#include <array>

#include "softplan/geometry/vec3.hpp"

namespace softplan {

/// A row-major 3x3 matrix; default-constructed it is the identity.
struct Mat3 {
  std::array<Vec3, 3> rows{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};  ///< rows[i] is row i

  /// The identity matrix (no rotation).
  static constexpr Mat3 identity() { return Mat3{}; }
  /// The transpose; for a rotation, its inverse (world -> object frame).
  [[nodiscard]] constexpr Mat3 transposed() const {
    return Mat3{{Vec3{rows[0].x, rows[1].x, rows[2].x}, Vec3{rows[0].y, rows[1].y, rows[2].y},
                 Vec3{rows[0].z, rows[1].z, rows[2].z}}};
  }
};

/// The matrix-vector product m·v (rotates v from the object frame to the world for a rotation).
constexpr Vec3 operator*(const Mat3& m, const Vec3& v) {
  return {dot(m.rows[0], v), dot(m.rows[1], v), dot(m.rows[2], v)};
}
/// The matrix product a·b (b applied first, then a).
constexpr Mat3 operator*(const Mat3& a, const Mat3& b) {
  const Mat3 bt = b.transposed();
  Mat3 r;
  for (int i = 0; i < 3; ++i) {
    r.rows[i] =
        Vec3{dot(a.rows[i], bt.rows[0]), dot(a.rows[i], bt.rows[1]), dot(a.rows[i], bt.rows[2])};
  }
  return r;
}

/// Rotation from Euler angles in degrees, applied about the fixed x, then y, then z axes:
/// R = Rz(z) * Ry(y) * Rx(x). This is the convention of the scene format's `rotation_deg`.
Mat3 rotation_from_euler_deg(const Vec3& angles_deg);

}  // namespace softplan
