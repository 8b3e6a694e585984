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

namespace softplan::native {
namespace {

// The per-item passes are built twice, for AVX2 and the baseline, and the loader picks one at
// start-up (GCC function multi-versioning): 4 lanes where the CPU has them, 2 elsewhere, the same
// IEEE operations in both (-ffp-contract=off: no fused multiply-add), hence the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SOFTPLAN_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SOFTPLAN_VECTOR_CLONES
#endif

// The body of spring_loop per spring, in the same operation order: d = x_i − x_j,
// magnitude = k (L − L0) + c (v_i − v_j)·d / L, F_j = d · (magnitude / L).
struct SpringColumns {
  const std::int32_t* __restrict i;
  const std::int32_t* __restrict j;
  const double* __restrict rest;
  const double* __restrict x;
  const double* __restrict y;
  const double* __restrict z;
  const double* __restrict vx;
  const double* __restrict vy;
  const double* __restrict vz;
  double* __restrict fx;
  double* __restrict fy;
  double* __restrict fz;
  std::uint8_t* __restrict active;
};

inline void spring_item(const SpringColumns& c, std::size_t s, double k, double damping) {
  const std::int32_t i = c.i[s];
  const std::int32_t j = c.j[s];
  const double dx = c.x[i] - c.x[j];
  const double dy = c.y[i] - c.y[j];
  const double dz = c.z[i] - c.z[j];
  const double length_sq = dx * dx + dy * dy + dz * dz;
  const double length = std::sqrt(length_sq);
  const double inverse_length = 1.0 / length;
  const double relative =
      (c.vx[i] - c.vx[j]) * dx + (c.vy[i] - c.vy[j]) * dy + (c.vz[i] - c.vz[j]) * dz;
  const double magnitude = k * (length - c.rest[s]) + damping * relative * inverse_length;
  const double scale = magnitude * inverse_length;
  c.fx[s] = dx * scale;
  c.fy[s] = dy * scale;
  c.fz[s] = dz * scale;
  c.active[s] = length_sq > 0.0 ? 1 : 0;
}

SOFTPLAN_VECTOR_CLONES
void uniform_spring_pass(SpringColumns c, std::size_t begin, std::size_t end, double k,
                         double damping) {
  for (std::size_t s = begin; s < end; ++s) spring_item(c, s, k, damping);
}

SOFTPLAN_VECTOR_CLONES
void spring_pass(SpringColumns c, std::size_t begin, std::size_t end, const double* __restrict k,
                 const double* __restrict damping) {
  for (std::size_t s = begin; s < end; ++s) spring_item(c, s, k[s], damping[s]);
}

struct FaceColumns {
  const std::int32_t* __restrict a;
  const std::int32_t* __restrict b;
  const std::int32_t* __restrict c;
  const double* __restrict x;
  const double* __restrict y;
  const double* __restrict z;
  double* __restrict sx;
  double* __restrict sy;
  double* __restrict sz;
};

// cross(x_b − x_a, x_c − x_a) · scale, component by component as cross() computes it. The
// passes take their columns by value: a local copy no store can alias, so the loop vectorises.
SOFTPLAN_VECTOR_CLONES
void face_pass(FaceColumns f, std::size_t begin, std::size_t end, double scale) {
  for (std::size_t k = begin; k < end; ++k) {
    const std::int32_t a = f.a[k];
    const std::int32_t b = f.b[k];
    const std::int32_t c = f.c[k];
    const double ux = f.x[b] - f.x[a];
    const double uy = f.y[b] - f.y[a];
    const double uz = f.z[b] - f.z[a];
    const double wx = f.x[c] - f.x[a];
    const double wy = f.y[c] - f.y[a];
    const double wz = f.z[c] - f.z[a];
    f.sx[k] = (uy * wz - uz * wy) * scale;
    f.sy[k] = (uz * wx - ux * wz) * scale;
    f.sz[k] = (ux * wy - uy * wx) * scale;
  }
}

// exact_volume's term of face k: (x_a − o) · ((x_b − o) × (x_c − o)).
void volume_terms(const Vec3* x, const Face* faces, const Vec3& o, double* terms, std::size_t begin,
                  std::size_t end) {
  for (std::size_t k = begin; k < end; ++k) {
    const Face& face = faces[k];
    terms[k] = dot(x[face[0]] - o, cross(x[face[1]] - o, x[face[2]] - o));
  }
}

// exact_volume's fixed order: four interleaved partial sums, the tail into the first.
double sum_volume_terms(const double* terms, std::size_t n) {
  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    for (std::size_t lane = 0; lane < 4; ++lane) sum[lane] += terms[k + lane];
  }
  for (; k < n; ++k) sum[0] += terms[k];
  return ((sum[0] + sum[1]) + (sum[2] + sum[3])) / 6.0;
}

// Incidence lists in CSR form: for each node the items (ascending) that name it.
template <typename Corners>
void build_incidence(std::size_t nodes, std::size_t items, const Corners& corners,
                     std::vector<std::int32_t>& begin, std::vector<std::int32_t>& list) {
  begin.assign(nodes + 1, 0);
  for (std::size_t k = 0; k < items; ++k) {
    for (const std::int32_t n : corners(k)) ++begin[static_cast<std::size_t>(n) + 1];
  }
  for (std::size_t n = 0; n < nodes; ++n) begin[n + 1] += begin[n];
  list.resize(static_cast<std::size_t>(begin[nodes]));
  std::vector<std::int32_t> fill(nodes, 0);  // the next free slot of each node's list
  for (std::size_t n = 0; n < nodes; ++n) fill[n] = begin[n];
  for (std::size_t k = 0; k < items; ++k) {
    for (const std::int32_t n : corners(k)) {
      list[static_cast<std::size_t>(fill[static_cast<std::size_t>(n)]++)] =
          static_cast<std::int32_t>(k);
    }
  }
}

}  // namespace

