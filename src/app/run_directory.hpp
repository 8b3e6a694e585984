#pragma once
// The run folder lives in the run layer (run/run_directory.hpp), shared with sweeps; the
// commands name it from here.

#include "run/run_directory.hpp"

namespace softplan::app {

using run::kLockFileName;
using run::kPreviousDirName;
using run::kPreviousMarker;
using run::run_output_names;
using run::RunDirectory;

}  // namespace softplan::app
