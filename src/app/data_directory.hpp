#pragma once
// Where the CLI finds the shipped data (scenes/): DATADIR/softplan of the prefix the running
// program belongs to (BINDIR/../share/softplan as installed). The build tree mirrors that layout
// (build/share/softplan/scenes links to the source's scenes/), so the same lookup serves both
// and the binary holds no path of the machine that built it.

#include <string>

namespace softplan::app {

// The folder holding scenes/, derived from this executable's path.
[[nodiscard]] std::string data_directory();

}  // namespace softplan::app

// The benchmarks (bench_*.cpp, compiled with this header forced in) still spell the data folder
// by the name it had when it was the source folder; they should call data_directory() instead.
#define SOFTPLAN_SOURCE_DIR (::softplan::app::data_directory())
