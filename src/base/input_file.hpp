#pragma once
// What every file softplan reads must be before it is read ("input bounds"): a
// regular file (a FIFO would block forever, a device such as /dev/zero never ends, a directory
// is no file) no larger than the limit for its kind. The limits are generous for real inputs
// and overridable through the environment (docs/reliability.md, "Input limits"):
//   kind        default   variable
//   scene       16 MiB    SOFTPLAN_MAX_SCENE_BYTES
//   mesh         2 GiB    SOFTPLAN_MAX_MESH_BYTES      (a 2^28-triangle binary STL is 12.5 GiB;
//                                                      meshes that big are refused anyway)
//   frame log   16 GiB    SOFTPLAN_MAX_FRAME_LOG_BYTES

#include <cstdint>
#include <optional>
#include <string>

namespace softplan {

enum class InputKind { kScene, kMesh, kFrameLog };

// The byte limit for `kind`: the environment variable when it holds a positive integer, else the
// default.
[[nodiscard]] std::uint64_t input_byte_limit(InputKind kind);

// nullopt when `path` names a regular file within the limit; else the sentence to report
// ("is a FIFO, not a regular file", "is 3.1 GB, more than the 16 MiB limit for a scene (set
// SOFTPLAN_MAX_SCENE_BYTES to raise it)", "does not exist").
[[nodiscard]] std::optional<std::string> check_input_file(const std::string& path, InputKind kind);

}  // namespace softplan
