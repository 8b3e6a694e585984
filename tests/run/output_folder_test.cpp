// What softplan wrote into a folder, and nothing else, is softplan's: manifests, foreign entries,
// the folders of `view` and `render --out`, removing only what is listed.

#include "run/output_folder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "base/output_file.hpp"

namespace softplan::run {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  fs::path dir = fs::temp_directory_path() /
                 ("softplan_output_folder_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string read(const fs::path& path) {
  std::stringstream ss;
  ss << std::ifstream(path).rdbuf();
  return ss.str();
}

std::set<std::string> manifest_of(const fs::path& dir) {
  std::set<std::string> names;
  std::string error;
  EXPECT_EQ(read_output_manifest(dir.string(), names, error), FolderStatus::kOk) << error;
  return names;
}

TEST(OutputFolder, ANewFolderIsMadeListedAndListedInItsSoftplanParent) {
  const fs::path run = fresh("new");
  fs::create_directories(run);
  std::string error;
  ASSERT_TRUE(write_output_manifest(run.string(), {"report.json"}, error)) << error;
  ASSERT_EQ(claim_output_folder((run / "view").string(), false, {"index.html"}, error),
            FolderStatus::kOk)
      << error;
  EXPECT_EQ(manifest_of(run / "view"), (std::set<std::string>{"index.html"}));
  EXPECT_EQ(manifest_of(run), (std::set<std::string>{"report.json", "view"}));
  // Claimed again: nothing foreign, nothing listed twice.
  ASSERT_EQ(claim_output_folder((run / "view").string(), false, {"index.html"}, error),
            FolderStatus::kOk)
      << error;
  EXPECT_EQ(read(run / "view" / kOutputManifestName), "index.html\n");
  fs::remove_all(run);
}

TEST(OutputFolder, AFolderHoldingAUsersFileIsRefusedAndLeftAlone) {
  const fs::path dir = fresh("users");
  fs::create_directories(dir);
  std::ofstream(dir / "frame_00000.png") << "my picture";
  std::string error;
  EXPECT_EQ(claim_output_folder(dir.string(), true, {"video.mp4"}, error), FolderStatus::kRefused);
  EXPECT_NE(error.find((dir / "frame_00000.png").string()), std::string::npos) << error;
  EXPECT_NE(error.find("was not written by softplan"), std::string::npos) << error;
  EXPECT_EQ(read(dir / "frame_00000.png"), "my picture");
  EXPECT_FALSE(fs::exists(dir / kOutputManifestName));
  fs::remove_all(dir);
}

TEST(OutputFolder, ALinkInPlaceOfAFolderSoftplanNamesIsRefused) {
  const fs::path dir = fresh("link");
  fs::create_directories(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", dir / "view");
  std::string error;
  EXPECT_EQ(claim_output_folder((dir / "view").string(), false, {"index.html"}, error),
            FolderStatus::kRefused);
  EXPECT_NE(error.find("symbolic link"), std::string::npos) << error;
  EXPECT_TRUE(fs::is_empty(dir / "elsewhere"));
  // A folder the user named may be a link: they chose where it points.
  EXPECT_EQ(claim_output_folder((dir / "view").string(), true, {"index.html"}, error),
            FolderStatus::kOk)
      << error;
  EXPECT_TRUE(fs::exists(dir / "elsewhere" / kOutputManifestName));
  fs::remove_all(dir);
}

TEST(OutputFolder, ForeignPathsAreFoundToTheBottom) {
  const fs::path dir = fresh("deep");
  fs::create_directories(dir / "native");
  std::string error;
  ASSERT_TRUE(write_output_manifest(dir.string(), {"native", "compare.json"}, error));
  ASSERT_TRUE(write_output_manifest((dir / "native").string(), {"report.json"}, error));
  std::ofstream(dir / "compare.json") << "{}";
  std::ofstream(dir / "native" / "report.json") << "{}";
  std::ofstream(dir / "native" / "report.json.partial") << "stale";
  EXPECT_EQ(first_foreign_path(dir.string(), {}), "");
  std::ofstream(dir / "native" / "notes.txt") << "the user's";
  EXPECT_EQ(first_foreign_path(dir.string(), {}), (dir / "native" / "notes.txt").string());
  // Removing keeps what is not listed, and the folders that hold it.
  EXPECT_FALSE(remove_output_tree(dir.string(), {}, error));
  EXPECT_EQ(read(dir / "native" / "notes.txt"), "the user's");
  EXPECT_FALSE(fs::exists(dir / "native" / "report.json"));
  EXPECT_FALSE(fs::exists(dir / "compare.json"));
  fs::remove(dir / "native" / "notes.txt");
  std::ofstream(dir / "native" / "report.json") << "{}";
  ASSERT_TRUE(write_output_manifest(dir.string(), {"native"}, error));
  ASSERT_TRUE(write_output_manifest((dir / "native").string(), {"report.json"}, error));
  EXPECT_TRUE(remove_output_tree(dir.string(), {}, error)) << error;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(OutputFolder, AManifestThatIsALinkIsRefused) {
  const fs::path dir = fresh("manifest_link");
  fs::create_directories(dir);
  std::ofstream(dir / "list") << "notes.txt\n";
  std::ofstream(dir / "notes.txt") << "the user's";
  fs::create_symlink(dir / "list", dir / kOutputManifestName);
  std::set<std::string> names;
  std::string error;
  EXPECT_EQ(read_output_manifest(dir.string(), names, error), FolderStatus::kRefused);
  EXPECT_TRUE(names.empty());
  EXPECT_EQ(claim_output_folder(dir.string(), true, {}, error), FolderStatus::kRefused);
  fs::remove_all(dir);
}

TEST(OutputFolder, ATornLastLineListsNothing) {
  const fs::path dir = fresh("torn");
  fs::create_directories(dir);
  std::ofstream(dir / kOutputManifestName) << "frame_00000.png\nframe_0000";
  EXPECT_EQ(manifest_of(dir), (std::set<std::string>{"frame_00000.png"}));
  std::ofstream(dir / kOutputManifestName) << "../escape\n/abs\n.\nok\n";
  EXPECT_EQ(manifest_of(dir), (std::set<std::string>{"ok"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace softplan::run
