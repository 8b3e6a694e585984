#pragma once
// The rotation of a deformed point set relative to its rest shape, and angles between axes.
// Used by the goal orientation test (task.goal_orientation) of elongated bodies.

#include <span>

#include "softplan/geometry/mat3.hpp"
#include "softplan/geometry/vec3.hpp"

namespace softplan {

// The rotation R minimising Σ w_i |R (p_i − p̄) − (q_i − q̄)|² over rotations, where p̄ and q̄ are
// the w-weighted means: the rotational part of the best-fit affine map from rest to current
// (Kabsch 1976; the "shape matching" rotation of Müller et al. 2005). `rest` and `current` are #V
// positions (m), `weights` #V non-negative masses (kg); a reflection is never returned. A
// degenerate set (all points on a line or fewer than three) gives the closest proper rotation
// the SVD finds; identity for an empty or zero-weight set.
Mat3 best_fit_rotation(std::span<const Vec3> rest, std::span<const Vec3> current,
                       std::span<const double> weights);

// Angle between two non-zero directions, degrees in [0, 180]; `symmetric`: a and −a are the same
// axis, so the result is in [0, 90].
double axis_angle_deg(const Vec3& a, const Vec3& b, bool symmetric);

}  // namespace softplan
