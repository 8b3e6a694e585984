#pragma once
// Running a shell command line (sbatch, the benchmarks' browser and sub-commands),
// and quoting words for one.

#include <string>

namespace softplan::sweep {

// `text` as one word of a POSIX shell command line (single-quoted, a quote written '\'').
std::string shell_quoted(const std::string& text);

// The absolute path of the running program (/proc/self/exe; "softplan" if it cannot be read).
std::string this_executable();

struct ShellResult {
  int exit_code = -1;  // -1: the shell could not start, or the command died of a signal
  std::string output;  // its standard output (redirect stderr in the command to keep it)
};

// Runs `command` with /bin/sh and waits for it.
ShellResult run_shell(const std::string& command);

}  // namespace softplan::sweep
