#pragma once
// What softplan wrote into a folder is tracked in the run layer (run/output_folder.hpp), shared
// with sweeps; the commands name it from here.

#include "run/output_folder.hpp"

namespace softplan::app {

using run::claim_output_folder;
using run::first_foreign_entry;
using run::first_foreign_path;
using run::FolderStatus;
using run::foreign_message;
using run::read_output_manifest;
using run::remove_output_tree;
using run::write_output_manifest;

}  // namespace softplan::app
