// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `simulation` and `bullet`
// sections.
#include <cstdlib>
#include <string>
#include <string_view>

#include "scene/scene_enums.hpp"
#include "scene/scene_reading.hpp"

namespace softplan::scene_detail {
namespace {

constexpr std::array<std::string_view, 22> kSimulationKeys{"backend",
                                                           "dt",
                                                           "dt_safety",
                                                           "newton_iterations",
                                                           "newton_tolerance",
                                                           "linear_solver",
                                                           "recovery_halvings",
                                                           "integrator",
                                                           "max_time",
                                                           "max_wall_seconds",
                                                           "drag",
                                                           "contact_mode",
                                                           "contact_margin",
                                                           "repulsion_stiffness",
                                                           "edge_contacts",
                                                           "continuous_contacts",
                                                           "max_speed",
                                                           "max_volume_ratio",
                                                           "cg_iterations",
                                                           "cg_tolerance",
                                                           "seed",
                                                           "threads"};

constexpr std::array<std::string_view, 1> kBulletKeys{"pressure"};

// Whether YAML scalar text reads as a number (what read_number would try to parse).
bool is_number_text(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  (void)std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() || text == ".inf" || text == "-.inf" || text == ".nan";
}

}  // namespace

void read_simulation(SceneReading& ctx, const MapReader& top) {
  const MapReader m = top.child("simulation", kSimulationKeys);
  SimulationSettings& s = ctx.scene.simulation;
  // Any name is read here; check_backend_name judges it against the backend registry (sim
  // layer) before anything runs, at this location.
  if (m.read_string("backend", s.backend)) s.backend_location = m.location_of("backend");
  // `dt: auto` (the stable step estimated from the model once it is built) or seconds.
  const bool dt_auto = m.has("dt") && m.value("dt").IsScalar() && m.value("dt").Scalar() == "auto";
  if (dt_auto) {
    s.dt_auto = true;
    s.dt_location = m.location_of("dt");
  }
  bool dt_given = false;
  if (!dt_auto && m.has("dt") && m.value("dt").IsScalar() &&
      !is_number_text(m.value("dt").Scalar())) {
    m.error("dt",
            "expected a number of seconds > 0 or `auto`, got `" + m.value("dt").Scalar() + "`");
  } else if (!dt_auto) {
    dt_given = m.read_number("dt", s.dt, NumberRule::positive());
  }
  m.read_number("dt_safety", s.dt_safety, NumberRule::open_closed(0.0, 1.0));
  m.read_enum("integrator", s.integrator, kIntegrators);
  const bool max_time_given = m.read_number("max_time", s.max_time, NumberRule::positive());
  // With dt: auto, dt is not known yet: resolve_auto_dt makes these checks once it is.
  if (s.dt_auto) {
  } else if ((dt_given || max_time_given) && s.dt > s.max_time) {
    m.error(dt_given ? "dt" : "max_time", "dt (" + format_number(s.dt) +
                                              " s) must not exceed max_time (" +
                                              format_number(s.max_time) + " s)");
  } else if (dt_given || max_time_given) {
    // At least one step (dt <= max_time, above) and at most kMaxSimulationSteps.
    const double steps = s.max_time / s.dt;
    if (!(steps <= kMaxSimulationSteps)) {
      m.error(dt_given ? "dt" : "max_time",
              "max_time / dt = " + format_number(s.max_time) + " s / " + format_number(s.dt) +
                  " s gives " + format_number(steps) +
                  " steps, more than the limit of 1e12 (raise dt or lower max_time)");
    }
  }
  m.read_number("max_wall_seconds", s.max_wall_seconds, NumberRule::non_negative());
  m.read_number("drag", s.drag, NumberRule::non_negative());
  m.read_enum("contact_mode", s.contact_mode, kContactModes);
  m.read_number("contact_margin", s.contact_margin, NumberRule::non_negative());
  m.read_number("repulsion_stiffness", s.repulsion_stiffness, NumberRule::non_negative());
  m.read_bool("edge_contacts", s.edge_contacts);
  m.read_bool("continuous_contacts", s.continuous_contacts);
  // Swept contacts stop a node at the surface it crosses; a repulsion force has no such step,
  // so the key would be ignored there: its default follows the mode and `true` is refused.
  if (s.contact_mode == ContactMode::kRepulsion) {
    if (m.has("continuous_contacts") && s.continuous_contacts)
      m.error("continuous_contacts",
              "swept contacts apply to contact_mode: contact only; with contact_mode: "
              "repulsion set it to false or leave it out");
    s.continuous_contacts = false;
  }
  m.read_number("max_speed", s.max_speed, NumberRule::positive());
  m.read_number("max_volume_ratio", s.max_volume_ratio, NumberRule::greater_than(1.0));
  m.read_int("newton_iterations", s.newton_iterations, 1, 1000);
  m.read_number("newton_tolerance", s.newton_tolerance, NumberRule::positive());
  m.read_enum("linear_solver", s.linear_solver, kLinearSolvers);
  m.read_int("recovery_halvings", s.recovery_halvings, 0, 10);
  m.read_int("cg_iterations", s.cg_iterations, 1, 1'000'000);
  m.read_number("cg_tolerance", s.cg_tolerance, NumberRule::open(0.0, 1.0));
  m.read_unsigned("seed", s.seed);
  // `threads: auto` (0) or a count.
  if (m.has("threads") && m.value("threads").IsScalar() && m.value("threads").Scalar() == "auto") {
    s.threads = 0;
  } else if (m.has("threads") && m.value("threads").IsScalar() &&
             !is_number_text(m.value("threads").Scalar())) {
    m.error("threads", "expected `auto` or a whole number of threads in [1, " +
                           std::to_string(kMaxSimulationThreads) + "], got `" +
                           m.value("threads").Scalar() + "`");
  } else {
    m.read_int("threads", s.threads, 1, kMaxSimulationThreads);
  }
}

void read_bullet(SceneReading& ctx, const MapReader& top) {
  top.child("bullet", kBulletKeys)
      .read_enum("pressure", ctx.scene.bullet.pressure, kBulletPressures);
}

}  // namespace softplan::scene_detail
