#pragma once
// Internal to src/plan: OMPL's log output. Include only from a translation unit that includes
// OMPL.
//
// OMPL has one process-wide output handler and log level (ompl/util/Console.h). A run that
// changed either would change what runs in other threads log, so both are set once per process,
// at the first use of OMPL here (std::call_once), and never again: warnings and errors go to
// stderr as OMPL's own handler prints them, except on a thread inside a QuietOmpl scope. That
// scope belongs to the calling thread alone (a thread_local depth), so code that expects OMPL to
// complain (the cache loading a damaged file says so itself, located) silences only its own
// thread, and only while it runs.

#include <ompl/util/Console.h>

#include <mutex>
#include <string>

namespace softplan::detail {

class OmplStderrHandler final : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* filename,
           int line) override {
    if (quiet_depth() == 0) stderr_.log(text, level, filename, line);
  }
  // QuietOmpl scopes open on the calling thread.
  static int& quiet_depth() {
    thread_local int depth = 0;
    return depth;
  }

 private:
  ompl::msg::OutputHandlerSTD stderr_;
};

// Idempotent and thread-safe; every OMPL entry point of src/plan calls it first.
inline void setup_ompl_logging() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Never destroyed: OMPL keeps the pointer in its own static, which may log while the
    // process's statics are destroyed, after a handler with static storage would be gone.
    static auto* const handler = new OmplStderrHandler();
    ompl::msg::useOutputHandler(handler);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  });
}

// OMPL prints nothing from this thread while one is alive (other threads log as before).
class QuietOmpl {
 public:
  QuietOmpl() {
    setup_ompl_logging();
    ++OmplStderrHandler::quiet_depth();
  }
  ~QuietOmpl() { --OmplStderrHandler::quiet_depth(); }
  QuietOmpl(const QuietOmpl&) = delete;
  QuietOmpl& operator=(const QuietOmpl&) = delete;
};

}  // namespace softplan::detail
