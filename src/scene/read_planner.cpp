// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): the `planner` section and its
// `kinodynamic` map.
#include <string>
#include <string_view>

#include "scene/scene_enums.hpp"
#include "scene/scene_reading.hpp"

namespace softplan::scene_detail {
namespace {

constexpr std::array<std::string_view, 10> kKinodynamicKeys{
    "max_force", "squeeze_force",    "max_torque", "step_duration",   "min_steps",
    "max_steps", "max_propagations", "goal_bias",  "control_samples", "max_speed"};

constexpr std::array<std::string_view, 23> kPlannerKeys{"type",
                                                        "kinodynamic",
                                                        "moving_obstacles",
                                                        "wait_time",
                                                        "sampler",
                                                        "sampler_std_dev",
                                                        "clearance",
                                                        "initial_milestones",
                                                        "max_milestones",
                                                        "max_seconds",
                                                        "k_nearest",
                                                        "motion_resolution",
                                                        "shortcut",
                                                        "max_replans",
                                                        "edge_attempts",
                                                        "passage_attempts",
                                                        "rrt_range",
                                                        "rrt_max_iterations",
                                                        "seed",
                                                        "growth_step",
                                                        "soft_cost",
                                                        "soft_obstacles",
                                                        "tree_seed"};

constexpr int kMaxCount = 100'000'000;

void read_kinodynamic(const MapReader& k, KinodynamicSettings& s) {
  k.read_number("max_force", s.max_force, NumberRule::non_negative());
  k.read_number("squeeze_force", s.squeeze_force, NumberRule::non_negative());
  k.read_number("max_torque", s.max_torque, NumberRule::non_negative());
  k.read_number("step_duration", s.step_duration, NumberRule::positive());
  k.read_int("min_steps", s.min_steps, 1, 100'000);
  const bool max_given = k.read_int("max_steps", s.max_steps, 1, 100'000);
  if (s.max_steps < s.min_steps)
    k.error(max_given ? "max_steps" : "min_steps", "max_steps (" + std::to_string(s.max_steps) +
                                                       ") must be >= min_steps (" +
                                                       std::to_string(s.min_steps) + ")");
  k.read_int("max_propagations", s.max_propagations, 1, 100'000'000);
  k.read_number("goal_bias", s.goal_bias, NumberRule::closed(0.0, 1.0));
  k.read_int("control_samples", s.control_samples, 1, 1000);
  k.read_number("max_speed", s.max_speed, NumberRule::positive());
}

// planner.shortcut: true, false or auto (unset: decided by the planner kind, roadmap_config).
void read_shortcut(const MapReader& p, PlannerSettings& s) {
  const YAML::Node value = p.value("shortcut");
  if (value && value.IsScalar() && value.Scalar() == "auto") {
    s.shortcut.reset();
    return;
  }
  bool on = false;
  if (p.read_bool("shortcut", on)) s.shortcut = on;
}

}  // namespace

void read_planner(SceneReading& ctx, const MapReader& top) {
  const MapReader p = top.child("planner", kPlannerKeys);
  PlannerSettings& s = ctx.scene.planner;
  p.read_enum("type", s.kind, ctx.planner_names);
  p.read_enum("sampler", s.sampler, kSamplerKinds);
  p.read_number("sampler_std_dev", s.sampler_std_dev, NumberRule::non_negative());
  p.read_number("clearance", s.clearance, NumberRule::non_negative());
  p.read_int("initial_milestones", s.initial_milestones, 2, kMaxCount);
  const bool max_given = p.read_int("max_milestones", s.max_milestones, 2, kMaxCount);
  if (s.max_milestones < s.initial_milestones) {
    p.error(max_given ? "max_milestones" : "initial_milestones",
            "max_milestones (" + std::to_string(s.max_milestones) +
                ") must be >= initial_milestones (" + std::to_string(s.initial_milestones) + ")");
  }
  p.read_int("growth_step", s.growth_step, 1, kMaxCount);
  p.read_number("max_seconds", s.max_seconds, NumberRule::non_negative());
  if (p.read_int("k_nearest", s.k_nearest, 1, 1000) && s.kind == PlannerKind::kPrmStar)
    p.sink().notice(p.location_of("k_nearest"), p.key_path("k_nearest"),
                    "planner.k_nearest has no effect with prm_star (it connects to "
                    "k = e(1 + 1/3) log n neighbours)");
  p.read_number("motion_resolution", s.motion_resolution, NumberRule::positive());
  read_shortcut(p, s);
  p.read_bool("tree_seed", s.tree_seed);
  p.read_int("max_replans", s.max_replans, 0, 1'000'000);
  p.read_int("edge_attempts", s.edge_attempts, 1, 1000);
  p.read_int("passage_attempts", s.passage_attempts, 1, 1000);
  p.read_number("rrt_range", s.rrt_range, NumberRule::non_negative());
  p.read_int("rrt_max_iterations", s.rrt_max_iterations, 1, 100'000'000);
  read_kinodynamic(p.child("kinodynamic", kKinodynamicKeys), s.kinodynamic);
  p.read_enum("moving_obstacles", s.moving_obstacles, kMovingObstaclePolicies);
  p.read_number("wait_time", s.wait_time, NumberRule::positive());
  p.read_unsigned("seed", s.seed);
  p.read_enum("soft_obstacles", s.soft_obstacles, kSoftObstaclePolicies);
  if (p.read_number("soft_cost", s.soft_cost, NumberRule::non_negative()) &&
      s.soft_obstacles == SoftObstaclePolicy::kAvoid)
    p.sink().notice(p.location_of("soft_cost"), p.key_path("soft_cost"),
                    "planner.soft_cost has no effect with planner.soft_obstacles: avoid (soft "
                    "obstacles are then planned around as if rigid)");
}

}  // namespace softplan::scene_detail
