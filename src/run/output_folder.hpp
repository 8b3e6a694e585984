#pragma once
// What softplan wrote into a folder, and nothing else, is softplan's to move or delete
// (docs/reliability.md, "Output integrity"). Every folder a command writes holds a manifest,
// DIR/.softplan-outputs, naming the entries softplan created in it, recorded before they are
// written (record_output). A folder softplan made inside one of its own (frames/, view/,
// compare's per-backend folders) has a manifest of its own, so that "softplan's" holds to the
// bottom of a tree. An entry not listed — a user's file, a symbolic link — makes a folder
// foreign: it is refused, never emptied, moved or written into.

#include <set>
#include <string>
#include <vector>

namespace softplan::run {

// How a folder check ended: kRefused is the folder's fault (what it holds; exit 2), kFailed the
// system's (a folder that cannot be made or read; exit 1).
enum class FolderStatus { kOk, kRefused, kFailed };

// The names listed in DIR/.softplan-outputs; a missing manifest lists none. A manifest that is a
// link, not a regular file or too large is refused.
FolderStatus read_output_manifest(const std::string& dir, std::set<std::string>& names,
                                  std::string& error);

// Replaces DIR/.softplan-outputs with `names` (atomically).
bool write_output_manifest(const std::string& dir, const std::set<std::string>& names,
                           std::string& error);

// The first entry of DIR, in name order, that softplan did not write (its path), or "". Softplan's
// are the listed names and their NAME.partial temporaries, the manifest and its temporary, and
// `special` names (the lock, previous/, its marker); a symbolic link never is.
std::string first_foreign_entry(const std::string& dir, const std::set<std::string>& listed,
                                const std::vector<std::string>& special);

// The first path under DIR that softplan did not write: an entry foreign to its folder's
// manifest, or inside a listed folder, to the bottom; "" when DIR holds only softplan's files.
std::string first_foreign_path(const std::string& dir, const std::vector<std::string>& special);

// Removes DIR, which first_foreign_path has found to hold only softplan's files, entry by entry:
// only what a manifest lists (and the `special` names) is removed, so a file added meanwhile
// stays, and so does DIR.
bool remove_output_tree(const std::string& dir, const std::vector<std::string>& special,
                        std::string& error);

// The refusal for a folder that holds `path`, which softplan did not write.
std::string foreign_message(const std::string& path);

// Prepares DIR for a command that writes `names` into it without owning a whole run folder
// (`view`'s RUN_DIR/view, `render --out`, compare's DIR/<backend>): DIR is created when missing
// (and listed in its parent's manifest when the parent is a softplan folder), and refused when it
// holds anything softplan did not write; `names` are recorded in its manifest. `chosen` says the
// user named DIR (a link is then followed); a folder softplan names itself must not be a link.
FolderStatus claim_output_folder(const std::string& dir, bool chosen,
                                 const std::vector<std::string>& names, std::string& error);

}  // namespace softplan::run
