#include "run/surface_strain.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace softplan::run {

SurfaceStrain surface_strain(const SoftBodyModel& model, std::span<const Vec3> positions) {
  SurfaceStrain out;
  if (!model.volumetric() || positions.size() != model.node_count()) return out;
  out.element = std::vector<double>(model.tets.size(), 0.0);
  out.reading = measure_elements(model, positions, out.element);
  out.face = std::vector<double>(model.faces.size(), std::nan(""));
  for (std::size_t f = 0; f < model.faces.size() && f < model.face_tets.size(); ++f) {
    const std::int32_t t = model.face_tets[f];
    if (t >= 0 && static_cast<std::size_t>(t) < out.element.size())
      out.face[f] = out.element[static_cast<std::size_t>(t)];
  }
  return out;
}

}  // namespace softplan::run
