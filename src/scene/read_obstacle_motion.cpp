// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): an obstacle's `motion` (linear,
// oscillate or keyframes; obstacle_motion.hpp).
#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <string_view>

#include "scene/scene_reading.hpp"

namespace softplan::scene_detail {
namespace {

// `motion:` (obstacle_motion.hpp), by type.
constexpr std::array<std::string_view, 9> kAllMotionKeys{"type",      "velocity",  "start_time",
                                                         "end_time",  "amplitude", "period",
                                                         "phase_deg", "times",     "offsets"};

constexpr std::array<std::string_view, 4> kLinearMotionKeys{"type", "velocity", "start_time",
                                                            "end_time"};

constexpr std::array<std::string_view, 4> kOscillateMotionKeys{"type", "amplitude", "period",
                                                               "phase_deg"};

constexpr std::array<std::string_view, 3> kKeyframeMotionKeys{"type", "times", "offsets"};

constexpr std::array<std::string_view, 3> kMotionTypes{"linear", "oscillate", "keyframes"};

// keyframes: `times` (s, strictly increasing, at least two) and as many `offsets` (m).
bool read_keyframes(SceneReading& ctx, const MapReader& m, ObstacleMotion& out) {
  if (!m.require("times") || !m.require("offsets")) return false;
  const YAML::Node times = m.value("times");
  const YAML::Node offsets = m.value("offsets");
  if (!times.IsSequence() || times.size() < 2) {
    m.error("times",
            "expected a list of at least 2 times (s), got " + scene_detail::describe_node(times));
    return false;
  }
  bool ok = true;
  for (std::size_t i = 0; i < times.size(); ++i) {
    double t = 0.0;
    const std::string key = m.key_path("times") + "[" + std::to_string(i) + "]";
    if (!scene_detail::parse_double(times[i], t) || !std::isfinite(t)) {
      ctx.sink.error(ctx.sink.at(times[i]), key,
                     "expected a finite number, got " + scene_detail::describe_node(times[i]));
      ok = false;
    } else if (!out.times.empty() && !(t > out.times.back())) {
      ctx.sink.error(ctx.sink.at(times[i]), key,
                     "times must increase: " + scene_detail::format_number(t) + " s after " +
                         scene_detail::format_number(out.times.back()) + " s");
      ok = false;
    }
    out.times.push_back(t);
  }
  if (!offsets.IsSequence() || offsets.size() != times.size()) {
    m.error("offsets", "expected a list of " + std::to_string(times.size()) +
                           " offsets [x, y, z] (one per time), got " +
                           scene_detail::describe_node(offsets));
    return false;
  }
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    Vec3 d;
    ok = scene_detail::read_vec3_node(ctx.sink, offsets[i],
                                      m.key_path("offsets") + "[" + std::to_string(i) + "]", d) &&
         ok;
    out.offsets.push_back(d);
  }
  return ok;
}

}  // namespace

// obstacles[i].motion: {type: linear | oscillate | keyframes, ...} (obstacle_motion.hpp).
void read_motion(SceneReading& ctx, const MapReader& o, ObstacleMotion& motion) {
  const YAML::Node node = o.value("motion");
  // The type picks the keys; without a valid one a reader of every motion key reports why
  // (once: the typed reader below is built only when the type is known).
  std::size_t type = kMotionTypes.size();
  if (node.IsMap() && node["type"] && node["type"].IsScalar()) {
    const auto it = std::find(kMotionTypes.begin(), kMotionTypes.end(), node["type"].Scalar());
    type = static_cast<std::size_t>(it - kMotionTypes.begin());
  }
  if (type == kMotionTypes.size()) {
    const MapReader any = o.child("motion", kAllMotionKeys);
    std::size_t ignored = 0;
    if (any.is_map() && any.require("type")) any.read_choice("type", kMotionTypes, ignored);
    return;
  }
  const std::span<const std::string_view> allowed =
      type == 0   ? std::span<const std::string_view>(kLinearMotionKeys)
      : type == 1 ? std::span<const std::string_view>(kOscillateMotionKeys)
                  : std::span<const std::string_view>(kKeyframeMotionKeys);
  const std::string type_name(kMotionTypes[type]);
  const MapReader m(ctx.sink, node, o.key_path("motion"), allowed, kAllMotionKeys,
                    "does not apply to motion type " + type_name +
                        " (its keys: " + scene_detail::join_names(allowed) + ")");
  ObstacleMotion out;
  bool ok = true;
  if (type == 0) {
    out.kind = MotionKind::kLinear;
    ok = m.require("velocity") && m.read_vec3("velocity", out.velocity);
    m.read_number("start_time", out.start_time, NumberRule::non_negative());
    if (m.read_number("end_time", out.end_time, NumberRule::non_negative()) &&
        out.end_time <= out.start_time) {
      m.error("end_time", "end_time (" + scene_detail::format_number(out.end_time) +
                              " s) must be after start_time (" +
                              scene_detail::format_number(out.start_time) + " s)");
      ok = false;
    }
  } else if (type == 1) {
    out.kind = MotionKind::kOscillate;
    ok = m.require("amplitude") && m.read_vec3("amplitude", out.amplitude);
    ok = m.require("period") && m.read_number("period", out.period, NumberRule::positive()) && ok;
    m.read_number("phase_deg", out.phase_deg, NumberRule::any());
  } else {
    out.kind = MotionKind::kKeyframes;
    ok = read_keyframes(ctx, m, out);
  }
  if (ok) motion = std::move(out);
}

}  // namespace softplan::scene_detail
