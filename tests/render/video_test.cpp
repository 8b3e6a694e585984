#include "softplan/render/video.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "softplan/render/image.hpp"
#include "support/cli.hpp"

namespace softplan::render {
namespace {

// stdout of `sh -c COMMAND`.
std::string shell_output(const std::string& command) {
  return test_support::run_shell(command).output;
}

TEST(Video, WithoutFfmpegOnPathTheMessageSaysWhatToDo) {
  Result<std::string> video = encode_video("/tmp/run/frames", 30.0, "/tmp/run/run.mp4", "");
  ASSERT_FALSE(video.ok());
  const std::string& message = video.diagnostics().front().message;
  EXPECT_NE(message.find("ffmpeg was not found on PATH"), std::string::npos) << message;
  EXPECT_NE(message.find("/tmp/run/frames"), std::string::npos) << message;  // where the PNGs are
  EXPECT_NE(message.find("-framerate 30"), std::string::npos) << message;    // the command by hand
  // The filter's parentheses are quoted: the command pastes into a shell as it is printed.
  EXPECT_NE(message.find("'pad=ceil(iw/2)*2:ceil(ih/2)*2'"), std::string::npos) << message;
  EXPECT_NE(message.find("cd -- /tmp/run/frames && ffmpeg"), std::string::npos) << message;
}

// The command by hand, pasted into a shell, runs ffmpeg inside a folder whatever its name.
TEST(Video, TheCommandByHandQuotesAnyFolderName) {
  const std::string folder = "/tmp/100%done/-x $HOME 'q'\nnew";
  Result<std::string> video = encode_video(folder, 30.0, "/tmp/o.mp4", "");
  ASSERT_FALSE(video.ok());
  const std::string& message = video.diagnostics().front().message;
  const std::string command = message.substr(message.find("or run: ") + 8);
  const std::string cd = command.substr(0, command.find(" && "));
  EXPECT_EQ(shell_output("printf '%s' " + cd.substr(std::string("cd -- ").size())), folder)
      << command;
}

TEST(Video, ShellCommandsReadBackAsTheirWords) {
  const std::vector<std::string> words = {
      "printf", "[%s]\\n", "plain", "two words", "it's", "pad=ceil(iw/2)*2", "$HOME", "", "a\"b"};
  EXPECT_EQ(shell_output(shell_command(words)),
            "[plain]\n[two words]\n[it's]\n[pad=ceil(iw/2)*2]\n[$HOME]\n[]\n[a\"b]\n");
  EXPECT_EQ(shell_command({"ffmpeg", "-i", "/runs/x/frame_%05d.png"}),
            "ffmpeg -i /runs/x/frame_%05d.png");
}

// The real encoder (Debian's ffmpeg, installed by scripts/install-deps.sh): 12 frames of an odd
// size at 24 fps give an MP4 that ffprobe reads as 12 frames of the padded, even size, 0.5 s long.
TEST(Video, RealFfmpegEncodesEveryFrame) {
  ASSERT_TRUE(find_on_path("ffmpeg", std::getenv("PATH")).has_value())
      << "ffmpeg is not installed (scripts/install-deps.sh installs it)";
  const auto dir = std::filesystem::temp_directory_path() /
                   ("softplan_realffmpeg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "frames");
  for (int f = 0; f < 12; ++f) {
    Image image;
    image.width = 65;
    image.height = 49;
    image.rgba.assign(static_cast<std::size_t>(image.width * image.height * 4), 255);
    for (int y = 0; y < image.height; ++y)  // a bar that moves: frames differ
      image.rgba[(static_cast<std::size_t>(y) * image.width + f * 5) * 4] = 0;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    ASSERT_TRUE(write_png((dir / "frames" / name).string(), image).ok());
  }
  const auto mp4 = dir / "run with spaces.mp4";
  Result<std::string> video = encode_video((dir / "frames").string(), 24.0, mp4.string());
  ASSERT_TRUE(video.ok()) << video.diagnostics().front().to_string();
  const std::string probe = shell_output(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height,codec_name:format=duration -of default=nw=1 " +
      shell_command({mp4.string()}));
  std::map<std::string, std::string> fields;
  std::size_t start = 0;
  while (start < probe.size()) {
    const std::size_t end = probe.find('\n', start);
    const std::string line = probe.substr(start, end - start);
    if (const std::size_t eq = line.find('='); eq != std::string::npos)
      fields[line.substr(0, eq)] = line.substr(eq + 1);
    start = end == std::string::npos ? probe.size() : end + 1;
  }
  EXPECT_EQ(fields["codec_name"], "h264") << probe;
  EXPECT_EQ(fields["nb_read_frames"], "12") << probe;
  EXPECT_EQ(fields["width"], "66") << probe;
  EXPECT_EQ(fields["height"], "50") << probe;
  EXPECT_NEAR(std::stod(fields["duration"].empty() ? "0" : fields["duration"]), 0.5, 0.05) << probe;
  std::filesystem::remove_all(dir);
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
  // ffmpeg runs inside the frames folder and reads a pattern of file names only: no character of
  // the folder's name reaches image2. The MP4 goes to the temporary softplan made (descriptor 3).
  const auto frames = dir / "100%done -x";
  std::filesystem::create_directories(frames);
  Result<std::string> ok = encode_video(frames.string(), 24.0, mp4.string(), dir.string());
  ASSERT_TRUE(ok.ok()) << ok.diagnostics().front().to_string();
  EXPECT_EQ(ok.value(), mp4.string());
  std::ifstream written(mp4);
  std::string args;
  std::getline(written, args);
  EXPECT_NE(args.find("-framerate 24 -f image2 -i frame_%05d.png"), std::string::npos) << args;
  EXPECT_NE(args.find("-f mp4 /dev/fd/3"), std::string::npos) << args;
  EXPECT_FALSE(std::filesystem::exists(mp4.string() + ".partial"));

  const auto flag = dir / "fail";
  std::ofstream(flag) << "x";
  ::setenv("FAKE_FFMPEG_FAIL", flag.c_str(), 1);
  Result<std::string> failed = encode_video(frames.string(), 24.0, mp4.string(), dir.string());
  ::unsetenv("FAKE_FFMPEG_FAIL");
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.diagnostics().front().message.find("status 3"), std::string::npos)
      << failed.diagnostics().front().message;
  // A failed encoding leaves the earlier video and no temporary.
  std::ifstream kept(mp4);
  std::getline(kept, args);
  EXPECT_NE(args.find("-framerate 24"), std::string::npos) << args;
  EXPECT_FALSE(std::filesystem::exists(mp4.string() + ".partial"));
  std::filesystem::remove_all(dir);
}

// Issue item 7: the video never lands in a link's target. A link at the MP4's name is replaced
// by the video; one at its temporary's name refuses the encoding; the target keeps its bytes.
TEST(Video, NeverWritesThroughALink) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("softplan_videolink_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "frames");
  const auto fake = dir / "ffmpeg";
  std::ofstream(fake) << "#!/bin/sh\nfor last; do :; done\necho video > \"$last\"\n";
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  const auto target = dir / "target";
  std::ofstream(target) << "precious\n";
  const auto mp4 = dir / "run.mp4";
  std::filesystem::create_symlink(target, mp4);
  Result<std::string> ok =
      encode_video((dir / "frames").string(), 24.0, mp4.string(), dir.string());
  ASSERT_TRUE(ok.ok()) << ok.diagnostics().front().to_string();
  EXPECT_FALSE(std::filesystem::is_symlink(mp4));
  EXPECT_EQ(shell_output("cat " + shell_command({mp4.string()})), "video\n");
  EXPECT_EQ(shell_output("cat " + shell_command({target.string()})), "precious\n");
  std::filesystem::create_symlink(target, mp4.string() + ".partial");
  Result<std::string> refused =
      encode_video((dir / "frames").string(), 24.0, mp4.string(), dir.string());
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.diagnostics().front().message.find("symbolic link"), std::string::npos)
      << refused.diagnostics().front().message;
  EXPECT_EQ(shell_output("cat " + shell_command({target.string()})), "precious\n");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace softplan::render
