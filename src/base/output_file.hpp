#pragma once
// Output files that never write through a symbolic link (docs/reliability.md, "Output
// integrity"). A new file is created with open(O_CREAT|O_EXCL|O_NOFOLLOW), so whatever is planted
// at its name — a link to a user's file above all — is refused or removed, never followed; a file
// that replaces an earlier one is written to NAME.partial, synced and renamed over NAME, and a
// rename replaces a link at NAME itself, never its target. Every writer of the CLI, the renderer
// and the sweep goes through these functions.

#include <string>
#include <string_view>

namespace softplan {

// The temporary beside a file being replaced: NAME.partial.
inline constexpr const char* kPartialSuffix = ".partial";
// The list of what softplan wrote into a folder, one name a line (run/output_folder.hpp).
inline constexpr const char* kOutputManifestName = ".softplan-outputs";

// Creates `path` as a new, empty regular file open for writing (O_CLOEXEC) and returns its
// descriptor, or -1 with `error` naming the file and the reason. A regular file already at the
// name (a stale temporary of an interrupted write) is unlinked first: only its name goes, so a
// hard link's other names keep their content. A symbolic link, folder, FIFO, device or socket
// there is refused and left as it is.
int create_output_file(const std::string& path, std::string& error);

// Writes all of `bytes` to `fd`; false with `reason` (the OS's) when a write fails.
bool write_all(int fd, std::string_view bytes, std::string& reason);

// Whether a replaced file is synced to the disk before its rename. kDurable: after a power cut
// the name holds the old file or the new one. kProcess: only a crash or kill of the process is
// covered (a power cut may leave an empty file) — for files made again at will, such as PNG
// frames, where a sync per file would cost more than the rendering.
enum class Durability { kDurable, kProcess };

// Makes `partial` (open as `fd`) the file `path`: fsync, close, rename. Closes `fd` whatever
// happens; on failure the temporary is removed and `error` names the file and the reason.
bool commit_output_file(int fd, const std::string& partial, const std::string& path,
                        std::string& error, Durability durability = Durability::kDurable);

// Writes `bytes` to `path` through `path.partial` (create_output_file, write, fsync, rename):
// `path` holds the old content or the new, never a torn file, and a link at either name is never
// followed. False with `error` naming the file and the OS's reason.
bool write_file_atomically(const std::string& path, std::string_view bytes, std::string& error,
                           Durability durability = Durability::kDurable);

// Appends `name` as a line to DIR/.softplan-outputs (created when missing), before the file of
// that name is written, so that a run killed half-way still lists what it left. The manifest is
// opened with O_NOFOLLOW and must be a regular file with one link; one write() per line (O_APPEND)
// keeps concurrent appends whole.
bool record_output(const std::string& dir, const std::string& name, std::string& error);

}  // namespace softplan
