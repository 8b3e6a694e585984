#pragma once
// SoftBodyModel: the constant part of a pressure soft body, built once and shared by every
// backend (MuJoCo's mjModel / mjData split). Arrays are indexed by node (#V), face (#F) or
// spring (#S). SI units.

#include <cstdint>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/geometry/mat3.hpp"
#include "softplan/geometry/tet_mesh.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

struct Spring {
  std::int32_t i = 0;
  std::int32_t j = 0;
  double rest_length = 0.0;  // m
  double stiffness = 0.0;    // N/m
  double damping = 0.0;      // N·s/m, along the spring axis
};

struct SoftBodyModel {
  std::vector<Vec3> rest_positions;     // #V, world frame at t = 0 (centroid at body.position)
  std::vector<Face> faces;              // #F, outward CCW
  std::vector<Spring> springs;          // structural, one per unique mesh edge
  std::vector<Spring> bending_springs;  // across each interior edge; empty when bending is off
  std::vector<double> masses;           // #V, kg (lumped)
  std::vector<double> inverse_masses;   // #V; 0 for a pinned node
  // #V flags, 1 = pinned (an anchored node of a soft obstacle: it never moves, its inverse mass is
  // 0, its lumped mass stays in `masses`); empty when no node is pinned.
  std::vector<std::uint8_t> pinned;
  std::vector<std::int32_t> incident_face_count;  // #V
  double total_mass = 0.0;                        // kg
  double rest_volume = 0.0;                       // m³, by the model's volume method at rest
  double gas_amount = 0.0;                        // nRT, J: P = nRT / V
  VolumeMethod volume_method = VolumeMethod::kExact;
  PressureDistribution pressure_distribution = PressureDistribution::kThirds;
  double friction = 0.5;
  double restitution = 0.0;
  double bounding_radius = 0.0;  // m, max distance of a rest node from the rest centroid

  // A volumetric (FEM) body: linear tetrahedra over the same nodes (faces are then the boundary
  // of the tets, face_tets the element each face bounds). All empty for a pressure body, which
  // has no elastic elements (springs and gas only); a volumetric body has no springs and no gas.
  std::vector<Tet> tets;                 // #T, positively oriented at rest
  std::vector<Mat3> rest_shape_inverse;  // #T, Dm⁻¹, Dm = [x1 − x0, x2 − x0, x3 − x0] at rest
  std::vector<double> rest_tet_volumes;  // #T, m³, > 0
  std::vector<std::int32_t> face_tets;   // #F, the tet each boundary face belongs to
  ElasticModel elastic_model = ElasticModel::kCorotated;
  double lame_mu = 0.0;          // Pa, μ = E / (2(1 + ν))
  double lame_lambda = 0.0;      // Pa, λ = E ν / ((1 + ν)(1 − 2ν))
  double youngs_modulus = 0.0;   // Pa, E (kept for the backends' own mappings)
  double poisson_ratio = 0.0;    // ν
  double density = 0.0;          // kg/m³
  double elastic_damping = 0.0;  // s, MaterialSettings::damping (Kelvin–Voigt)

  [[nodiscard]] bool volumetric() const { return !tets.empty(); }

  [[nodiscard]] std::size_t node_count() const { return rest_positions.size(); }
};

// A 64-bit FNV-1a hash of everything in the model (the bits of every number): equal models give
// equal fingerprints, so a snapshot can say which model it was taken of.
[[nodiscard]] std::uint64_t model_fingerprint(const SoftBodyModel& model);

// Builds the model from scene.body (its validated mesh, moved to body.position).
Result<SoftBodyModel> build_soft_body_model(const Scene& scene);

// The model of scene.soft_obstacles[index]: its rest mesh turned by its rotation about the
// centroid, placed at its position, the nodes inside its anchor boxes pinned. Errors are located
// at the obstacle's item in the file.
Result<SoftBodyModel> build_soft_obstacle_model(const Scene& scene, std::size_t index);

// A volumetric body's model from its rest tets (placed where they are) and body.material (the
// defaults when unset): the boundary faces, lumped masses ρV/4 per corner, Dm⁻¹ and rest volumes
// per tet, the Lamé parameters; no springs, no gas. The mesh must be valid (positively oriented
// tets of positive volume): the scene loader checks it. For tests and benchmarks too.
SoftBodyModel build_volumetric_model(const TetMesh& rest, const BodySettings& body);

// Same from an explicit mesh (centred anywhere) for tests and benchmarks: the mesh is used as is.
SoftBodyModel build_soft_body_model(const TriMesh& rest_mesh, const BodySettings& body);

}  // namespace softplan
