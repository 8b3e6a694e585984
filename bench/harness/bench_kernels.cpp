#include "harness/bench_kernels.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/native/force_kernels.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::bench {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDt = 1.0 / 600.0;
constexpr double kTargetRate = 50e6;    // vertex-steps/s, 10 242 nodes, 1 thread (SIMD)
constexpr double kTargetSpeedup = 1.7;  // 2 threads over 1, 10 242 nodes (threads)
constexpr std::size_t kTargetNodes = 10242;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The step section's free ball: radius 0.5 m, 1 kg, k = 0.1 m_node / dt² (stable at dt), gas 10.
Scene free_ball(int level, int threads) {
  Scene s;
  s.name = "bench_kernels";
  s.world.bounds = {{-5, -5, -5}, {5, 5, 5}};
  s.world.gravity = {0, 0, 0};
  s.body.mesh = make_icosphere(level, 0.5);
  s.body.mass = 1.0;
  const double node_mass = 1.0 / static_cast<double>(s.body.mesh.vertices.size());
  s.body.stiffness = 0.1 * node_mass / (kDt * kDt);
  s.body.damping = 0.0;
  s.body.gas_amount = 10.0;
  s.simulation.dt = kDt;
  s.simulation.integrator = Integrator::kSemiImplicitEuler;
  s.simulation.threads = threads;
  return s;
}

double median3(std::array<double, 3> v) {
  std::sort(v.begin(), v.end());
  return v[1];
}

// Vertex-steps/s of free flight, the median of three timings of `budget` s each (0: failed).
double free_rate(int level, int threads, double budget, std::size_t& nodes) {
  Result<std::unique_ptr<Simulator>> made =
      make_scene_simulator("native", free_ball(level, threads));
  if (!made) return 0.0;
  std::unique_ptr<Simulator> sim = std::move(made).value();
  nodes = sim->model().node_count();
  std::array<double, 3> rates{};
  for (double& rate : rates) {
    int steps = 0;
    const Clock::time_point start = Clock::now();
    double elapsed = 0.0;
    while (steps < 5 || elapsed < budget) {
      if (!sim->step(kDt).ok()) return 0.0;
      ++steps;
      elapsed = seconds_since(start);
    }
    rate = static_cast<double>(nodes) * steps / elapsed;
  }
  return median3(rates);
}

// Springs/s of one spring stage, scalar scatter or structure-of-arrays kernel (1 thread).
template <typename Stage>
double spring_rate(std::size_t springs, double budget, const Stage& stage) {
  std::array<double, 3> rates{};
  for (double& rate : rates) {
    int calls = 0;
    const Clock::time_point start = Clock::now();
    double elapsed = 0.0;
    while (calls < 5 || elapsed < budget) {
      stage();
      ++calls;
      elapsed = seconds_since(start);
    }
    rate = static_cast<double>(springs) * calls / elapsed;
  }
  return median3(rates);
}

void spring_stage_rows(int level, double budget, const std::function<void(BenchRow)>& add) {
  Scene scene = free_ball(level, 1);
  const SoftBodyModel model = build_soft_body_model(scene.body.mesh, scene.body);
  const std::size_t n = model.node_count();
  std::vector<Vec3> x = model.rest_positions;
  for (Vec3& p : x) p *= 1.01;  // stretched: every spring pulls
  const std::vector<Vec3> v(n, Vec3{0.1, 0.0, 0.0});
  std::vector<Vec3> f(n);
  const native::SpringArrays arrays = native::SpringArrays::from(model.springs);
  native::SpringKernel kernel(model.springs, n);
  native::NodeColumns xc;
  native::NodeColumns vc;
  const double springs = static_cast<double>(arrays.size());
  const double scalar =
      spring_rate(arrays.size(), budget, [&] { native::add_spring_forces(arrays, x, v, f); });
  const double soa = spring_rate(arrays.size(), budget, [&] {
    xc.assign(x, nullptr);
    vc.assign(v, nullptr);
    kernel.add_forces(xc, vc, f, nullptr);
  });
  const auto nodes = static_cast<double>(n);
  add({"kernels", "native", "springs scalar 1 thread", nodes, scalar, "springs/s",
       std::to_string(static_cast<long>(springs)) + " springs"});
  add({"kernels", "native", "springs SoA 1 thread", nodes, soa, "springs/s",
       "columns of x, v included"});
  add({"kernels", "native", "springs SoA / scalar", nodes, scalar > 0 ? soa / scalar : 0.0, "x",
       "same springs, same run"});
}

}  // namespace

void bench_kernels(bool quick, double budget, const std::function<void(BenchRow)>& add) {
  const std::vector<int> levels = quick ? std::vector<int>{4, 5} : std::vector<int>{3, 5};
  for (const int level : levels) {
    std::size_t nodes = 0;
    const double one = free_rate(level, 1, budget, nodes);
    const double two = free_rate(level, 2, budget, nodes);
    const auto x = static_cast<double>(nodes);
    const bool target_size = nodes == kTargetNodes;
    BenchRow single{"kernels",
                    "native",
                    "free 1 thread",
                    x,
                    one,
                    "vertex-steps/s",
                    one > 0 ? "" : "went unstable"};
    add(target_size ? with_target(single, "≥ 50 M (SIMD)", one >= kTargetRate) : single);
    add({"kernels", "native", "free 2 threads", x, two, "vertex-steps/s",
         two > 0 ? "" : "went unstable"});
    const double speedup = one > 0 ? two / one : 0.0;
    BenchRow ratio{"kernels", "native", "free speed-up 2/1 threads", x, speedup, "x", "same run"};
    add(target_size ? with_target(ratio, "≥ 1.7× (threads)", speedup >= kTargetSpeedup) : ratio);
  }
  spring_stage_rows(5, budget, add);
}

}  // namespace softplan::bench
