#include "app/interrupt_guard.hpp"

#include <csignal>

namespace softplan::app {
namespace {

// A signal handler can reach only objects of static storage duration; this is the process's one
// piece of global state, written only by the handler below: the signal number, 0 for none.
std::atomic<int> g_signal{0};

static_assert(std::atomic<int>::is_always_lock_free, "the handler needs a lock-free flag");

extern "C" void on_signal(int signal) { g_signal.store(signal, std::memory_order_relaxed); }

void install(void (*handler)(int), int flags) {
  struct sigaction action {};
  action.sa_handler = handler;
  action.sa_flags = flags;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_signal.store(0);
  install(on_signal, SA_RESETHAND);
}

InterruptGuard::~InterruptGuard() { install(SIG_DFL, 0); }

const std::atomic<int>* InterruptGuard::flag() const { return &g_signal; }

}  // namespace softplan::app
