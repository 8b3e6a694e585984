#pragma once
// Where `softplan bench` finds the shipped data (scenes/): DATADIR/softplan of the prefix the
// running program belongs to (BINDIR/../share/softplan as installed). The build tree mirrors that
// layout (build/share/softplan/scenes links to the source's scenes/), so the same lookup serves
// both and the binary holds no path of the machine that built it.

#include <string>

namespace softplan::bench {

// The folder holding scenes/, derived from this executable's path.
[[nodiscard]] std::string data_directory();

}  // namespace softplan::bench
