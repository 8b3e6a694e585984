#pragma once
// What a volumetric body's surface is coloured by (frames, `view`, Python's render and accessors):
// each element's max principal strain (sim/element_strain.hpp, the monitor's own measure) carried
// to the boundary faces it bounds. The renderer takes plain per-face numbers, not the model.

#include <span>
#include <vector>

#include "sim/element_strain.hpp"
#include "sim/soft_body_model.hpp"

namespace softplan::run {

struct SurfaceStrain {
  std::vector<double> element;  // #T, max |σ − 1| of each tetrahedron
  std::vector<double> face;     // #F, the strain of the element face f bounds (model.face_tets)
  ElementReading reading;       // the extremes and where (worst_element)
};

// The strain of `model` at `positions` (#V, m). Empty vectors for a pressure body (no elements)
// or positions that do not match the model; a face whose element index is out of range gets NaN
// (drawn in the limit's colour, never read out of bounds).
[[nodiscard]] SurfaceStrain surface_strain(const SoftBodyModel& model,
                                           std::span<const Vec3> positions);

}  // namespace softplan::run
