// Determinism of the shipped scenes: for each one, two runs in one process are bitwise equal on
// both backends (native and bullet, made through make_simulator), the native state after a fixed
// run matches its golden hash in tests/regression/golden_hashes.txt at simulation.threads 1 and 2
// (the same hash: a step's result does not depend on its thread count), and two separate
// `softplan run` processes write byte-identical trajectories.
//
// The fixed run: a drop scene (no task) is stepped to its simulation.max_time; a planning scene
// is stepped kPlanningSteps times with no follower, a constant 4 N in total (spread evenly over
// the nodes) pushing the body from task.start toward task.goal, so that the run meets the
// obstacles of most scenes.
//
// Regenerating the golden hashes after an intended change of the numerics:
//   SOFTPLAN_UPDATE_GOLDEN=1 build/bin/reliability_determinism_tests --gtest_filter='*Golden.*'
// rewrites tests/regression/golden_hashes.txt in the source tree; commit it with the reason.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "reliability/cli_runner.hpp"
#include "sim/native/stable_step.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/simulator.hpp"
#include "support/state_hash.hpp"

namespace softplan::reliability {
namespace {

constexpr int kPlanningSteps = 1000;
constexpr int kBulletSteps = 600;  // Bullet twice per scene; enough to land a drop scene
constexpr double kPushNewtons = 4.0;

const char* const kShippedScenes[] = {"drop_low_pressure",
                                      "drop_high_pressure",
                                      "narrow_gap",
                                      "detour",
                                      "jumble",
                                      "no_path",
                                      "plate_hole",
                                      "bug_trap",
                                      "office_maze",
                                      "clutter_floor",
                                      "plate_hole_fits",
                                      "plate_hole_squeeze",
                                      "plate_hole_too_big",
                                      "plate_hole_sealed",
                                      "ledge",
                                      "slow_gap",
                                      "sliding_door",
                                      "curtain_door",
                                      "soft_gap",
                                      "fragile_shortcut",
                                      "two_balls",
                                      "jelly_slot",
                                      "stiff_block",
                                      "gmsh_jelly",
                                      "long_tunnel_trap"};

std::string scene_file(const std::string& name) { return source_path("scenes/" + name + ".yaml"); }
std::string golden_file() { return source_path("tests/regression/golden_hashes.txt"); }

using test_support::state_hash;

struct FixedRun {
  std::vector<Vec3> positions;
  std::vector<Vec3> velocities;
  std::int64_t steps = 0;
  std::uint64_t hash = 0;
  std::string status;  // "ok" or the instability message
};

// The fixed run of `name` on `backend`; `max_steps` caps it (0: the scene's own length); `threads`
// replaces simulation.threads when positive (0: the scene's own).
FixedRun fixed_run(const std::string& name, const std::string& backend, int max_steps,
                   int threads = 0) {
  FixedRun run;
  Result<Scene> loaded = load_scene(scene_file(name));
  EXPECT_TRUE(loaded.ok()) << name;
  if (!loaded.ok()) return run;
  Result<Scene> scene = resolve_scene_dt(loaded.value());  // dt: auto, as a run resolves it
  EXPECT_TRUE(scene.ok()) << name;
  if (!scene.ok()) return run;
  if (threads > 0) scene.value().simulation.threads = threads;
  Result<SoftBodyModel> model = build_soft_body_model(scene.value());
  EXPECT_TRUE(model.ok()) << name;
  if (!model.ok()) return run;
  Result<std::unique_ptr<Simulator>> made =
      make_simulator(backend, scene.value(), std::move(model).value());
  EXPECT_TRUE(made.ok()) << name << " " << backend;
  if (!made.ok()) return run;
  Simulator& sim = *made.value();
  const double dt = scene->simulation.dt;
  int steps = scene->task ? kPlanningSteps
                          : static_cast<int>(std::llround(scene->simulation.max_time / dt));
  if (max_steps > 0 && steps > max_steps) steps = max_steps;
  std::vector<Vec3> push(sim.model().node_count());
  if (scene->task) {
    const Vec3 toward = scene->task->goal - scene->task->start;
    for (Vec3& f : push)
      f = toward * (kPushNewtons / norm(toward) / static_cast<double>(push.size()));
  }
  for (int n = 0; n < steps; ++n) {
    if (scene->task) sim.set_external_forces(push);
    if (!sim.step(dt).ok()) break;
  }
  run.positions.assign(sim.positions().begin(), sim.positions().end());
  run.velocities.assign(sim.velocities().begin(), sim.velocities().end());
  run.steps = sim.step_count();
  run.hash = state_hash(sim);
  run.status = sim.status().ok() ? "ok" : sim.status().message;
  return run;
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

// The golden file: `SCENE STEPS HASH` per line, '#' comments.
struct GoldenEntry {
  std::int64_t steps = 0;
  std::uint64_t hash = 0;
};

std::map<std::string, GoldenEntry> read_golden() {
  std::map<std::string, GoldenEntry> golden;
  std::ifstream in(golden_file());
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream fields(line);
    std::string name;
    std::string hash;
    GoldenEntry g;
    if (fields >> name >> g.steps >> hash) {
      g.hash = std::strtoull(hash.c_str(), nullptr, 16);
      golden[name] = g;
    }
  }
  return golden;
}

bool updating_golden() {
  const char* flag = std::getenv("SOFTPLAN_UPDATE_GOLDEN");
  return flag != nullptr && std::string(flag) == "1";
}

// Rewrites the golden file's line for `name`, keeping the others and the header comment.
void update_golden(const std::string& name, const FixedRun& run) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  std::map<std::string, GoldenEntry> golden = read_golden();
  golden[name] = {run.steps, run.hash};
  std::ofstream out(golden_file());
  out << "# Native state hash (FNV-1a 64 over positions then velocities, x86-64, "
         "-ffp-contract=off)\n"
         "# after the fixed run of each shipped scene (tests/reliability/determinism_test.cpp).\n"
         "# SCENE STEPS HASH. Regenerate after an intended change of the numerics with\n"
         "#   SOFTPLAN_UPDATE_GOLDEN=1 build/bin/reliability_determinism_tests "
         "--gtest_filter='*Golden.*'\n";
  for (const auto& [scene, g] : golden) {
    char hash[24];
    std::snprintf(hash, sizeof hash, "0x%016llx", static_cast<unsigned long long>(g.hash));
    out << scene << " " << g.steps << " " << hash << "\n";
  }
}

// (scene, simulation.threads): every scene at 1 and at 2 threads, against the one golden hash.
using GoldenParam = std::tuple<const char*, int>;
class Golden : public ::testing::TestWithParam<GoldenParam> {};

TEST_P(Golden, NativeTwoRunsAreBitwiseEqualAndMatchTheGoldenHash) {
  const std::string name = std::get<0>(GetParam());
  const int threads = std::get<1>(GetParam());
  const FixedRun a = fixed_run(name, "native", 0, threads);
  ASSERT_FALSE(a.positions.empty());
  EXPECT_EQ(a.status, "ok");  // the fixed run is a stable one
  if (threads == 1) {         // two runs in one process; at 2 threads the golden hash says the same
    const FixedRun b = fixed_run(name, "native", 0, threads);
    EXPECT_TRUE(bitwise_equal(a.positions, b.positions));
    EXPECT_TRUE(bitwise_equal(a.velocities, b.velocities));
  }
  std::printf("%s, %d threads: %lld steps, state hash 0x%016llx\n", name.c_str(), threads,
              static_cast<long long>(a.steps), static_cast<unsigned long long>(a.hash));
  if (updating_golden()) {
    if (threads != 1) GTEST_SKIP() << "SOFTPLAN_UPDATE_GOLDEN=1: written from the 1-thread run";
    update_golden(name, a);
    GTEST_SKIP() << "SOFTPLAN_UPDATE_GOLDEN=1: wrote " << golden_file();
  }
  const std::map<std::string, GoldenEntry> golden = read_golden();
  ASSERT_EQ(golden.count(name), 1u) << "no golden hash for " << name << " in " << golden_file()
                                    << " (regenerate: SOFTPLAN_UPDATE_GOLDEN=1)";
  EXPECT_EQ(golden.at(name).steps, a.steps);
  EXPECT_EQ(golden.at(name).hash, a.hash)
      << "the native numerics of " << name << " changed; if intended, regenerate " << golden_file()
      << " with SOFTPLAN_UPDATE_GOLDEN=1 and say why in the commit";
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, Golden,
                         ::testing::Combine(::testing::ValuesIn(kShippedScenes),
                                            ::testing::Values(1, 2)),
                         [](const ::testing::TestParamInfo<GoldenParam>& param_info) {
                           return std::string(std::get<0>(param_info.param)) + "_threads" +
                                  std::to_string(std::get<1>(param_info.param));
                         });

class BulletTwoRuns : public ::testing::TestWithParam<const char*> {};

TEST_P(BulletTwoRuns, AreBitwiseEqual) {
  const FixedRun a = fixed_run(GetParam(), "bullet", kBulletSteps);
  const FixedRun b = fixed_run(GetParam(), "bullet", kBulletSteps);
  ASSERT_FALSE(a.positions.empty());
  EXPECT_EQ(a.steps, kBulletSteps) << a.status;
  EXPECT_TRUE(bitwise_equal(a.positions, b.positions));
  EXPECT_TRUE(bitwise_equal(a.velocities, b.velocities));
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, BulletTwoRuns, ::testing::ValuesIn(kShippedScenes),
                         [](const ::testing::TestParamInfo<const char*>& param_info) {
                           return std::string(param_info.param);
                         });

// Every shipped scene has a golden hash, and the golden file names no scene that is not shipped.
TEST(GoldenFile, CoversExactlyTheShippedScenes) {
  const std::map<std::string, GoldenEntry> golden = read_golden();
  std::size_t shipped = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("scenes"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++shipped;
    EXPECT_EQ(golden.count(entry.path().stem().string()), 1u) << entry.path();
  }
  EXPECT_EQ(golden.size(), shipped);
  EXPECT_EQ(std::size(kShippedScenes), shipped);
}

std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The report without its wall-clock fields, which legitimately differ between runs.
nlohmann::json without_wall_times(nlohmann::json j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      if (it.key().find("wall") != std::string::npos || it.key() == "plan_seconds") {
        it = j.erase(it);
      } else {
        it.value() = without_wall_times(it.value());
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& v : j) v = without_wall_times(v);
  }
  return j;
}

