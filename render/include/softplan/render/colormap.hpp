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

#include <span>
#include <vector>

#include "softplan/geometry/tri_mesh.hpp"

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

}  // namespace softplan::render
