#pragma once
// What this softplan was built from and with, as report.json's "build" object records it: the
// source revision and the versions of the libraries whose numerics a run depends on, read from
// those libraries' own headers and, for Assimp, from the shared library loaded at run time.

#include <string>
#include <string_view>

namespace softplan::run {

struct BuildFacts {
  std::string revision;  // `git describe --always --dirty` of the source; "unknown" without git
  std::string ompl;      // OMPL_MAJOR/MINOR/PATCH_VERSION (Debian's OMPL_VERSION is empty)
  std::string bullet;    // BT_BULLET_VERSION 324 -> "3.24"
  std::string assimp;    // aiGetVersionMajor/Minor/Patch() of the loaded libassimp
};

[[nodiscard]] BuildFacts build_facts();

// Defined in the build folder's generated source_revision.cpp (cmake/SourceRevision.cmake), the
// one object that is compiled again when the revision changes.
[[nodiscard]] std::string_view source_revision();

}  // namespace softplan::run
