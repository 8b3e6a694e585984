// The native vertex contacts over fixed node blocks (ContactResolver::resolve with the step's
// worker pool): a body dropped onto a box floor and onto a mesh floor, landing and coming to
// rest, ends in bitwise the same state at 1, 2 and 3 threads, with contacts made on every step of
// the rest.

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "sim_test_support.hpp"

namespace softplan::test {
namespace {

constexpr double kRadius = 0.3;
// Stable for semi-implicit Euler at 2 562 nodes, 1 kg and k = 1000 N/m (ω_max·dt ≈ 1.1 < 2).
constexpr double kDt = 2e-4;
constexpr int kSteps = 600;  // a 3 mm drop lands in ~25 ms: the second half rests in contact

Obstacle box_floor() {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.name = "box_floor";
  o.center = {0.0, -0.5, 0.0};
  o.half_extents = {2.0, 0.5, 2.0};
  return o;
}

// A square mesh floor at y = 0, cells × cells quads, wound upward (CCW seen from +y).
Obstacle mesh_floor(double half_size, int cells) {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.name = "mesh_floor";
  const double step = 2.0 * half_size / cells;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      o.mesh.vertices.push_back({-half_size + i * step, 0.0, -half_size + j * step});
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::int32_t>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      o.mesh.faces.push_back({at(i, j), at(i, j + 1), at(i + 1, j)});
      o.mesh.faces.push_back({at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)});
    }
  }
  return o;
}

struct Outcome {
  std::vector<Vec3> positions;
  std::vector<Vec3> velocities;
  std::int32_t contacts = 0;      // the last step's vertex contacts
  std::int32_t min_contacts = 0;  // fewest over the last half of the run
  double max_penetration = 0.0;
};

// A 2 562-node ball (three blocks of the vertex pass) dropped 3 mm onto `floor`, stepped at
// `threads` threads.
Outcome drop(const Obstacle& floor, int threads) {
  Scene scene = empty_scene();
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.world.bounds = {{-3, -3, -3}, {3, 3, 3}};
  scene.obstacles.push_back(floor);
  scene.simulation.dt = kDt;
  scene.simulation.threads = threads;
  scene.body.stiffness = 1000.0;
  scene.body.friction = 0.5;
  std::unique_ptr<Simulator> sim =
      make_native(scene, icosphere_model(scene, 4, kRadius, {0.013, kRadius + 0.003, -0.007}));
  Outcome out;
  if (sim == nullptr) return out;
  out.min_contacts = static_cast<std::int32_t>(sim->positions().size());
  for (int s = 0; s < kSteps; ++s) {
    EXPECT_TRUE(sim->step(kDt).ok()) << "step " << s;
    if (s >= kSteps / 2) {
      out.min_contacts = std::min(out.min_contacts, sim->last_stats().contact_count);
    }
  }
  out.positions.assign(sim->positions().begin(), sim->positions().end());
  out.velocities.assign(sim->velocities().begin(), sim->velocities().end());
  out.contacts = sim->last_stats().contact_count;
  out.max_penetration = sim->last_stats().max_penetration;
  return out;
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

void expect_thread_invariant(const Obstacle& floor) {
  const Outcome one = drop(floor, 1);
  ASSERT_EQ(one.positions.size(), 2562U);
  // It rests: in contact on every step of the second half, and held above the floor's surface
  // (y = 0) to within the margin (5 mm) everywhere.
  EXPECT_GT(one.min_contacts, 10);
  double lowest = one.positions[0].y;
  for (const Vec3& x : one.positions) lowest = std::min(lowest, x.y);
  EXPECT_GT(lowest, -0.005);
  EXPECT_LT(lowest, 0.01);
  for (const int threads : {2, 3}) {
    const Outcome other = drop(floor, threads);
    EXPECT_TRUE(bitwise_equal(one.positions, other.positions)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(one.velocities, other.velocities)) << threads << " threads";
    EXPECT_EQ(one.contacts, other.contacts) << threads << " threads";
    EXPECT_EQ(std::memcmp(&one.max_penetration, &other.max_penetration, sizeof(double)), 0)
        << threads << " threads";
  }
}

TEST(NativeContactThreads, RestingOnBoxFloorIsBitwiseEqualAtOneTwoThreeThreads) {
  expect_thread_invariant(box_floor());
}

TEST(NativeContactThreads, RestingOnMeshFloorIsBitwiseEqualAtOneTwoThreeThreads) {
  expect_thread_invariant(mesh_floor(1.0, 40));
}

}  // namespace
}  // namespace softplan::test
