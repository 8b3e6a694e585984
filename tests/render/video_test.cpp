#include "softplan/render/video.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace softplan::render {
namespace {

TEST(Video, WithoutFfmpegOnPathTheMessageSaysWhatToDo) {
  Result<std::string> video = encode_video("/tmp/run/frames", 30.0, "/tmp/run/run.mp4", "");
  ASSERT_FALSE(video.ok());
  const std::string& message = video.diagnostics().front().message;
  EXPECT_NE(message.find("ffmpeg was not found on PATH"), std::string::npos) << message;
  EXPECT_NE(message.find("/tmp/run/frames"), std::string::npos) << message;  // where the PNGs are
  EXPECT_NE(message.find("-framerate 30"), std::string::npos) << message;    // the command by hand
}

TEST(Video, FindOnPathFindsExecutablesOnly) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("softplan_video_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto tool = dir / "mytool";
  const auto plain = dir / "plainfile";
  std::ofstream(tool) << "#!/bin/sh\n";
  std::ofstream(plain) << "data\n";
  std::filesystem::permissions(tool, std::filesystem::perms::owner_all);
  std::filesystem::permissions(plain, std::filesystem::perms::owner_read);
  const std::string list = "/nonexistent:" + dir.string();
  EXPECT_EQ(find_on_path("mytool", list), tool.string());
  EXPECT_FALSE(find_on_path("plainfile", list).has_value());
  EXPECT_FALSE(find_on_path("mytool", "").has_value());
  EXPECT_TRUE(find_on_path("sh", "/usr/bin:/bin").has_value());
  std::filesystem::remove_all(dir);
}

// A stand-in ffmpeg (a shell script) checks the spawn path: the argument vector reaches it and its
// exit status is honoured.
TEST(Video, RunsFfmpegFromPathAndReportsItsFailure) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("softplan_fakeffmpeg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fake = dir / "ffmpeg";
  const auto mp4 = dir / "out dir with spaces.mp4";
  // Writes its arguments into the last one (the output path), or fails when asked to.
  std::ofstream(fake) << "#!/bin/sh\n"
                         "for last; do :; done\n"
                         "[ -e \"$FAKE_FFMPEG_FAIL\" ] && exit 3\n"
                         "echo \"$@\" > \"$last\"\n";
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  Result<std::string> ok = encode_video("/frames", 24.0, mp4.string(), dir.string());
  ASSERT_TRUE(ok.ok()) << ok.diagnostics().front().to_string();
  EXPECT_EQ(ok.value(), mp4.string());
  std::ifstream written(mp4);
  std::string args;
  std::getline(written, args);
  EXPECT_NE(args.find("-framerate 24 -i /frames/frame_%05d.png"), std::string::npos) << args;

  const auto flag = dir / "fail";
  std::ofstream(flag) << "x";
  ::setenv("FAKE_FFMPEG_FAIL", flag.c_str(), 1);
  Result<std::string> failed = encode_video("/frames", 24.0, mp4.string(), dir.string());
  ::unsetenv("FAKE_FFMPEG_FAIL");
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.diagnostics().front().message.find("status 3"), std::string::npos)
      << failed.diagnostics().front().message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace softplan::render
