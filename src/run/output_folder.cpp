// What softplan wrote into a folder (output_folder.hpp).

#include "run/output_folder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "base/output_file.hpp"

namespace softplan::run {
namespace {

namespace fs = std::filesystem;

// A manifest lists a run's frames at most: 17 bytes a frame, a million frames fit.
constexpr off_t kMaxManifestBytes = 64LL << 20;
// Softplan's trees are shallow (previous/<backend>/, frames/); deeper is not its own.
constexpr int kMaxDepth = 8;
constexpr const char* kManifestHeader = "# softplan outputs: one name a line\n";

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A manifest line names one entry of its folder, never a path.
bool plain_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

// Adds the complete lines of `text` to `names` (a torn last line, from a kill mid-append, names
// nothing: its file was not yet written).
void parse_manifest(const std::string& text, std::set<std::string>& names) {
  std::size_t from = 0;
  for (std::size_t end = text.find('\n'); end != std::string::npos;
       from = end + 1, end = text.find('\n', from)) {
    std::string line = text.substr(from, end - from);
    if (!line.empty() && line[0] == '#') continue;
    if (plain_name(line)) names.insert(std::move(line));
  }
}

bool owned_name(const std::string& name, const std::set<std::string>& listed,
                const std::vector<std::string>& special) {
  if (listed.count(name) != 0 || name == kOutputManifestName ||
      name == std::string(kOutputManifestName) + kPartialSuffix ||
      std::find(special.begin(), special.end(), name) != special.end())
    return true;
  return ends_with(name, kPartialSuffix) &&
         listed.count(name.substr(0, name.size() - std::string(kPartialSuffix).size())) != 0;
}

// The entries of `dir` in name order (the first foreign one named is then always the same).
std::vector<fs::directory_entry> sorted_entries(const fs::path& dir, std::error_code& ec) {
  std::vector<fs::directory_entry> entries;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    entries.push_back(*it);
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.path().filename() < b.path().filename(); });
  return entries;
}

std::string foreign_below(const fs::path& dir, const std::vector<std::string>& special, int depth) {
  std::set<std::string> listed;
  std::string error;
  if (depth > kMaxDepth || read_output_manifest(dir.string(), listed, error) != FolderStatus::kOk)
    return dir.string();
  if (std::string first = first_foreign_entry(dir.string(), listed, special); !first.empty())
    return first;
  std::error_code ec;
  for (const fs::directory_entry& entry : sorted_entries(dir, ec)) {
    if (entry.symlink_status(ec).type() != fs::file_type::directory) continue;
    if (std::string below = foreign_below(entry.path(), {}, depth + 1); !below.empty())
      return below;
  }
  return ec ? dir.string() : "";
}

// Makes DIR (and its parents); a fresh DIR is listed in its parent's manifest when the parent is
// a softplan folder, so that the parent's next run moves it aside with the rest.
FolderStatus make_folder(const fs::path& dir, std::string& error) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    error = "cannot create output directory `" + dir.string() + "`: " + ec.message();
    return FolderStatus::kFailed;
  }
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  std::set<std::string> listed;
  if (fs::symlink_status(parent / kOutputManifestName, ec).type() != fs::file_type::regular ||
      read_output_manifest(parent.string(), listed, error) != FolderStatus::kOk ||
      listed.count(dir.filename().string()) != 0 ||
      dir.filename().string().find('\n') != std::string::npos)  // a line cannot name it
    return FolderStatus::kOk;
  return record_output(parent.string(), dir.filename().string(), error) ? FolderStatus::kOk
                                                                        : FolderStatus::kFailed;
}

}  // namespace

