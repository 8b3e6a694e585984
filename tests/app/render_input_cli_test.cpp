// `softplan render RUN_DIR` with a frames.bin that is no frame log: a FIFO, a link to
// /dev/zero or /dev/urandom, a folder, a file over SOFTPLAN_MAX_FRAME_LOG_BYTES. Each is exit 2
// with a message naming the file, within seconds (never blocking on the FIFO, never reading the
// endless device), and nothing is written.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "support/cli.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using test_support::shell_quote;

struct TimedRun {
  int exit_code = -1;  // 124: `timeout` had to stop it
  std::string output;
  double seconds = 0.0;
};

// Runs `[ENV] softplan ARGS` under `timeout 60`, so that a hang fails the test rather than the
// suite.
TimedRun run_render(const std::string& args, const std::string& env = "") {
  const std::string command =
      env + " timeout 60 " + shell_quote(SOFTPLAN_CLI) + " " + args + " 2>&1 </dev/null";
  TimedRun run;
  const auto start = std::chrono::steady_clock::now();
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (status != -1 && WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  return run;
}

class RenderInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("softplan_render_input_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "run");
    out_ = dir_ / "out";
  }
  void TearDown() override { fs::remove_all(dir_); }

  [[nodiscard]] fs::path log() const { return dir_ / "run" / "frames.bin"; }
  // `softplan render DIR/run --scene <a good scene> --out DIR/out`: the scene is never reached.
  [[nodiscard]] TimedRun render(const std::string& env = "") const {
    const std::string scene =
        std::string(SOFTPLAN_SOURCE_DIR) + "/tests/reliability/cases/short_drop.yaml";
    return run_render("render " + shell_quote((dir_ / "run").string()) + " --scene " +
                          shell_quote(scene) + " --out " + shell_quote(out_.string()),
                      env);
  }
  void expect_refused(const TimedRun& r, const std::string& reason) const {
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_LT(r.seconds, 10.0) << r.output;
    EXPECT_NE(r.output.find(log().string() + ": error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out_)) << "render wrote " << out_;
  }

  fs::path dir_;
  fs::path out_;
};

TEST_F(RenderInput, AFifoIsRefusedWithoutBlocking) {
  ASSERT_EQ(::mkfifo(log().c_str(), 0600), 0) << std::strerror(errno);
  expect_refused(render(), "the frame log is a FIFO, not a regular file");
}

TEST_F(RenderInput, ALinkToAnEndlessDeviceIsRefused) {
  for (const char* device : {"/dev/zero", "/dev/urandom"}) {
    if (!fs::exists(device)) continue;
    fs::remove(log());
    fs::create_symlink(device, log());
    SCOPED_TRACE(device);
    expect_refused(render(), "the frame log is a character device, not a regular file");
  }
}

TEST_F(RenderInput, AFolderNamedFramesBinIsRefused) {
  fs::create_directory(log());
  expect_refused(render(), "the frame log is a directory, not a regular file");
}

TEST_F(RenderInput, AFileOverTheLimitIsRefused) {
  fs::copy_file(
      std::string(SOFTPLAN_SOURCE_DIR) + "/tests/reliability/cases/frame_logs/tetra/frames.bin",
      log());
  expect_refused(render("SOFTPLAN_MAX_FRAME_LOG_BYTES=64"),
                 "more than the 64 bytes limit for a frame log (set SOFTPLAN_MAX_FRAME_LOG_BYTES");
}

TEST_F(RenderInput, ADeviceGivenAsTheRunFolderIsRefused) {
  const TimedRun r = run_render("render /dev/zero --out " + shell_quote(out_.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_LT(r.seconds, 10.0);
  EXPECT_NE(r.output.find("/dev/zero: error: is a character device, not a run folder"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out_));
}

}  // namespace
}  // namespace softplan
