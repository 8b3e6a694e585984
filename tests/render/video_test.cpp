#include "softplan/render/video.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace softplan::render
