// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `follower` section.
#include <string_view>

#include "scene/scene_enums.hpp"
#include "scene/scene_reading.hpp"

namespace softplan::scene_detail {
namespace {

constexpr std::array<std::string_view, 7> kFollowerKeys{
    "type",       "speed",         "force", "constraint_stiffness", "activation_radius",
    "stall_time", "stall_distance"};

}  // namespace

void read_follower(SceneReading& ctx, const MapReader& top) {
  const MapReader f = top.child("follower", kFollowerKeys);
  FollowerSettings& s = ctx.scene.follower;
  f.read_enum("type", s.kind, kFollowerKinds);
  f.read_number("speed", s.speed, NumberRule::positive());
  f.read_number("force", s.force, NumberRule::non_negative());
  f.read_number("constraint_stiffness", s.constraint_stiffness, NumberRule::non_negative());
  f.read_number("activation_radius", s.activation_radius, NumberRule::positive());
  f.read_number("stall_time", s.stall_time, NumberRule::positive());
  f.read_number("stall_distance", s.stall_distance, NumberRule::non_negative());
}

}  // namespace softplan::scene_detail