void NodeColumns::assign(std::span<const Vec3> points, WorkerPool* pool) {
  x.resize(points.size());
  y.resize(points.size());
  z.resize(points.size());
  const Vec3* p = points.data();
  parallel_blocks(pool, points.size(), kForceBlock, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      x[i] = p[i].x;
      y[i] = p[i].y;
      z[i] = p[i].z;
    }
  });
}

SpringKernel::SpringKernel(std::span<const Spring> springs, std::size_t nodes)
    : arrays_(SpringArrays::from(springs)) {
  const std::size_t count = springs.size();
  first_.resize(count);
  second_.resize(count);
  for (std::size_t s = 0; s < count; ++s) {
    first_[s] = springs[s].i;
    second_[s] = springs[s].j;
  }
  fx_.resize(count);
  fy_.resize(count);
  fz_.resize(count);
  active_.resize(count);
  // One entry per j end, one per run of consecutive springs sharing i (the scalar loop's runs).
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> per_node(nodes);
  std::vector<std::size_t> open_run(nodes, 0);  // the entry of node i's current run
  for (std::size_t s = 0; s < count; ++s) {
    const auto i = static_cast<std::size_t>(first_[s]);
    const auto spring = static_cast<std::int32_t>(s);
    if (s > 0 && first_[s - 1] == first_[s]) {
      ++per_node[i][open_run[i]].second;
    } else {
      open_run[i] = per_node[i].size();
      per_node[i].push_back({spring, 1});
    }
    per_node[static_cast<std::size_t>(second_[s])].push_back({spring, 0});
  }
  node_begin_.assign(nodes + 1, 0);
  for (std::size_t n = 0; n < nodes; ++n) {
    node_begin_[n + 1] = node_begin_[n] + static_cast<std::int32_t>(per_node[n].size());
    for (const auto& [spring, run] : per_node[n]) {
      entry_spring_.push_back(spring);
      entry_run_.push_back(run);
    }
  }
}

void SpringKernel::node_pass(std::size_t begin, std::size_t end, Vec3* f) const {
  for (std::size_t n = begin; n < end; ++n) {
    Vec3 sum = f[n];
    for (auto e = static_cast<std::size_t>(node_begin_[n]);
         e < static_cast<std::size_t>(node_begin_[n + 1]); ++e) {
      const auto s = static_cast<std::size_t>(entry_spring_[e]);
      const std::int32_t run = entry_run_[e];
      if (run == 0) {
        if (active_[s] != 0) sum += Vec3{fx_[s], fy_[s], fz_[s]};
        continue;
      }
      Vec3 run_force;
      for (std::size_t r = s; r < s + static_cast<std::size_t>(run); ++r) {
        if (active_[r] != 0) run_force -= Vec3{fx_[r], fy_[r], fz_[r]};
      }
      sum += run_force;
    }
    f[n] = sum;
  }
}

