#pragma once
// The strain of a volumetric body's linear tetrahedra, from positions and the model only: the
// same measure for every backend (the monitor, the report, the strain colouring of frames).
// F = Ds·Dm⁻¹ per element (Ds the deformed edge matrix); its singular values σ1..σ3 are the
// principal stretches, det F = V/V0 the element's volume ratio (negative: inverted).

#include <cstdint>
#include <span>

#include "sim/soft_body_model.hpp"

namespace softplan {

struct ElementReading {
  double max_principal_strain = 0.0;   // max over elements and directions of |σ − 1|
  std::int32_t worst_element = -1;     // its element; -1 without elements
  double min_volume_ratio = 1.0;       // min over elements of det F
  std::int32_t smallest_element = -1;  // its element; -1 without elements
};

// The deformation gradient of element t at `positions` (#V, m), row-major.
[[nodiscard]] Mat3 deformation_gradient(const SoftBodyModel& model, std::span<const Vec3> positions,
                                        std::size_t t);
// The principal strain max |σ − 1| of one deformation gradient.
[[nodiscard]] double principal_strain(const Mat3& f);

// Every element of `model` at `positions` (#V, m). When `element_strain` is not empty (#T
// entries) each element's max |σ − 1| is written into it. A NaN anywhere is reported as the worst
// (never hidden).
[[nodiscard]] ElementReading measure_elements(const SoftBodyModel& model,
                                              std::span<const Vec3> positions,
                                              std::span<double> element_strain = {});

}  // namespace softplan
