#pragma once
/// @file
/// Vec3: three doubles, SI units wherever they are positions (m), velocities (m/s) or forces (N).
/// A plain aggregate so that std::vector<Vec3> is one contiguous #V by 3 array of doubles.

#include <cmath>

namespace softplan {

/// A 3-vector of doubles (a position in m, a velocity in m/s, a force in N, ...); zero by default.
struct Vec3 {
  double x = 0.0;  ///< first coordinate
  double y = 0.0;  ///< second coordinate (+y is "up" with the default gravity)
  double z = 0.0;  ///< third coordinate

  /// Coordinate i: 0 x, 1 y, anything else z.
  constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  /// Coordinate i: 0 x, 1 y, anything else z.
  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

  /// Adds o componentwise.
  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  /// Subtracts o componentwise.
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  /// Scales every coordinate by s.
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  /// Exact equality of all three coordinates (NaN is unequal to everything).
  friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

/// Componentwise sum a + b.
constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
/// Componentwise difference a − b.
constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
/// The opposite vector −a.
constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
/// a scaled by s.
constexpr Vec3 operator*(Vec3 a, double s) { return a *= s; }
/// a scaled by s.
constexpr Vec3 operator*(double s, Vec3 a) { return a *= s; }
/// a divided by s componentwise (no check: s = 0 gives inf or NaN).
constexpr Vec3 operator/(const Vec3& a, double s) { return {a.x / s, a.y / s, a.z / s}; }

/// The dot product a·b.
constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
/// The cross product a × b (right-handed).
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// The squared Euclidean length |a|² (no square root).
constexpr double squared_norm(const Vec3& a) { return dot(a, a); }
/// The Euclidean length |a|.
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
/// Unit vector along a; the zero vector stays zero (no NaN).
inline Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return n > 0.0 ? a / n : Vec3{};
}
/// The componentwise minimum of a and b (a box's lower corner).
constexpr Vec3 component_min(const Vec3& a, const Vec3& b) {
  return {a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z};
}
/// The componentwise maximum of a and b (a box's upper corner).
constexpr Vec3 component_max(const Vec3& a, const Vec3& b) {
  return {a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z};
}
/// Whether all three coordinates are finite (no NaN, no infinity).
inline bool is_finite(const Vec3& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

}  // namespace softplan
