// Scenes far from the origin: survey and CAD coordinates put a scene 1e4 to
// 1e6 m from the origin. A shipped scene moved there in every axis must give the same outcome as
// at the origin, with its figures within the tolerances below (the shift's own rounding: at
// 1e6 m a double keeps ~1e-10 m, so the runs are not bitwise equal, only close).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "geometry/measures.hpp"
#include "run/run_test_support.hpp"
#include "sim/soft_body_model.hpp"

namespace softplan::run::test {
namespace {

// Centroid (m) after the shift is taken back, V/V0 and strain (dimensionless). A free run
// stays within rounding of the run at the origin; a planning run's path is a little different
// (its milestones are sampled and checked in shifted coordinates) and the body ends where the
// goal test first passes, so it gets the regression tolerances of docs/reliability.md.
struct Tolerance {
  double centroid;
  double ratio;
  double final_ratio;  // V/V0 at the end
  bool same_replans;
};
constexpr Tolerance kFreeRun{1e-4, 1e-4, 1e-4, true};
constexpr Tolerance kPlanningRun{0.02, 0.01, 0.01, true};
// Bullet's runs are not reproducible to these figures under any perturbation, at the origin
// included: in contact its solve amplifies a difference by ~1.4 per step (a 1e-16 m nudge of the
// start reaches 8e-4 m within 100 steps; tests/sim/bullet/far_origin_test.cpp), and the dropped
// ball breaks symmetry and rolls off to a side that rounding picks. Measured with 162 nodes,
// `softplan run --backend bullet` on copies moved by whole metres (the backend's floating origin
// stays at 0 there, so this is Bullet's own spread): drop_low_pressure's final centroid moves by
// 0.13-0.27 m and its final V/V0 spans 0.932-0.971 for shifts of -1, 1, 2 and 8 m, while min V/V0
// and strain stay within 2e-8; narrow_gap ends either at x 1.130 (y -0.067) or at x 1.100 (y 0),
// 7.7 cm apart, with 0-3 replans, min V/V0 within 0.007 and strain within 0.033 over 20 shifts.
// Moved by 1e4 and 1e6 m the runs fall inside that spread (drop: centroid 0.06-0.2 m, min V/V0
// 4.3e-5; narrow gap: 1e-4-0.12 m, 1-6 replans), so Bullet is held to the spread, with a margin.
constexpr Tolerance kBulletFreeRun{0.5, 1e-4, 0.1, true};
constexpr Tolerance kBulletPlanningRun{0.2, 0.05, 0.05, false};

void shift_vec(YAML::Node node, double by) {
  if (!node || !node.IsSequence()) return;
  for (std::size_t k = 0; k < 3; ++k) node[k] = node[k].as<double>() + by;
}

// Every position of the scene file moved by (by, by, by) m: bounds, obstacles, body, task,
// camera. A plane's offset moves by n̂·shift.
std::string shifted_scene(const std::string& name, double by) {
  YAML::Node root = YAML::LoadFile(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + name);
  shift_vec(root["world"]["bounds"]["min"], by);
  shift_vec(root["world"]["bounds"]["max"], by);
  for (YAML::Node obstacle : root["obstacles"]) {
    shift_vec(obstacle["center"], by);
    shift_vec(obstacle["point"], by);
    shift_vec(obstacle["translation"], by);
    if (obstacle["offset"]) {
      const YAML::Node n = obstacle["normal"];
      const double nx = n[0].as<double>();
      const double ny = n[1].as<double>();
      const double nz = n[2].as<double>();
      const double along = (nx + ny + nz) / std::sqrt(nx * nx + ny * ny + nz * nz);
      obstacle["offset"] = obstacle["offset"].as<double>() + along * by;
    }
  }
  if (root["body"]) shift_vec(root["body"]["position"], by);
  if (root["task"]) {
    shift_vec(root["task"]["start"], by);
    shift_vec(root["task"]["goal"], by);
  }
  if (root["render"] && root["render"]["camera"] && root["render"]["camera"].IsMap()) {
    shift_vec(root["render"]["camera"]["position"], by);
    shift_vec(root["render"]["camera"]["target"], by);
  }
  // (The scenes tested name no mesh file, so the copy may live anywhere.)
  const std::string path =
      ::testing::TempDir() + "far_" + std::to_string(static_cast<long long>(by)) + "_" + name;
  std::ofstream(path) << YAML::Dump(root);
  return path;
}

RunResult run_file(const std::string& path, const std::string& backend) {
  Result<Scene> loaded = load_scene(path);
  for (const Diagnostic& d : loaded.diagnostics()) {
    if (d.severity == Severity::kError) ADD_FAILURE() << d.to_string();
  }
  if (!loaded.ok()) return {};
  Scene scene = std::move(loaded).value();
  // A 162-node body: the same scene, a few seconds a run.
  scene.body.mesh = make_icosphere(2, scene.body.radius);
  scene.simulation.backend = backend;
  RunContext context = make_context(scene);
  return run_scene(context);
}

void expect_same_run(const RunResult& at_origin, const RunResult& far, double by,
                     const std::string& backend) {
  const bool bullet = backend == "bullet";
  const Tolerance tol = at_origin.planning ? (bullet ? kBulletPlanningRun : kPlanningRun)
                                           : (bullet ? kBulletFreeRun : kFreeRun);
  const double kCentroidTolerance = tol.centroid;
  const double kRatioTolerance = tol.ratio;
  EXPECT_EQ(far.outcome, at_origin.outcome) << far.message;
  EXPECT_EQ(far.exit_status(), at_origin.exit_status());
  const Vec3 back = far.stats.final_centroid - Vec3{by, by, by};
  EXPECT_NEAR(back.x, at_origin.stats.final_centroid.x, kCentroidTolerance);
  EXPECT_NEAR(back.y, at_origin.stats.final_centroid.y, kCentroidTolerance);
  EXPECT_NEAR(back.z, at_origin.stats.final_centroid.z, kCentroidTolerance);
  EXPECT_NEAR(far.stats.min_volume_ratio, at_origin.stats.min_volume_ratio, kRatioTolerance);
  EXPECT_NEAR(far.stats.final_volume_ratio, at_origin.stats.final_volume_ratio, tol.final_ratio);
  EXPECT_NEAR(far.stats.max_spring_strain, at_origin.stats.max_spring_strain, kRatioTolerance);
  if (tol.same_replans && at_origin.planning && far.planning) {
    EXPECT_EQ(far.planning->replans, at_origin.planning->replans);
  }
}

struct FarCase {
  std::string scene;
  std::string backend;
};

class FarFromOrigin : public ::testing::TestWithParam<FarCase> {};

TEST_P(FarFromOrigin, SameOutcomeAndFiguresAt1e4And1e6) {
  const std::string name = GetParam().scene;
  const std::string backend = GetParam().backend;
  const RunResult at_origin =
      run_file(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + name, backend);
  for (const double by : {1e4, 1e6}) {
    SCOPED_TRACE(name + " moved by " + std::to_string(by) + " m in x, y and z");
    const std::string path = shifted_scene(name, by);
    const RunResult far = run_file(path, backend);
    std::filesystem::remove(path);
    expect_same_run(at_origin, far, by, backend);
    std::printf("%s on %s +%g m: centroid %.3g m, min V/V0 %.3g, max strain %.3g apart\n",
                name.c_str(), backend.c_str(), by,
                norm(far.stats.final_centroid - Vec3{by, by, by} - at_origin.stats.final_centroid),
                std::abs(far.stats.min_volume_ratio - at_origin.stats.min_volume_ratio),
                std::abs(far.stats.max_spring_strain - at_origin.stats.max_spring_strain));
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, FarFromOrigin,
                         ::testing::Values(FarCase{"drop_low_pressure.yaml", "native"},
                                           FarCase{"drop_low_pressure.yaml", "bullet"},
                                           FarCase{"narrow_gap.yaml", "native"},
                                           FarCase{"narrow_gap.yaml", "bullet"}),
                         [](const ::testing::TestParamInfo<FarCase>& param_info) {
                           return param_info.param.scene.substr(0,
                                                                param_info.param.scene.find('.')) +
                                  "_" + param_info.param.backend;
                         });

// The reported case: a 1 cm ball at (9000, 9000, 9000) m encloses its volume there as at the
// origin (summed about the origin, the terms cancelled to −1.9e-5 m³ and the body was refused).
TEST(FarFromOrigin, SmallBallFarAwayKeepsItsVolume) {
  for (const double at : {0.0, 9e3, 1e6}) {
    SCOPED_TRACE(at);
    TriMesh mesh = make_icosphere(3, 0.01);
    translate_mesh(mesh, {at, at, at});
    const double exact = signed_volume(make_icosphere(3, 0.01));
    EXPECT_NEAR(signed_volume(mesh) / exact, 1.0, at > 1e5 ? 1e-6 : 1e-9);
    Scene scene;
    scene.body.mesh = make_icosphere(3, 0.01);
    scene.body.position = {at, at, at};
    scene.world.bounds = {{at - 1, at - 1, at - 1}, {at + 1, at + 1, at + 1}};
    const Result<SoftBodyModel> model = build_soft_body_model(scene);
    ASSERT_TRUE(model.ok()) << (model.diagnostics().empty() ? ""
                                                            : model.diagnostics()[0].to_string());
    EXPECT_NEAR(model.value().rest_volume / exact, 1.0, at > 1e5 ? 1e-6 : 1e-9);
  }
}

}  // namespace
}  // namespace softplan::run::test
