#pragma once
// SIGINT and SIGTERM as a flag the run polls (RunContext::set_interrupt), so that an interrupted
// run stops at its next step and still writes a complete report. Installed for the guard's
// lifetime. The handler is one-shot (SA_RESETHAND): a second signal gets the default action, so
// a process that does not stop can still be killed from the keyboard.

#include <atomic>

namespace softplan::app {

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // The number of the signal that arrived (SIGINT or SIGTERM), 0 until one does.
  [[nodiscard]] const std::atomic<int>* flag() const;
};

}  // namespace softplan::app
