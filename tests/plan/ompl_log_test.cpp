// OMPL's log output (src/plan/ompl_log.hpp) is set up once per process, and a QuietOmpl scope
// silences only its own thread: what one run does cannot change what another thread's run logs.

#include "plan/ompl_log.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>

namespace softplan {
namespace {

TEST(OmplLog, QuietSilencesOnlyItsOwnThread) {
  detail::setup_ompl_logging();
  std::atomic<int> stage{0};
  testing::internal::CaptureStderr();
  std::thread quiet_thread([&stage] {
    {
      const detail::QuietOmpl quiet;
      OMPL_WARN("softplan-test: inside the quiet scope");
      stage.store(1);
      while (stage.load() < 2) {
      }
      OMPL_ERROR("softplan-test: still inside the quiet scope");
    }
    OMPL_WARN("softplan-test: after the quiet scope");
  });
  while (stage.load() < 1) {
  }
  OMPL_WARN("softplan-test: another thread while the scope is open");
  stage.store(2);
  quiet_thread.join();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.find("inside the quiet scope"), std::string::npos) << err;
  EXPECT_NE(err.find("another thread while the scope is open"), std::string::npos) << err;
  EXPECT_NE(err.find("after the quiet scope"), std::string::npos) << err;
}

// The process-wide level is set once and no scope changes it.
TEST(OmplLog, TheLevelStaysWhereSetupPutIt) {
  detail::setup_ompl_logging();
  EXPECT_EQ(ompl::msg::getLogLevel(), ompl::msg::LOG_WARN);
  {
    const detail::QuietOmpl quiet;
    EXPECT_EQ(ompl::msg::getLogLevel(), ompl::msg::LOG_WARN);
  }
  detail::setup_ompl_logging();
  EXPECT_EQ(ompl::msg::getLogLevel(), ompl::msg::LOG_WARN);
}

}  // namespace
}  // namespace softplan
