#pragma once
// Running the built CLI from tests: its path is the SOFTPLAN_CLI compile definition (set by
// softplan_add_test). One shell per call; stdout and stderr are captured together.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace softplan::test_support {

struct CommandResult {
  int exit_code = -1;  // -1: did not exit normally (a signal: a crash is never an exit code)
  std::string output;  // stdout and stderr together
};

inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs a shell command line; `output` is its standard output (redirect stderr in the command).
inline CommandResult run_shell(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.output.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  if (status != -1 && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

// Runs `softplan ARGS`; ARGS must already be shell-quoted where needed.
inline CommandResult run_cli(const std::string& args) {
  return run_shell(shell_quote(SOFTPLAN_CLI) + " " + args + " 2>&1");
}

}  // namespace softplan::test_support