FolderStatus read_output_manifest(const std::string& dir, std::set<std::string>& names,
                                  std::string& error) {
  const std::string path = (fs::path(dir) / kOutputManifestName).string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0 && errno == ENOENT) return FolderStatus::kOk;
  struct stat info {};
  if (fd < 0 || ::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode) ||
      info.st_size > kMaxManifestBytes) {
    const bool link = fd < 0 && errno == ELOOP;
    const std::string reason = fd < 0 && !link ? std::strerror(errno) : "";
    if (fd >= 0) ::close(fd);
    error = "`" + path + "` " +
            (link              ? "is a symbolic link; softplan never follows one"
             : !reason.empty() ? "cannot be read: " + reason
                               : "is not a manifest softplan wrote");
    return link || reason.empty() ? FolderStatus::kRefused : FolderStatus::kFailed;
  }
  std::string text(static_cast<std::size_t>(info.st_size), '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  ::close(fd);
  if (n < 0) {
    error = "cannot read `" + path + "`: " + std::strerror(errno);
    return FolderStatus::kFailed;
  }
  text.resize(static_cast<std::size_t>(n));
  parse_manifest(text, names);
  return FolderStatus::kOk;
}

bool write_output_manifest(const std::string& dir, const std::set<std::string>& names,
                           std::string& error) {
  std::string text = kManifestHeader;
  for (const std::string& name : names) text += name + "\n";
  return write_file_atomically((fs::path(dir) / kOutputManifestName).string(), text, error);
}

std::string first_foreign_entry(const std::string& dir, const std::set<std::string>& listed,
                                const std::vector<std::string>& special) {
  std::error_code ec;
  for (const fs::directory_entry& entry : sorted_entries(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const fs::file_type type = entry.symlink_status(ec).type();
    const bool plain = type == fs::file_type::regular || type == fs::file_type::directory;
    if (!plain || !owned_name(name, listed, special)) return entry.path().string();
  }
  return ec ? dir : "";
}

std::string first_foreign_path(const std::string& dir, const std::vector<std::string>& special) {
  return foreign_below(fs::path(dir), special, 0);
}

bool remove_output_tree(const std::string& dir, const std::vector<std::string>& special,
                        std::string& error) {
  std::set<std::string> listed;
  if (read_output_manifest(dir, listed, error) != FolderStatus::kOk) return false;
  std::error_code ec;
  for (const fs::directory_entry& entry : sorted_entries(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name == kOutputManifestName || !owned_name(name, listed, special)) continue;
    const fs::file_type type = entry.symlink_status(ec).type();
    if (type == fs::file_type::directory) {
      if (!remove_output_tree(entry.path().string(), {}, error)) return false;
    } else if (type == fs::file_type::regular) {
      fs::remove(entry.path(), ec);
    }
    if (ec) break;
  }
  // The manifest goes last: until then a kill leaves a folder that is still provably softplan's.
  if (!ec) fs::remove(fs::path(dir) / kOutputManifestName, ec);
  if (!ec) fs::remove(dir, ec);  // fails, keeping DIR, if anything was added meanwhile
  if (ec) error = "cannot remove `" + dir + "`: " + ec.message();
  return !ec;
}

std::string foreign_message(const std::string& path) {
  return "`" + path +
         "` was not written by softplan, which never moves, replaces or deletes what it did "
         "not write: move it away, or choose another output folder";
}

FolderStatus claim_output_folder(const std::string& dir, bool chosen,
                                 const std::vector<std::string>& names, std::string& error) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(dir, ec);
  if (!chosen && status.type() == fs::file_type::symlink) {
    error = foreign_message(dir) + " (it is a symbolic link; softplan never writes through one)";
    return FolderStatus::kRefused;
  }
  if (!fs::exists(status) || (chosen && !fs::exists(dir, ec))) {
    const FolderStatus made = make_folder(dir, error);
    if (made != FolderStatus::kOk) return made;
  } else if (!fs::is_directory(dir, ec)) {
    error = "cannot create output directory `" + dir + "`: a file of that name is in the way";
    return FolderStatus::kFailed;
  }
  std::set<std::string> listed;
  const FolderStatus read = read_output_manifest(dir, listed, error);
  if (read != FolderStatus::kOk) return read;
  if (const std::string foreign = first_foreign_entry(dir, listed, {}); !foreign.empty()) {
    error = foreign_message(foreign);
    return FolderStatus::kRefused;
  }
  for (const std::string& name : names) {
    if (listed.count(name) == 0 && !record_output(dir, name, error)) return FolderStatus::kFailed;
  }
  return FolderStatus::kOk;
}

}  // namespace softplan::run