// Two processes: the same scene run twice writes the same trajectory, byte for byte, and the same
// report apart from wall-clock times. drop_high_pressure is a free run; time_runs_out plans a
// path (its milestones' ids and positions are in the report) and follows it for 0.1 s; no_path
// grows the shipped planner's roadmap to its 2000-milestone budget (milestone and edge counts in
// the report): the roadmap is the same for the same seed in another process too.
class TwoProcesses : public ::testing::TestWithParam<const char*> {};

TEST_P(TwoProcesses, SameSceneWritesIdenticalFiles) {
  const std::string name = GetParam();
  const std::filesystem::path first = fresh_out_dir("determinism-first-" + name);
  const std::filesystem::path second = fresh_out_dir("determinism-second-" + name);
  const std::string scene =
      shell_quote(source_path(name == "time_runs_out" ? "tests/reliability/cases/" + name + ".yaml"
                                                      : "scenes/" + name + ".yaml"));
  const CommandResult a = run_cli("run " + scene + " --out " + shell_quote(first.string()));
  const CommandResult b = run_cli("run " + scene + " --out " + shell_quote(second.string()));
  ASSERT_EQ(a.exit_code, b.exit_code) << a.output << b.output;
  ASSERT_GE(a.exit_code, 0) << a.output;
  const std::string trajectory = read_bytes(first / "trajectory.csv");
  EXPECT_GT(trajectory.size(), 50u);
  EXPECT_EQ(trajectory, read_bytes(second / "trajectory.csv"));
  const nlohmann::json report_a = read_json(first / "report.json");
  ASSERT_FALSE(report_a.is_discarded());
  EXPECT_EQ(without_wall_times(report_a), without_wall_times(read_json(second / "report.json")));
  std::error_code ec;
  EXPECT_EQ(test_support::json_schema_errors(first.string()), "");
  std::filesystem::remove_all(first, ec);
  std::filesystem::remove_all(second, ec);
}

INSTANTIATE_TEST_SUITE_P(Runs, TwoProcesses,
                         ::testing::Values("drop_high_pressure", "time_runs_out", "no_path"),
                         [](const ::testing::TestParamInfo<const char*>& param_info) {
                           return std::string(param_info.param);
                         });

}  // namespace
}  // namespace softplan::reliability
