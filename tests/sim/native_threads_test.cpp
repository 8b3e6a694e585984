// The step's vectorised, threaded force kernels give the scalar kernels' results bit for bit, and
// a simulator steps to the same bits at any thread count (fixed blocks, fixed reduction order).

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "sim/native/force_kernels.hpp"
#include "sim/worker_pool.hpp"
#include "sim_test_support.hpp"

namespace softplan {
namespace {

using native::NodeColumns;
using native::PressureKernel;
using native::SpringKernel;

// Bitwise equality of two point sets (distinguishes −0 from +0 and compares NaN payloads).
bool same_bits(std::span<const Vec3> a, std::span<const Vec3> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

std::vector<Vec3> random_points(std::size_t n, double scale, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<Vec3> out(n);
  for (Vec3& p : out) p = {u(rng), u(rng), u(rng)};
  return out;
}

// A random spring set over `nodes` nodes: runs of springs sharing their first node (as a
// structural mesh has them), springs in no order, and one spring of coincident ends (no force).
std::vector<Spring> random_springs(std::size_t nodes, std::size_t count, bool uniform,
                                   std::mt19937_64& rng) {
  std::uniform_int_distribution<std::int32_t> node(0, static_cast<std::int32_t>(nodes) - 1);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  std::vector<Spring> out;
  while (out.size() < count) {
    const std::int32_t i = node(rng);
    const int run = 1 + static_cast<int>(rng() % 5);
    for (int r = 0; r < run; ++r) {
      std::int32_t j = node(rng);
      if (j == i) j = (i + 1) % static_cast<std::int32_t>(nodes);
      out.push_back(
          {i, j, 0.3 * u(rng), uniform ? 800.0 : 1000.0 * u(rng), uniform ? 0.2 : 0.3 * u(rng)});
    }
  }
  return out;
}

TEST(SpringKernel, EqualsTheScalarScatterBitwiseOnARandomMesh) {
  std::mt19937_64 rng(29);
  const std::size_t nodes = 3000;
  for (const bool uniform : {true, false}) {
    const std::vector<Spring> springs = random_springs(nodes, 9000, uniform, rng);
    std::vector<Vec3> x = random_points(nodes, 1.0, rng);
    const std::vector<Vec3> v = random_points(nodes, 3.0, rng);
    x[static_cast<std::size_t>(springs[7].j)] = x[static_cast<std::size_t>(springs[7].i)];
    const std::vector<Vec3> start = random_points(nodes, 10.0, rng);  // forces already there

    const native::SpringArrays arrays = native::SpringArrays::from(springs);
    ASSERT_EQ(arrays.uniform(), uniform);
    std::vector<Vec3> scalar = start;
    native::add_spring_forces(arrays, x, v, scalar);

    for (const int threads : {1, 2, 3}) {
      WorkerPool pool(threads);
      SpringKernel kernel(springs, nodes);
      NodeColumns xc;
      NodeColumns vc;
      xc.assign(x, &pool);
      vc.assign(v, &pool);
      std::vector<Vec3> vectorised = start;
      kernel.add_forces(xc, vc, vectorised, &pool);
      EXPECT_TRUE(same_bits(vectorised, scalar)) << threads << " threads, uniform " << uniform;
    }
    // The forces are not trivially equal: springs moved them, and they balance (Σ F unchanged up
    // to rounding).
    Vec3 moved;
    double total = 0.0;
    for (std::size_t n = 0; n < nodes; ++n) {
      moved += scalar[n] - start[n];
      total += norm(scalar[n] - start[n]);
    }
    EXPECT_GT(total, 1.0);
    EXPECT_NEAR(norm(moved), 0.0, 1e-9 * total);
  }
}

TEST(PressureKernel, EqualsTheScalarVolumeAndPressureBitwise) {
  Scene scene = test::empty_scene();
  std::mt19937_64 rng(7);
  for (const PressureDistribution rule :
       {PressureDistribution::kThirds, PressureDistribution::kValence}) {
    SoftBodyModel model = test::icosphere_model(scene, 4, 0.5);
    model.pressure_distribution = rule;
    std::vector<Vec3> x = model.rest_positions;
    std::uniform_real_distribution<double> jitter(-0.02, 0.02);
    for (Vec3& p : x) p += Vec3{jitter(rng), jitter(rng), jitter(rng)};
    const std::vector<Vec3> start = random_points(x.size(), 1.0, rng);
    const double volume = native::model_volume(model, x);
    std::vector<Vec3> scalar = start;
    native::add_pressure_forces(model, 10.0 / volume, x, scalar);
    for (const int threads : {1, 2, 3}) {
      WorkerPool pool(threads);
      PressureKernel kernel(model);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(kernel.volume(model, x, &pool)),
                std::bit_cast<std::uint64_t>(volume));
      NodeColumns xc;
      xc.assign(x, &pool);
      std::vector<Vec3> vectorised = start;
      kernel.add_forces(model, 10.0 / volume, xc, vectorised, &pool);
      EXPECT_TRUE(same_bits(vectorised, scalar)) << threads << " threads";
    }
    EXPECT_NEAR(volume, 4.0 / 3.0 * 3.14159265358979 * 0.125, 0.01);
  }
}

// The body's state after `steps` steps of 1 ms at `threads` threads.
SimState stepped(Scene scene, int threads, int steps) {
  scene.simulation.threads = threads;
  // Stable at 1 ms for a 2 562-node body of 1 kg: ω_max² ≈ 12 k / m_node (docs/simulator.md).
  scene.body.stiffness = 40.0;
  std::unique_ptr<Simulator> sim = test::make_native(scene, test::icosphere_model(scene, 4, 0.5));
  if (!sim) return {};
  for (int k = 0; k < steps; ++k) {
    EXPECT_TRUE(sim->step(1e-3).ok()) << sim->status().message;
  }
  SimState out;
  out.positions.assign(sim->positions().begin(), sim->positions().end());
  out.velocities.assign(sim->velocities().begin(), sim->velocities().end());
  out.time = sim->last_stats().kinetic_energy;  // compared bitwise too
  return out;
}

void expect_same_at_any_thread_count(const Scene& scene, const char* what) {
  const SimState one = stepped(scene, 1, 40);
  ASSERT_GT(one.positions.size(), 2 * native::kForceBlock) << "several blocks per pass";
  for (const int threads : {2, 3}) {
    const SimState many = stepped(scene, threads, 40);
    EXPECT_TRUE(same_bits(many.positions, one.positions)) << what << ", " << threads;
    EXPECT_TRUE(same_bits(many.velocities, one.velocities)) << what << ", " << threads;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(many.time), std::bit_cast<std::uint64_t>(one.time));
  }
}

TEST(NativeThreads, FreeBodyIsBitIdenticalAtOneTwoAndThreeThreads) {
  Scene scene = test::empty_scene();
  scene.body.gas_amount = 0.0;
  scene.body.velocity = {0.3, -0.1, 0.2};
  scene.simulation.drag = 0.1;
  expect_same_at_any_thread_count(scene, "free");
  scene.simulation.integrator = Integrator::kRk4;
  expect_same_at_any_thread_count(scene, "free rk4");
}

TEST(NativeThreads, PressureBodyIsBitIdenticalAtOneTwoAndThreeThreads) {
  Scene scene = test::empty_scene();
  scene.body.gas_amount = 40.0;  // inflates from rest: every pressure force is at work
  expect_same_at_any_thread_count(scene, "pressure");
}

TEST(NativeThreads, RestingBodyIsBitIdenticalAtOneTwoAndThreeThreads) {
  Scene scene = test::empty_scene();
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.world.bounds = {{-5, -5, -5}, {5, 5, 5}};
  Obstacle floor;
  floor.kind = ObstacleKind::kBox;
  floor.name = "floor";
  floor.center = {0.0, -0.5 - 0.5 - 0.002, 0.0};  // top face just under the ball
  floor.half_extents = {3.0, 0.5, 3.0};
  scene.obstacles.push_back(floor);
  expect_same_at_any_thread_count(scene, "resting");
}

}  // namespace
}  // namespace softplan
