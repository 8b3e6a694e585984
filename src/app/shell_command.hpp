#pragma once
// Shell command lines are run by the sweep layer (sweep/shell_command.hpp), which submits Slurm
// jobs; the benchmarks name them from here.

#include "sweep/shell_command.hpp"

namespace softplan::app {

using sweep::run_shell;
using sweep::shell_quoted;
using sweep::ShellResult;
using sweep::this_executable;

}  // namespace softplan::app
