// A run folder owned by one process, never mixing runs: the lock, earlier outputs moved aside,
// files that appear only when complete, write errors that say why.

#include "app/run_directory.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/run_outputs.hpp"

namespace softplan::app {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("softplan_run_dir_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string read(const fs::path& path) {
  std::stringstream ss;
  ss << std::ifstream(path).rdbuf();
  return ss.str();
}

TEST(RunDirectory, ASecondClaimOnAFolderInUseFailsAtOnceAndNamesIt) {
  const fs::path dir = fresh("busy");
  RunDirectory first;
  std::string error;
  ASSERT_TRUE(first.claim(dir.string(), run_output_names(), error)) << error;
  // flock locks belong to the open file description: a second open in this process conflicts
  // like another process would.
  RunDirectory second;
  EXPECT_FALSE(second.claim(dir.string(), run_output_names(), error));
  EXPECT_NE(error.find("is in use by another softplan run"), std::string::npos) << error;
  EXPECT_NE(error.find(dir.string()), std::string::npos) << error;
  EXPECT_NE(error.find(std::to_string(::getpid())), std::string::npos) << error;
  first = RunDirectory();  // released
  RunDirectory third;
  EXPECT_TRUE(third.claim(dir.string(), run_output_names(), error)) << error;
  fs::remove_all(dir);
}

TEST(RunDirectory, AnEarlierRunsOutputsAreMovedAsideNotDeleted) {
  const fs::path dir = fresh("aside");
  fs::create_directories(dir / "frames");
  std::ofstream(dir / "report.json") << "old report";
  std::ofstream(dir / "frames" / "frame_00007.png") << "old frame";
  std::ofstream(dir / "notes.txt") << "the user's";
  std::string error;
  {
    RunDirectory run;
    ASSERT_TRUE(run.claim(dir.string(), run_output_names(), error)) << error;
    EXPECT_TRUE(run.moved_aside());
  }
  EXPECT_FALSE(fs::exists(dir / "report.json"));
  EXPECT_FALSE(fs::exists(dir / "frames"));
  EXPECT_EQ(read(dir / "previous" / "report.json"), "old report");
  EXPECT_EQ(read(dir / "previous" / "frames" / "frame_00007.png"), "old frame");
  EXPECT_EQ(read(dir / "notes.txt"), "the user's");  // not an output: untouched
  // The next run replaces previous/ (it is softplan's own, marked), keeping only the last run.
  std::ofstream(dir / "report.json") << "second report";
  {
    RunDirectory run;
    ASSERT_TRUE(run.claim(dir.string(), run_output_names(), error)) << error;
  }
  EXPECT_EQ(read(dir / "previous" / "report.json"), "second report");
  EXPECT_FALSE(fs::exists(dir / "previous" / "frames"));
  fs::remove_all(dir);
}

TEST(RunDirectory, AUsersOwnPreviousFolderIsNeverReplaced) {
  const fs::path dir = fresh("users_previous");
  fs::create_directories(dir / "previous");
  std::ofstream(dir / "previous" / "thesis.tex") << "keep me";
  std::ofstream(dir / "report.json") << "old report";
  RunDirectory run;
  std::string error;
  EXPECT_FALSE(run.claim(dir.string(), run_output_names(), error));
  EXPECT_NE(error.find("was not written by softplan"), std::string::npos) << error;
  EXPECT_EQ(read(dir / "previous" / "thesis.tex"), "keep me");
  EXPECT_EQ(read(dir / "report.json"), "old report");
  fs::remove_all(dir);
}

TEST(RunDirectory, AFreshFolderHasNothingToMoveAside) {
  const fs::path dir = fresh("empty");
  RunDirectory run;
  std::string error;
  ASSERT_TRUE(run.claim(dir.string(), run_output_names(), error)) << error;
  EXPECT_FALSE(run.moved_aside());
  EXPECT_FALSE(fs::exists(dir / "previous"));
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, TheFileAppearsWholeOrNotAtAll) {
  const fs::path dir = fresh("atomic");
  fs::create_directories(dir);
  std::string error;
  ASSERT_TRUE(write_file_atomically((dir / "report.json").string(), "{}\n", error)) << error;
  EXPECT_EQ(read(dir / "report.json"), "{}\n");
  EXPECT_FALSE(fs::exists(dir / "report.json.partial"));
  // A folder where the file should go: the old content stays, the error says why.
  fs::create_directories(dir / "blocked.json");
  EXPECT_FALSE(write_file_atomically((dir / "blocked.json").string(), "x", error));
  EXPECT_NE(error.find("blocked.json"), std::string::npos) << error;
  EXPECT_NE(error.find(": "), std::string::npos) << error;  // the OS's reason follows
  EXPECT_FALSE(fs::exists(dir / "blocked.json.partial"));
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, AFullDiskIsReportedWithItsReason) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // /dev/full accepts the open and fails every write with ENOSPC; the partial file is a symlink
  // to it so that the write, not the open, fails.
  const fs::path dir = fresh("full");
  fs::create_directories(dir);
  fs::create_symlink("/dev/full", dir / "report.json.partial");
  std::string error;
  EXPECT_FALSE(
      write_file_atomically((dir / "report.json").string(), std::string(1 << 16, 'x'), error));
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "report.json"));
  fs::remove_all(dir);
}

TEST(TrajectoryFile, ExistsUnderItsNameOnlyWhenClosed) {
  const fs::path dir = fresh("trajectory");
  TrajectoryFile file;
  std::string error;
  ASSERT_TRUE(file.open(dir.string(), /*planning=*/false, error)) << error;
  file.on_step(run::StepRecord{});
  EXPECT_FALSE(fs::exists(dir / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(dir / "trajectory.csv.partial"));
  ASSERT_TRUE(file.close(error)) << error;
  EXPECT_TRUE(fs::exists(dir / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(dir / "trajectory.csv.partial"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace softplan::app
