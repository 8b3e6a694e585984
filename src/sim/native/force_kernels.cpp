#include "sim/native/force_kernels.hpp"

#include <cmath>

#include "geometry/measures.hpp"

namespace softplan::native {

double exact_volume(std::span<const Vec3> positions, std::span<const Face> faces) {
  // Four interleaved partial sums: the same fixed order every call (deterministic), and four
  // independent add chains instead of one latency-bound chain.
  const Vec3* x = positions.data();
  const std::size_t n = faces.size();
  const Face* f = faces.data();
  // About a vertex of the body, not the origin (signed_volume: far from the origin the terms
  // about it cancel to noise).
  if (n == 0) return 0.0;
  const Vec3 o = x[f[0][0]];
  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    for (std::size_t lane = 0; lane < 4; ++lane) {
      const Face& face = f[k + lane];
      sum[lane] += dot(x[face[0]] - o, cross(x[face[1]] - o, x[face[2]] - o));
    }
  }
  for (; k < n; ++k) sum[0] += dot(x[f[k][0]] - o, cross(x[f[k][1]] - o, x[f[k][2]] - o));
  return ((sum[0] + sum[1]) + (sum[2] + sum[3])) / 6.0;
}

double model_volume(const SoftBodyModel& model, std::span<const Vec3> positions) {
  return model.volume_method == VolumeMethod::kExact ? exact_volume(positions, model.faces)
                                                     : bounding_ellipsoid_volume(positions);
}

SpringArrays SpringArrays::from(std::span<const Spring> springs) {
  SpringArrays out;
  out.pairs.reserve(springs.size());
  out.rest_lengths.reserve(springs.size());
  bool uniform = true;
  for (const Spring& s : springs) {
    out.pairs.push_back({s.i, s.j});
    out.rest_lengths.push_back(s.rest_length);
    uniform =
        uniform && s.stiffness == springs.front().stiffness && s.damping == springs.front().damping;
  }
  if (!springs.empty()) {
    out.uniform_stiffness = springs.front().stiffness;
    out.uniform_damping = springs.front().damping;
  }
  if (!uniform) {
    for (const Spring& s : springs) {
      out.stiffness.push_back(s.stiffness);
      out.damping.push_back(s.damping);
    }
  }
  return out;
}

namespace {

// Structural springs come sorted by their first node, so runs of springs share node i: its force
// is summed in a register and stored once per run, instead of a read-modify-write of f[i] per
// spring (a store-to-load chain that dominated the loop). Any order stays correct: the run simply
// ends whenever i changes, and j ≠ i inside a run.
template <bool kUniform>
void spring_loop(const SpringArrays& springs, const Vec3* x, const Vec3* v, Vec3* f) {
  const std::size_t count = springs.size();
  const Edge* pairs = springs.pairs.data();
  const double* rest = springs.rest_lengths.data();
  const double* k_each = springs.stiffness.data();
  const double* c_each = springs.damping.data();
  std::int32_t current = pairs[0][0];
  Vec3 current_force;
  for (std::size_t s = 0; s < count; ++s) {
    const std::int32_t i = pairs[s][0];
    const std::int32_t j = pairs[s][1];
    if (i != current) {
      f[current] += current_force;
      current = i;
      current_force = Vec3{};
    }
    const Vec3 d = x[i] - x[j];
    const double length_sq = dot(d, d);
    if (!(length_sq > 0.0)) continue;  // coincident nodes: no axis, no force
    const double length = std::sqrt(length_sq);
    const double inverse_length = 1.0 / length;
    const double k = kUniform ? springs.uniform_stiffness : k_each[s];
    const double c = kUniform ? springs.uniform_damping : c_each[s];
    // k (L − L0) + c (v_i − v_j)·û, then F_i = −magnitude·û = −(magnitude/L)·d.
    const double magnitude = k * (length - rest[s]) + c * dot(v[i] - v[j], d) * inverse_length;
    const Vec3 force = d * (magnitude * inverse_length);
    current_force -= force;
    f[j] += force;
  }
  f[current] += current_force;
}

}  // namespace

