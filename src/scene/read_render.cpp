// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `render` section and its
// camera.
#include <string>
#include <string_view>

#include "scene/scene_reading.hpp"

namespace softplan::scene_detail {
namespace {

constexpr std::array<std::string_view, 4> kRenderKeys{"camera", "width", "height", "fps"};

constexpr std::array<std::string_view, 5> kCameraKeys{"automatic", "position", "target", "fov_deg",
                                                      "follow"};

constexpr int kMaxImageSide = 16384;

}  // namespace

void read_render(SceneReading& ctx, const MapReader& top) {
  const MapReader r = top.child("render", kRenderKeys);
  RenderSettings& s = ctx.scene.render;
  if (r.has("camera") && r.value("camera").IsScalar()) {
    // The presets: `auto` frames the world bounds, `follow` also moves with the body.
    const std::string preset = r.value("camera").Scalar();
    if (preset == "auto" || preset == "follow") {
      s.camera.automatic = true;
      s.camera.follow = preset == "follow";
    } else {
      r.error("camera",
              "expected auto, follow or a map {position, target, fov_deg, follow}, "
              "got " +
                  scene_detail::describe_node(r.value("camera")));
    }
  } else if (r.has("camera")) {
    const MapReader c = r.child("camera", kCameraKeys);
    c.read_bool("follow", s.camera.follow);
    const bool position = c.read_vec3("position", s.camera.position);
    const bool target = c.read_vec3("target", s.camera.target);
    // An explicit camera placement means "use it", unless `automatic` says otherwise.
    if (c.has("position") || c.has("target")) s.camera.automatic = false;
    c.read_bool("automatic", s.camera.automatic);
    c.read_number("fov_deg", s.camera.fov_deg, NumberRule::open(0.0, 180.0));
    if (position && target && !s.camera.automatic &&
        !(norm(s.camera.position - s.camera.target) > 0.0)) {
      c.error("target",
              "the camera target must differ from its position " + vec_text(s.camera.position));
    }
  }
  r.read_int("width", s.width, 1, kMaxImageSide);
  r.read_int("height", s.height, 1, kMaxImageSide);
  r.read_number("fps", s.fps, NumberRule::positive());
}

}  // namespace softplan::scene_detail
