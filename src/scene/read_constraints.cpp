// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `constraints` section (the
// material limits).
#include <string_view>

#include "scene/scene_reading.hpp"

namespace softplan::scene_detail {
namespace {

constexpr std::array<std::string_view, 4> kConstraintKeys{
    "max_spring_strain", "min_volume_ratio", "max_principal_strain", "min_element_volume_ratio"};

}  // namespace

void read_constraints(SceneReading& ctx, const MapReader& top) {
  const MapReader c = top.child("constraints", kConstraintKeys);
  ConstraintSettings& s = ctx.scene.constraints;
  c.read_number("max_spring_strain", s.max_spring_strain, NumberRule::positive());
  c.read_number("min_volume_ratio", s.min_volume_ratio, NumberRule::open_closed(0.0, 1.0));
  // Volumetric bodies' limits (a pressure body has no elements to break them).
  c.read_number("max_principal_strain", s.max_principal_strain, NumberRule::positive());
  c.read_number("min_element_volume_ratio", s.min_element_volume_ratio, NumberRule::open(0.0, 1.0));
}

}  // namespace softplan::scene_detail