void add_spring_forces(const SpringArrays& springs, std::span<const Vec3> positions,
                       std::span<const Vec3> velocities, std::span<Vec3> forces) {
  if (springs.size() == 0) return;
  if (springs.uniform()) {
    spring_loop<true>(springs, positions.data(), velocities.data(), forces.data());
  } else {
    spring_loop<false>(springs, positions.data(), velocities.data(), forces.data());
  }
}

double max_spring_strain(const SpringArrays& springs, std::span<const Vec3> positions) {
  if (springs.size() == 0) return 0.0;
  // Track the largest (L/L0)² by comparison; the division runs only when the maximum moves.
  const Vec3* x = positions.data();
  const Edge* pairs = springs.pairs.data();
  const double* rest = springs.rest_lengths.data();
  double best = 0.0;
  for (std::size_t s = 0; s < springs.size(); ++s) {
    const Vec3 d = x[pairs[s][0]] - x[pairs[s][1]];
    const double length_sq = dot(d, d);
    const double rest_sq = rest[s] * rest[s];
    if (length_sq > best * rest_sq && rest_sq > 0.0) best = length_sq / rest_sq;
  }
  return std::sqrt(best) - 1.0;
}

void add_pressure_forces(const SoftBodyModel& model, double pressure,
                         std::span<const Vec3> positions, std::span<Vec3> forces) {
  const Vec3* x = positions.data();
  Vec3* f = forces.data();
  if (model.pressure_distribution == PressureDistribution::kThirds) {
    // F_f / 3 = P · ½ (b − a) × (c − a) / 3.
    const double scale = pressure / 6.0;
    for (const Face& face : model.faces) {
      const Vec3& a = x[face[0]];
      const Vec3 share = cross(x[face[1]] - a, x[face[2]] - a) * scale;
      f[face[0]] += share;
      f[face[1]] += share;
      f[face[2]] += share;
    }
    return;
  }
  const std::int32_t* valence = model.incident_face_count.data();
  const double scale = pressure / 2.0;
  for (const Face& face : model.faces) {
    const Vec3& a = x[face[0]];
    const Vec3 face_force = cross(x[face[1]] - a, x[face[2]] - a) * scale;
    for (const std::int32_t vertex : face) {
      f[vertex] += face_force / static_cast<double>(valence[vertex]);
    }
  }
}

void add_gravity_and_drag(std::span<const double> masses, const Vec3& gravity, double drag,
                          std::span<const Vec3> velocities, std::span<Vec3> forces,
                          bool overwrite) {
  const std::size_t n = masses.size();
  const double* m = masses.data();
  const Vec3* v = velocities.data();
  Vec3* f = forces.data();
  if (overwrite) {
    if (drag == 0.0) {
      for (std::size_t i = 0; i < n; ++i) f[i] = gravity * m[i];
    } else {
      for (std::size_t i = 0; i < n; ++i) f[i] = (gravity - v[i] * drag) * m[i];
    }
    return;
  }
  if (drag == 0.0) {
    for (std::size_t i = 0; i < n; ++i) f[i] += gravity * m[i];
    return;
  }
  for (std::size_t i = 0; i < n; ++i) f[i] += (gravity - v[i] * drag) * m[i];
}

void volume_gradient(std::span<const Vec3> positions, std::span<const Face> faces,
                     std::span<Vec3> gradient) {
  const Vec3* x = positions.data();
  Vec3* g = gradient.data();
  for (std::size_t i = 0; i < gradient.size(); ++i) g[i] = Vec3{};
  for (const Face& face : faces) {
    const Vec3& a = x[face[0]];
    const Vec3 share = cross(x[face[1]] - a, x[face[2]] - a) * (1.0 / 6.0);
    g[face[0]] += share;
    g[face[1]] += share;
    g[face[2]] += share;
  }
}

}  // namespace softplan::native
