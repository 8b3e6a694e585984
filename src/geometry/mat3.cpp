#include "softplan/geometry/mat3.hpp"

#include <cmath>
#include <numbers>

namespace softplan {

Mat3 rotation_from_euler_deg(const Vec3& angles_deg) {
  const double to_rad = std::numbers::pi / 180.0;
  const double cx = std::cos(angles_deg.x * to_rad), sx = std::sin(angles_deg.x * to_rad);
  const double cy = std::cos(angles_deg.y * to_rad), sy = std::sin(angles_deg.y * to_rad);
  const double cz = std::cos(angles_deg.z * to_rad), sz = std::sin(angles_deg.z * to_rad);
  const Mat3 rx{{Vec3{1, 0, 0}, Vec3{0, cx, -sx}, Vec3{0, sx, cx}}};
  const Mat3 ry{{Vec3{cy, 0, sy}, Vec3{0, 1, 0}, Vec3{-sy, 0, cy}}};
  const Mat3 rz{{Vec3{cz, -sz, 0}, Vec3{sz, cz, 0}, Vec3{0, 0, 1}}};
  return rz * (ry * rx);
}

}  // namespace softplan
