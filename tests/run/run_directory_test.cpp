// A run folder owned by one process, never mixing runs and never touching what softplan did not
// write: the lock, earlier outputs moved aside, a user's files refused, no write through a link,
// files that appear only when complete, write errors that say why.

#include "run/run_directory.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "base/output_file.hpp"
#include "run/output_folder.hpp"
#include "run/run_outputs.hpp"

namespace softplan::run {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  fs::path dir =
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

// What one run writes; a claim lists them as the folder's before they are written.
const std::vector<std::string> kOutputs{"report.json", "trajectory.csv", "frames"};

// A run into `dir`: the claim, then its report and one frame (listed in frames/'s manifest, as
// the recorder lists each PNG).
void softplan_run(const fs::path& dir, const std::string& report) {
  RunDirectory run;
  std::string error;
  ASSERT_TRUE(run.claim(dir.string(), kOutputs, error)) << error;
  ASSERT_TRUE(write_file_atomically((dir / "report.json").string(), report, error)) << error;
  fs::create_directories(dir / "frames");
  ASSERT_TRUE(record_output((dir / "frames").string(), "frame_00000.png", error)) << error;
  std::ofstream(dir / "frames" / "frame_00000.png") << report << " frame";
}

TEST(RunDirectory, AnEarlierRunsOutputsAreMovedAsideNotDeleted) {
  const fs::path dir = fresh("aside");
  softplan_run(dir, "first");
  std::string error;
  {
    RunDirectory run;
    ASSERT_TRUE(run.claim(dir.string(), kOutputs, error)) << error;
    EXPECT_TRUE(run.moved_aside());
  }
  EXPECT_FALSE(fs::exists(dir / "report.json"));
  EXPECT_FALSE(fs::exists(dir / "frames"));
  EXPECT_EQ(read(dir / "previous" / "report.json"), "first");
  EXPECT_EQ(read(dir / "previous" / "frames" / "frame_00000.png"), "first frame");
  EXPECT_TRUE(fs::exists(dir / "previous" / kPreviousMarker));
  // The next run replaces previous/ (it is softplan's to the bottom), keeping only the last run.
  std::ofstream(dir / "report.json") << "second";
  {
    RunDirectory run;
    ASSERT_TRUE(run.claim(dir.string(), kOutputs, error)) << error;
  }
  EXPECT_EQ(read(dir / "previous" / "report.json"), "second");
  EXPECT_FALSE(fs::exists(dir / "previous" / "frames"));
  fs::remove_all(dir);
}

// The reported instance (issue items 6): a folder holding the user's own report.json and frames/
// was moved into previous/ by one run and deleted by the next. Now both runs are refused.
TEST(RunDirectory, TwoRunsIntoAUsersFolderLoseNothing) {
  const fs::path dir = fresh("users_folder");
  fs::create_directories(dir / "frames");
  std::ofstream(dir / "report.json") << "my report";
  std::ofstream(dir / "frames" / "frame_00000.png") << "my picture";
  for (int attempt = 0; attempt < 2; ++attempt) {
    RunDirectory run;
    std::string error;
    EXPECT_FALSE(run.claim(dir.string(), kOutputs, error));
    EXPECT_TRUE(run.refused());
    EXPECT_NE(error.find("was not written by softplan"), std::string::npos) << error;
    EXPECT_NE(error.find((dir / "frames").string()), std::string::npos) << error;  // names it
  }
  EXPECT_EQ(read(dir / "report.json"), "my report");
  EXPECT_EQ(read(dir / "frames" / "frame_00000.png"), "my picture");
  // Left as it was found: no lock, no manifest, no previous/.
  EXPECT_FALSE(fs::exists(dir / kLockFileName));
  EXPECT_FALSE(fs::exists(dir / kOutputManifestName));
  EXPECT_FALSE(fs::exists(dir / "previous"));
  fs::remove_all(dir);
}

TEST(RunDirectory, AFileAddedBesideARunStopsTheNext) {
  const fs::path dir = fresh("added_beside");
  softplan_run(dir, "first");
  std::ofstream(dir / "notes.txt") << "the user's";
  RunDirectory run;
  std::string error;
  EXPECT_FALSE(run.claim(dir.string(), kOutputs, error));
  EXPECT_TRUE(run.refused());
  EXPECT_NE(error.find("notes.txt"), std::string::npos) << error;
  EXPECT_EQ(read(dir / "notes.txt"), "the user's");
  EXPECT_EQ(read(dir / "report.json"), "first");  // nothing moved
  EXPECT_TRUE(fs::exists(dir / kLockFileName));   // softplan's own, from the first run
  fs::remove_all(dir);
}

TEST(RunDirectory, AFileAddedInsideAListedFolderIsNeverDeleted) {
  const fs::path dir = fresh("added_inside");
  softplan_run(dir, "first");
  std::ofstream(dir / "frames" / "mine.png") << "the user's";
  softplan_run(dir, "second");  // frames/ (with mine.png) moves aside whole: nothing is lost
  EXPECT_EQ(read(dir / "previous" / "frames" / "mine.png"), "the user's");
  RunDirectory third;
  std::string error;
  EXPECT_FALSE(third.claim(dir.string(), kOutputs, error));  // would delete previous/
  EXPECT_TRUE(third.refused());
  EXPECT_NE(error.find((dir / "previous" / "frames" / "mine.png").string()), std::string::npos)
      << error;
  EXPECT_EQ(read(dir / "previous" / "frames" / "mine.png"), "the user's");
  EXPECT_EQ(read(dir / "report.json"), "second");
  fs::remove_all(dir);
}

TEST(RunDirectory, AFileAddedToPreviousIsNeverDeleted) {
  const fs::path dir = fresh("added_previous");
  softplan_run(dir, "first");
  softplan_run(dir, "second");
  std::ofstream(dir / "previous" / "thesis.tex") << "keep me";
  RunDirectory run;
  std::string error;
  EXPECT_FALSE(run.claim(dir.string(), kOutputs, error));
  EXPECT_NE(error.find("thesis.tex"), std::string::npos) << error;
  EXPECT_EQ(read(dir / "previous" / "thesis.tex"), "keep me");
  EXPECT_EQ(read(dir / "previous" / "report.json"), "first");
  fs::remove_all(dir);
}

TEST(RunDirectory, ManyRunsKeepExactlyTheLastOneAside) {
  const fs::path dir = fresh("many");
  for (int k = 0; k < 4; ++k) softplan_run(dir, "run " + std::to_string(k));
  EXPECT_EQ(read(dir / "report.json"), "run 3");
  EXPECT_EQ(read(dir / "previous" / "report.json"), "run 2");
  EXPECT_EQ(read(dir / "previous" / "frames" / "frame_00000.png"), "run 2 frame");
  EXPECT_FALSE(fs::exists(dir / "previous" / "previous"));
  fs::remove_all(dir);
}

// Issue item 7: a lock that is a link (or a hard link to a user's file) is refused; the file it
// points at keeps its bytes (the claim would write its pid there).
TEST(RunDirectory, ALockThatIsALinkIsRefusedAndItsTargetKept) {
  const fs::path dir = fresh("lock_link");
  fs::create_directories(dir / "r");
  std::ofstream(dir / "target") << "precious";
  fs::create_symlink(dir / "target", dir / "r" / kLockFileName);
  RunDirectory run;
  std::string error;
  EXPECT_FALSE(run.claim((dir / "r").string(), kOutputs, error));
  EXPECT_TRUE(run.refused());
  EXPECT_NE(error.find("symbolic link"), std::string::npos) << error;
  EXPECT_EQ(read(dir / "target"), "precious");
  fs::remove(dir / "r" / kLockFileName);
  fs::create_hard_link(dir / "target", dir / "r" / kLockFileName);
  EXPECT_FALSE(run.claim((dir / "r").string(), kOutputs, error));
  EXPECT_TRUE(run.refused());
  EXPECT_EQ(read(dir / "target"), "precious");
  fs::remove_all(dir);
}

TEST(RunDirectory, ALinkAmongTheOutputsIsRefused) {
  const fs::path dir = fresh("output_link");
  softplan_run(dir, "first");
  std::ofstream(dir.string() + "_target") << "precious";
  fs::remove(dir / "report.json");
  fs::create_symlink(dir.string() + "_target", dir / "report.json");  // a listed name
  RunDirectory run;
  std::string error;
  EXPECT_FALSE(run.claim(dir.string(), kOutputs, error));
  EXPECT_TRUE(run.refused());
  EXPECT_EQ(read(dir.string() + "_target"), "precious");
  fs::remove(dir.string() + "_target");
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
  EXPECT_TRUE(run.refused());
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

// A write that fails names the file and the OS's reason. The file size limit makes the write
// itself fail (EFBIG) in a file softplan created; the old way, a link from the temporary to
// /dev/full, is now refused at the open (below).
TEST(WriteFileAtomically, AWriteErrorIsReportedWithItsReason) {
  const fs::path dir = fresh("full");
  fs::create_directories(dir);
  struct rlimit old_limit {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  struct rlimit small = old_limit;
  small.rlim_cur = 4096;
  void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  const bool written =
      write_file_atomically((dir / "report.json").string(), std::string(1 << 16, 'x'), error);
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_FALSE(written);
  EXPECT_NE(error.find("report.json.partial"), std::string::npos) << error;
  EXPECT_NE(error.find(std::strerror(EFBIG)), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "report.json"));
  EXPECT_FALSE(fs::exists(dir / "report.json.partial"));
  fs::remove_all(dir);
}

// Issue item 7: a link planted at the temporary's name is refused, never written through.
TEST(WriteFileAtomically, ALinkAtTheTemporaryIsNeverFollowed) {
  const fs::path dir = fresh("partial_link");
  fs::create_directories(dir);
  std::ofstream(dir / "target") << "precious";
  fs::create_symlink(dir / "target", dir / "report.json.partial");
  std::string error;
  EXPECT_FALSE(write_file_atomically((dir / "report.json").string(), "{}", error));
  EXPECT_NE(error.find("symbolic link"), std::string::npos) << error;
  EXPECT_EQ(read(dir / "target"), "precious");
  EXPECT_TRUE(fs::is_symlink(dir / "report.json.partial"));  // left as it was
  EXPECT_FALSE(fs::exists(dir / "report.json"));
  // A link to a device is refused the same way (it once stood in for a full disk).
  if (fs::exists("/dev/full")) {
    fs::create_symlink("/dev/full", dir / "full.json.partial");
    EXPECT_FALSE(write_file_atomically((dir / "full.json").string(), "{}", error));
    EXPECT_NE(error.find("symbolic link"), std::string::npos) << error;
  }
  fs::remove_all(dir);
}

// A link at the final name is replaced by the new file; its target keeps its bytes.
TEST(WriteFileAtomically, ALinkAtTheFinalNameIsReplacedNotFollowed) {
  const fs::path dir = fresh("final_link");
  fs::create_directories(dir);
  std::ofstream(dir / "target") << "precious";
  fs::create_symlink(dir / "target", dir / "report.json");
  std::string error;
  ASSERT_TRUE(write_file_atomically((dir / "report.json").string(), "{}", error)) << error;
  EXPECT_FALSE(fs::is_symlink(dir / "report.json"));
  EXPECT_EQ(read(dir / "report.json"), "{}");
  EXPECT_EQ(read(dir / "target"), "precious");
  fs::remove_all(dir);
}

// A stale temporary (a regular file) of an interrupted write is replaced; a hard link's other
// name keeps its bytes (only the temporary's name is removed).
TEST(WriteFileAtomically, AStaleTemporaryIsReplacedWithoutTouchingItsOtherNames) {
  const fs::path dir = fresh("stale");
  fs::create_directories(dir);
  std::ofstream(dir / "target") << "precious";
  fs::create_hard_link(dir / "target", dir / "report.json.partial");
  std::string error;
  ASSERT_TRUE(write_file_atomically((dir / "report.json").string(), "{}", error)) << error;
  EXPECT_EQ(read(dir / "report.json"), "{}");
  EXPECT_EQ(read(dir / "target"), "precious");
  EXPECT_FALSE(fs::exists(dir / "report.json.partial"));
  fs::remove_all(dir);
}

TEST(RecordOutput, AManifestThatIsALinkIsNeverAppendedTo) {
  const fs::path dir = fresh("manifest_link");
  fs::create_directories(dir);
  std::ofstream(dir / "target") << "precious";
  fs::create_symlink(dir / "target", dir / kOutputManifestName);
  std::string error;
  EXPECT_FALSE(record_output(dir.string(), "frame_00000.png", error));
  fs::remove(dir / kOutputManifestName);
  fs::create_hard_link(dir / "target", dir / kOutputManifestName);
  EXPECT_FALSE(record_output(dir.string(), "frame_00000.png", error));
  EXPECT_EQ(read(dir / "target"), "precious");
  fs::remove_all(dir);
}

// The trajectory is streamed into a temporary: a link planted there is refused, one at
// trajectory.csv replaced; no target is written.
TEST(TrajectoryFile, NeverWritesThroughALink) {
  const fs::path dir = fresh("trajectory_link");
  fs::create_directories(dir);
  std::ofstream(dir / "target") << "precious";
  fs::create_symlink(dir / "target", dir / "trajectory.csv.partial");
  std::string error;
  {
    TrajectoryFile file;
    EXPECT_FALSE(file.open(dir.string(), /*planning=*/false, error));
    EXPECT_NE(error.find("symbolic link"), std::string::npos) << error;
  }
  fs::remove(dir / "trajectory.csv.partial");
  fs::create_symlink(dir / "target", dir / "trajectory.csv");
  TrajectoryFile file;
  ASSERT_TRUE(file.open(dir.string(), /*planning=*/false, error)) << error;
  file.on_step(run::StepRecord{});
  ASSERT_TRUE(file.close(error)) << error;
  EXPECT_FALSE(fs::is_symlink(dir / "trajectory.csv"));
  EXPECT_EQ(read(dir / "target"), "precious");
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
}  // namespace softplan::run
