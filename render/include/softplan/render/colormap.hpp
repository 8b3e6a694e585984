#pragma once
// The strain colour map. Spring strain ε = (L − L0)/L0 is shown as the ratio s = ε / ε_max to the
// scene's strain limit (constraints.max_spring_strain), clamped to [0, 1]: compression (ε < 0) and
// rest both show the rest colour, anything at or beyond the limit the limit colour.
//
// The map is the blue-to-red part t ∈ [0.10, 0.85] of Google's "Turbo" map (A. Mikhailov, 2019),
// evaluated with its published degree-5 polynomial fit: perceptually ordered, with lightness
// rising towards the middle and falling again, so that equal steps of strain read as roughly
// equal steps of colour — unlike the rainbow/HSV ramp it replaces. s = 0 is (0.29, 0.35, 0.87),
// a mid blue; s = 0.5 a yellow-green; s = 1 (0.85, 0.23, 0.06), a red.

#include <cstdint>
#include <span>
#include <vector>

#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::render {

struct Rgb {
  float r = 0.0F;
  float g = 0.0F;
  float b = 0.0F;
};

// Turbo at t ∈ [0, 1] (clamped), components in [0, 1].
Rgb turbo(double t);

// The colour of strain ε for the limit ε_max > 0 (see the top of this file).
Rgb strain_colour(double strain, double strain_limit);

// Per-node strain from per-spring strain: the largest strain of the springs meeting at each node
// (the node is as overstretched as its worst spring), 0 for a node without springs.
//   springs: #S by 2 node indices; spring_strain: #S; returns #V (= node_count).
std::vector<double> node_strain_from_springs(std::span<const Edge> springs,
                                             std::span<const double> spring_strain,
                                             std::size_t node_count);

// What the colours measure: a pressure body's spring strain (L − L0)/L0, or a volumetric body's
// max principal strain max |σ − 1| of each tetrahedron (sim/element_strain.hpp), shown on the
// boundary faces the element bounds, on the same map against constraints.max_principal_strain.
enum class StrainMeasure : std::uint8_t { kSpring = 0, kPrincipal = 1 };

// The measure of the scene's body (kPrincipal exactly when it has a material), its limit, and the
// colour bar's title ("strain", "principal strain").
[[nodiscard]] StrainMeasure strain_measure_of(const Scene& scene);
[[nodiscard]] double strain_limit_of(const Scene& scene);
[[nodiscard]] const char* strain_title(StrainMeasure measure);

// Per-node strain from per-face strain (a volumetric body: each boundary face carries the strain
// of the element it bounds): the largest strain of the faces meeting at each node, 0 for a node on
// no face (an interior node). Colours are per vertex: a face of the most-strained element has all
// three corners at the maximum, so it is drawn in the limit's colour throughout; its neighbours
// blend towards it.  faces: #F; face_strain: #F; returns #V (= node_count).
std::vector<double> node_strain_from_faces(std::span<const Face> faces,
                                           std::span<const double> face_strain,
                                           std::size_t node_count);

}  // namespace softplan::render
