#pragma once
// A run folder's files are written in the run layer (run/run_outputs.hpp), shared with sweeps;
// the commands name them from here.

#include "run/run_outputs.hpp"

namespace softplan::app {

using run::ensure_directory;
using run::kReportFileName;
using run::kTrajectoryFileName;
using run::run_into_directory;
using run::TrajectoryFile;
using run::write_text_file;

}  // namespace softplan::app
