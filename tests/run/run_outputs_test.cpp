// The run directory's trajectory.csv from records: columns, exact numbers.

#include "run/run_outputs.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace softplan::run {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines_of(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(TrajectoryFile, PlanningColumnsAndExactNumbers) {
  const fs::path dir = fs::temp_directory_path() / "softplan_outputs_test";
  fs::remove_all(dir);
  TrajectoryFile file;
  std::string error;
  ASSERT_TRUE(file.open(dir.string(), /*planning=*/true, error)) << error;
  run::StepRecord r;
  r.time = 0.1;
  r.centroid = {1.0 / 3.0, -2.0, 0.0};
  r.contacts = 4;
  r.tunnelled_nodes = 2;
  r.segment_from = 3;
  r.segment_to = 7;
  r.returning = true;
  file.on_step(r);
  ASSERT_TRUE(file.close(error)) << error;
  const std::vector<std::string> rows = lines_of(dir / kTrajectoryFileName);
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0],
            "time,centroid_x,centroid_y,centroid_z,volume_ratio,max_strain,contacts,"
            "kinetic_energy,tunnelled_nodes,segment_from,segment_to,returning");
  EXPECT_EQ(rows[1], "0.1,0.33333333333333331,-2,0,1,0,4,0,2,3,7,1");
  EXPECT_EQ(std::strtod("0.33333333333333331", nullptr), 1.0 / 3.0);  // reads back exactly
  fs::remove_all(dir);
}

// soft_obstacles.csv: a row per obstacle per record, in scene order, names quoted when needed.
TEST(SoftObstaclesFile, OneRowPerObstaclePerRecord) {
  const fs::path dir = fs::temp_directory_path() / "softplan_outputs_test_soft";
  fs::remove_all(dir);
  SoftObstaclesFile file;
  std::string error;
  ASSERT_TRUE(file.open(dir.string(), {"curtain", "blob, left"}, error)) << error;
  const std::vector<SoftObstacleState> states = {{{1.0, 2.0, 3.0}, 1.0, 0.25, 0.5, 0.125},
                                                 {{0.0, 0.0, 0.0}, 0.75, 0.0, 0.0, 2.0}};
  run::StepRecord r;
  r.time = 0.5;
  r.soft_obstacles = states;
  file.on_step(r);
  r.time = 0.75;
  file.on_step(r);
  ASSERT_TRUE(file.close(error)) << error;
  EXPECT_FALSE(fs::exists(dir / (std::string(kSoftObstaclesFileName) + ".partial")));
  const std::vector<std::string> rows = lines_of(dir / kSoftObstaclesFileName);
  ASSERT_EQ(rows.size(), 5U);
  EXPECT_EQ(rows[0],
            "time,obstacle,centroid_x,centroid_y,centroid_z,volume_ratio,max_strain,"
            "max_displacement,elastic_energy");
  EXPECT_EQ(rows[1], "0.5,curtain,1,2,3,1,0.25,0.5,0.125");
  EXPECT_EQ(rows[2], "0.5,\"blob, left\",0,0,0,0.75,0,0,2");
  EXPECT_EQ(rows[3], "0.75,curtain,1,2,3,1,0.25,0.5,0.125");
  fs::remove_all(dir);
}

TEST(TrajectoryFile, FreeRunHasNoSegmentColumns) {
  const fs::path dir = fs::temp_directory_path() / "softplan_outputs_test_free";
  fs::remove_all(dir);
  TrajectoryFile file;
  std::string error;
  ASSERT_TRUE(file.open(dir.string(), /*planning=*/false, error)) << error;
  file.on_step(run::StepRecord{});
  ASSERT_TRUE(file.close(error)) << error;
  const std::vector<std::string> rows = lines_of(dir / kTrajectoryFileName);
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0],
            "time,centroid_x,centroid_y,centroid_z,volume_ratio,max_strain,contacts,"
            "kinetic_energy,tunnelled_nodes");
  EXPECT_EQ(rows[1], "0,0,0,0,1,0,0,0,0");
  fs::remove_all(dir);
}

TEST(WriteTextFile, NamesTheFileWhenTheFolderCannotBeMade) {
  const fs::path blocker = fs::temp_directory_path() / "softplan_outputs_blocker";
  fs::remove_all(blocker);
  std::ofstream(blocker) << "a file where a folder should be";
  std::string error;
  EXPECT_FALSE(write_text_file((blocker / "sub").string(), "report.json", "{}", error));
  EXPECT_NE(error.find("softplan_outputs_blocker"), std::string::npos) << error;
  fs::remove_all(blocker);
}

}  // namespace
}  // namespace softplan::run