void SpringKernel::add_forces(const NodeColumns& x, const NodeColumns& v, std::span<Vec3> forces,
                              WorkerPool* pool) {
  const std::size_t count = first_.size();
  if (count == 0) return;
  const SpringColumns c{first_.data(), second_.data(), arrays_.rest_lengths.data(),
                        x.x.data(),    x.y.data(),     x.z.data(),
                        v.x.data(),    v.y.data(),     v.z.data(),
                        fx_.data(),    fy_.data(),     fz_.data(),
                        active_.data()};
  parallel_blocks(pool, count, kForceBlock, [&](std::size_t begin, std::size_t end) {
    if (arrays_.uniform()) {
      uniform_spring_pass(c, begin, end, arrays_.uniform_stiffness, arrays_.uniform_damping);
    } else {
      spring_pass(c, begin, end, arrays_.stiffness.data(), arrays_.damping.data());
    }
  });
  Vec3* f = forces.data();
  parallel_blocks(pool, forces.size(), kForceBlock,
                  [&](std::size_t begin, std::size_t end) { node_pass(begin, end, f); });
}

PressureKernel::PressureKernel(const SoftBodyModel& model) {
  const std::size_t count = model.faces.size();
  a_.reserve(count);
  b_.reserve(count);
  c_.reserve(count);
  for (const Face& face : model.faces) {
    a_.push_back(face[0]);
    b_.push_back(face[1]);
    c_.push_back(face[2]);
  }
  sx_.assign(count, 0.0);
  sy_.assign(count, 0.0);
  sz_.assign(count, 0.0);
  terms_.assign(count, 0.0);
  build_incidence(
      model.node_count(), count, [&](std::size_t k) { return model.faces[k]; }, node_begin_,
      node_faces_);
}

double PressureKernel::volume(const SoftBodyModel& model, std::span<const Vec3> positions,
                              WorkerPool* pool) {
  if (model.volume_method != VolumeMethod::kExact) return model_volume(model, positions);
  const std::size_t n = model.faces.size();
  if (n == 0) return 0.0;
  const Vec3* x = positions.data();
  const Face* faces = model.faces.data();
  const Vec3 o = x[faces[0][0]];
  parallel_blocks(pool, n, kForceBlock, [&](std::size_t begin, std::size_t end) {
    volume_terms(x, faces, o, terms_.data(), begin, end);
  });
  return sum_volume_terms(terms_.data(), n);
}

void PressureKernel::add_forces(const SoftBodyModel& model, double pressure, const NodeColumns& x,
                                std::span<Vec3> forces, WorkerPool* pool) {
  const bool thirds = model.pressure_distribution == PressureDistribution::kThirds;
  const double scale = thirds ? pressure / 6.0 : pressure / 2.0;
  const FaceColumns columns{a_.data(),  b_.data(),  c_.data(),  x.x.data(), x.y.data(),
                            x.z.data(), sx_.data(), sy_.data(), sz_.data()};
  parallel_blocks(pool, a_.size(), kForceBlock, [&](std::size_t begin, std::size_t end) {
    face_pass(columns, begin, end, scale);
  });
  Vec3* f = forces.data();
  const std::int32_t* valence = model.incident_face_count.data();
  parallel_blocks(pool, forces.size(), kForceBlock, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      Vec3 sum = f[i];
      for (auto e = static_cast<std::size_t>(node_begin_[i]);
           e < static_cast<std::size_t>(node_begin_[i + 1]); ++e) {
        const auto k = static_cast<std::size_t>(node_faces_[e]);
        const Vec3 share{sx_[k], sy_[k], sz_[k]};
        sum += thirds ? share : share / static_cast<double>(valence[i]);
      }
      f[i] = sum;
    }
  });
}

}  // namespace softplan::native
