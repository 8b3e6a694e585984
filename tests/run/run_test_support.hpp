#pragma once
// Scenes and contexts for the run-layer tests.

#include <gtest/gtest.h>

#include <string>

#include "geometry/generators.hpp"
#include "softplan/base/result.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::run::test {

// A shipped scene with a level-2 body (162 nodes) so that a run takes a few seconds.
inline Scene load_small(const std::string& name) {
  Result<Scene> loaded = load_scene(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + name);
  EXPECT_TRUE(loaded.ok());
  Scene scene = std::move(loaded).value();
  scene.body.subdivision_level = 2;
  scene.body.mesh = make_icosphere(2, scene.body.radius);
  return scene;
}

// A ball dropped 0.2 m onto a floor.
inline Scene drop_scene(double dt, double max_time) {
  Scene scene;
  scene.source_path = "<test drop>";
  scene.name = "test_drop";
  scene.body.mesh = make_icosphere(2, 0.5);
  scene.body.position = {0.0, 0.7, 0.0};
  scene.body.stiffness = 200.0;
  scene.body.gas_amount = 10.0;
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.name = "floor";
  scene.obstacles = {floor};
  scene.simulation.dt = dt;
  scene.simulation.max_time = max_time;
  return scene;
}

// A 162-node ball of radius 0.17 m thrown at `speed` (m/s, along +x) at a 2 cm slab 0.5 m ahead
// (the tunnelling probe), no gravity, dt 1/600 s, for 0.05 s.
inline Scene slab_throw_scene(double speed, bool continuous_contacts) {
  Scene scene;
  scene.source_path = "<test slab throw>";
  scene.name = "test_slab_throw";
  scene.world.bounds = {{-2, -2, -2}, {2, 2, 2}};
  scene.world.gravity = {0.0, 0.0, 0.0};
  scene.body.mesh = make_icosphere(2, 0.17);
  scene.body.position = {-0.5, 0.0, 0.0};
  scene.body.velocity = {speed, 0.0, 0.0};
  scene.body.stiffness = 100.0;
  scene.body.gas_amount = 10.0;
  Obstacle slab;
  slab.kind = ObstacleKind::kBox;
  slab.name = "slab";
  slab.half_extents = {0.01, 0.5, 0.5};
  scene.obstacles = {slab};
  scene.simulation.dt = 1.0 / 600.0;
  scene.simulation.max_time = 0.05;
  scene.simulation.max_speed = 1000.0;
  scene.simulation.continuous_contacts = continuous_contacts;
  return scene;
}

inline RunContext make_context(const Scene& scene, const RunOverrides& overrides = {}) {
  Result<RunContext> context = RunContext::create(scene, overrides);
  if (!context.ok()) {
    for (const Diagnostic& d : context.diagnostics()) ADD_FAILURE() << d.to_string();
    std::abort();
  }
  return std::move(context).value();
}

}  // namespace softplan::run::test
