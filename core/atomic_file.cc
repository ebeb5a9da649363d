#include "core/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace ddvnb {
namespace fs = std::filesystem;
namespace {

// Temporaries are named "." + stem + ".tmp" + process id + suffix beside their target.
fs::path TemporaryFor(const fs::path& target, const std::string& stem, const std::string& suffix) {
  return target.parent_path() / Cat(".", stem, ".tmp", ::getpid(), suffix);
}

// Removes the temporaries of `target` that runs which are gone left behind (killed before they could): only those
// of this stem and suffix, and only where no process of that id runs (one that does may be writing it now).
void RemoveStaleTemporaries(const fs::path& target, const std::string& stem, const std::string& suffix) {
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = Cat(".", stem, ".tmp");
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) stale.push_back(it->path());
  }
  for (const fs::path& path : stale) fs::remove_all(path, ec);
}

// Whether `target` lies inside a temporary folder of this process (WriteFolderAtomically's): one it made itself,
// where nothing is stale, and where scanning the folder at every file written would cost a run of N files N^2.
bool InsideOwnTemporary(const fs::path& target) {
  const std::string own = Cat(".tmp", ::getpid());
  for (const fs::path& part : target.parent_path()) {
    const std::string name = part.string();
    if (name.size() > own.size() && name.front() == '.' &&
        name.compare(name.size() - own.size(), own.size(), own) == 0)
      return true;
  }
  return false;
}

// The regular files below `folder`, as paths relative to it, sorted.
std::vector<std::string> FilesBelow(const fs::path& folder) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (!entry.is_directory()) files.push_back(entry.path().lexically_relative(folder).generic_string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string MarkerText(const std::string& command, const std::vector<std::string>& files) {
  std::string text = Cat("# written last by ddvnb: this folder is a finished output of ", command,
                         "; a later run replaces it only while it holds these files alone\ncommand ", command, "\n");
  for (const std::string& file : files) text += "file " + file + "\n";
  return text;
}

// Throws unless `target` (an existing, non-empty folder) is a finished output of `command` holding only the files
// its marker lists.
void CheckReplaceable(const fs::path& target, const std::string& path, const std::string& command) {
  const std::string refused = " (it is never deleted: give a new folder, or move it away)";
  const fs::path marker = target / kOutputMarker;
  if (!fs::is_regular_file(marker))
    throw Error(Cat(path, ": not empty and not an output of ", command, " (no ", kOutputMarker, ")", refused));
  std::istringstream in(ReadFile(marker.string()));
  std::string written_by;
  std::set<std::string> written;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("command ", 0) == 0) written_by = line.substr(8);
    if (line.rfind("file ", 0) == 0) written.insert(line.substr(5));
  }
  if (written_by != command)
    throw Error(Cat(path, ": an output of ", written_by.empty() ? "an unknown command" : written_by, ", not of ",
                    command, refused));
  for (const std::string& file : FilesBelow(target))
    if (file != kOutputMarker && !written.count(file))
      throw Error(Cat(path, ": holds ", file, ", which ", command, " did not write", refused));
}

}  // namespace

void WriteAtomically(const std::string& path, const std::function<void(const std::string&)>& write_to) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error(Cat(path, ": cannot create folder ", target.parent_path().string(), " (", ec.message(), ")"));
  }
  // Hidden, unique per process, and ending in the target's extension.
  const std::string stem = target.stem().string(), extension = target.extension().string();
  if (!InsideOwnTemporary(target)) RemoveStaleTemporaries(target, stem, extension);
  const fs::path temporary = TemporaryFor(target, stem, extension);
  try {
    write_to(temporary.string());
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw Error(Cat(path, ": cannot write (rename failed: ", ec.message(), ")"));
  }
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  WriteAtomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw Error(Cat(path, ": cannot write"));
  });
}

void WriteFolderAtomically(const std::string& path, const std::string& command,
                           const std::function<void(const std::string&)>& write_to) {
  fs::path target = fs::absolute(path).lexically_normal();
  if (!target.has_filename()) target = target.parent_path();  // "out/ds/" and "out/ds/." are "out/ds"
  if (target == target.root_path()) throw Error(Cat(path, ": not an output folder"));
  std::error_code ec;
  if (fs::exists(target)) {
    if (!fs::is_directory(target)) throw Error(Cat(path, ": exists and is not a folder"));
    if (!fs::is_empty(target)) CheckReplaceable(target, path, command);
  }
  const std::string name = target.filename().string();
  RemoveStaleTemporaries(target, name, "");
  const fs::path temporary = TemporaryFor(target, name, "");
  fs::remove_all(temporary, ec);  // left by a killed run whose process id this one has
  fs::create_directories(temporary, ec);
  if (ec) throw Error(Cat(path, ": cannot create folder ", temporary.string(), " (", ec.message(), ")"));
  try {
    write_to(temporary.string());
    WriteFileAtomically((temporary / kOutputMarker).string(), MarkerText(command, FilesBelow(temporary)));
  } catch (...) {
    fs::remove_all(temporary, ec);
    throw;
  }
  // The earlier output goes only once the new one is complete.
  fs::remove_all(target, ec);
  if (!ec) fs::rename(temporary, target, ec);
  if (ec) throw Error(Cat(path, ": cannot replace it with ", temporary.string(), " (", ec.message(), ")"));
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Cat(path, ": cannot open for reading"));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace ddvnb
