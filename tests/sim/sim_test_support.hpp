#pragma once
// Shared set-up for the native simulator tests: scenes built in code, small icospheres.

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <random>
#include <span>

#include "geometry/generators.hpp"
#include "sim/material_monitor.hpp"
#include "sim/native/native_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::test {

// A scene with no obstacles and no gravity; tests switch on what they need.
inline Scene empty_scene() {
  Scene scene;
  scene.source_path = "<test>";
  scene.world.gravity = {0.0, 0.0, 0.0};
  scene.body.mass = 1.0;
  scene.body.stiffness = 1000.0;
  scene.body.damping = 0.05;
  scene.body.gas_amount = 10.0;
  scene.simulation.drag = 0.0;
  return scene;
}

// Icosphere of `level` and `radius` centred at `centre`, with scene.body's material.
inline SoftBodyModel icosphere_model(const Scene& scene, int level, double radius,
                                     const Vec3& centre = {}) {
  TriMesh mesh = make_icosphere(level, radius);
  translate_mesh(mesh, centre);
  return build_soft_body_model(mesh, scene.body);
}

inline std::unique_ptr<Simulator> make_native(const Scene& scene, SoftBodyModel model) {
  Result<std::unique_ptr<Simulator>> made = make_native_simulator(scene, std::move(model));
  EXPECT_TRUE(made.ok());
  return made.ok() ? std::move(made).value() : nullptr;
}

inline Vec3 linear_momentum(const Simulator& sim) {
  Vec3 p;
  const std::span<const Vec3> v = sim.velocities();
  for (std::size_t i = 0; i < v.size(); ++i) p += v[i] * sim.model().masses[i];
  return p;
}

inline Vec3 angular_momentum(const Simulator& sim) {
  Vec3 l;
  const std::span<const Vec3> x = sim.positions();
  const std::span<const Vec3> v = sim.velocities();
  for (std::size_t i = 0; i < v.size(); ++i) l += cross(x[i], v[i] * sim.model().masses[i]);
  return l;
}

// Σ m|v| and Σ m|x||v|: the scales against which momentum errors are relative.
inline double momentum_scale(const Simulator& sim) {
  double s = 0.0;
  for (std::size_t i = 0; i < sim.velocities().size(); ++i) {
    s += sim.model().masses[i] * norm(sim.velocities()[i]);
  }
  return s;
}
inline double angular_momentum_scale(const Simulator& sim) {
  double s = 0.0;
  for (std::size_t i = 0; i < sim.velocities().size(); ++i) {
    s += sim.model().masses[i] * norm(sim.positions()[i]) * norm(sim.velocities()[i]);
  }
  return s;
}

// Deterministic uniform numbers in [-1, 1] (std::uniform_real_distribution is not specified
// bit-for-bit across standard libraries).
class UnitNoise {
 public:
  explicit UnitNoise(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    return static_cast<double>(engine_() >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }

 private:
  std::mt19937_64 engine_;
};

// Σ_s k (L − L0) L over structural and bending springs: equals 3·nRT at a static equilibrium of
// the exact-volume, thirds-rule pressure body (the virial identity, docs/simulator.md).
inline double spring_virial(const SoftBodyModel& model, std::span<const Vec3> x) {
  double sum = 0.0;
  for (const auto* springs : {&model.springs, &model.bending_springs}) {
    for (const Spring& s : *springs) {
      const double length = norm(x[s.i] - x[s.j]);
      sum += s.stiffness * (length - s.rest_length) * length;
    }
  }
  return sum;
}

}  // namespace softplan::test
