// The free run and its output files (src/app/free_run, src/app/run_report).

#include "app/run_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/free_run.hpp"
#include "softplan/geometry/generators.hpp"

namespace softplan::app {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("softplan_run_test_" + name);
  fs::remove_all(dir);
  return dir;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  return lines;
}

Scene drop_scene(double dt, double max_time) {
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

TEST(FreeRun, WritesReportAndTrajectory) {
  const fs::path dir = fresh_dir("ok");
  FreeRunOptions options;
  options.out_dir = dir.string();
  options.quiet = true;
  int observed = 0;
  options.on_step = [&](const Simulator&) { ++observed; };
  const Scene scene = drop_scene(1e-3, 0.5);
  ASSERT_EQ(free_run(scene, options), 0);

  const nlohmann::json report = nlohmann::json::parse(read_file(dir / kReportFileName));
  EXPECT_EQ(report["status"], "ok");
  EXPECT_EQ(report["backend"], "native");
  EXPECT_EQ(report["integrator"], "semi_implicit_euler");
  EXPECT_EQ(report["steps"], 500);
  EXPECT_NEAR(report["simulated_seconds"].get<double>(), 0.5, 1e-9);
  EXPECT_GT(report["wall_seconds"].get<double>(), 0.0);
  EXPECT_EQ(report["nodes"], 162);
  EXPECT_TRUE(report["instability"].is_null());
  // Dropped from 0.2 m above the floor: after 0.5 s it has landed and sits above the floor.
  const double final_y = report["final_centroid"][1].get<double>();
  EXPECT_GT(final_y, 0.25);
  EXPECT_LT(final_y, 0.7);
  EXPECT_LE(report["min_volume_ratio"].get<double>(), report["final_volume_ratio"].get<double>());
  EXPECT_GT(report["max_spring_strain"].get<double>(), 0.0);
  EXPECT_LT(report["max_penetration"].get<double>(), 0.005);
  EXPECT_GE(report["final_kinetic_energy"].get<double>(), 0.0);

  const std::vector<std::string> rows = lines_of(read_file(dir / kTrajectoryFileName));
  ASSERT_EQ(rows.size(), 502U);  // header, t = 0, 500 steps
  EXPECT_EQ(
      rows[0],
      "time,centroid_x,centroid_y,centroid_z,volume_ratio,max_strain,contacts,kinetic_energy");
  EXPECT_EQ(rows[1].substr(0, 2), "0,");
  EXPECT_EQ(observed, 501);
  // Some step had contacts (the contacts column is the 7th).
  bool any_contact = false;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    std::stringstream ss(rows[r]);
    std::string cell;
    for (int c = 0; c < 7; ++c) std::getline(ss, cell, ',');
    any_contact = any_contact || std::stoi(cell) > 0;
  }
  EXPECT_TRUE(any_contact);
  fs::remove_all(dir);
}

TEST(FreeRun, UnstableRunSaysWhereAndExitsFive) {
  const fs::path dir = fresh_dir("unstable");
  FreeRunOptions options;
  options.out_dir = dir.string();
  options.quiet = true;
  Scene scene = drop_scene(0.05, 2.0);  // far beyond the stability limit
  scene.body.stiffness = 5000.0;
  ASSERT_EQ(free_run(scene, options), 5);
  const std::string text = read_file(dir / kReportFileName);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  const nlohmann::json report = nlohmann::json::parse(text);
  EXPECT_EQ(report["status"], "unstable");
  const nlohmann::json& where = report["instability"];
  ASSERT_TRUE(where.is_object());
  EXPECT_GE(where["step"].get<int>(), 1);
  EXPECT_EQ(where["step"].get<int>(), report["steps"].get<int>() + 1);
  EXPECT_FALSE(where["quantity"].get<std::string>().empty());
  EXPECT_TRUE(where.contains("node"));
  const std::string trajectory = read_file(dir / kTrajectoryFileName);
  EXPECT_EQ(trajectory.find("nan"), std::string::npos);
  EXPECT_EQ(trajectory.find("inf"), std::string::npos);
  fs::remove_all(dir);
}

TEST(FreeRun, UnknownBackendIsBadInput) {
  FreeRunOptions options;
  options.out_dir = fresh_dir("unknown").string();
  options.backend = "no_such_backend";
  options.quiet = true;
  EXPECT_EQ(free_run(drop_scene(1e-3, 0.01), options), 2);
}

TEST(RunReport, NonFiniteNumbersBecomeNull) {
  EXPECT_TRUE(finite_or_null(std::numeric_limits<double>::quiet_NaN()).is_null());
  EXPECT_TRUE(finite_or_null(std::numeric_limits<double>::infinity()).is_null());
  EXPECT_EQ(finite_or_null(1.5).get<double>(), 1.5);
  RunSummary summary;
  summary.final_volume_ratio = std::numeric_limits<double>::quiet_NaN();
  const nlohmann::json j = report_json(summary);
  EXPECT_TRUE(j["final_volume_ratio"].is_null());
}

TEST(RunReport, TrajectoryExtraColumnsAndExactNumbers) {
  const fs::path dir = fresh_dir("extra");
  TrajectoryWriter writer;
  std::string error;
  ASSERT_TRUE(writer.open(dir.string(), {"segment", "distance_to_goal"}, error)) << error;
  TrajectorySample s;
  s.time = 0.1;
  s.centroid = {1.0 / 3.0, -2.0, 0.0};
  s.contacts = 4;
  const double extra[] = {3.0, 0.25};
  writer.write(s, extra);
  ASSERT_TRUE(writer.close(error)) << error;
  const std::vector<std::string> rows = lines_of(read_file(dir / kTrajectoryFileName));
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_NE(rows[0].find(",segment,distance_to_goal"), std::string::npos);
  EXPECT_EQ(rows[1], "0.1,0.33333333333333331,-2,0,1,0,4,0,3,0.25");
  EXPECT_EQ(std::strtod("0.33333333333333331", nullptr), 1.0 / 3.0);  // reads back exactly
  fs::remove_all(dir);
}

}  // namespace
}  // namespace softplan::app
