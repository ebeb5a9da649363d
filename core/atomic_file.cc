#include "core/atomic_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace ddvnb {
namespace fs = std::filesystem;

void WriteAtomically(const std::string& path, const std::function<void(const std::string&)>& write_to) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error(Cat(path, ": cannot create folder ", target.parent_path().string(), " (", ec.message(), ")"));
  }
  // Hidden, unique per process, and ending in the target's extension.
  const fs::path temporary = target.parent_path() / Cat(".", target.stem().string(), ".tmp", ::getpid(),
                                                        target.extension().string());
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

void WriteFolderAtomically(const std::string& path, const std::string& marker,
                           const std::function<void(const std::string&)>& write_to) {
  fs::path target = fs::absolute(path).lexically_normal();
  if (!target.has_filename()) target = target.parent_path();  // "out/ds/" and "out/ds/." are "out/ds"
  if (target == target.root_path()) throw Error(Cat(path, ": not an output folder"));
  std::error_code ec;
  if (fs::exists(target)) {
    if (!fs::is_directory(target)) throw Error(Cat(path, ": exists and is not a folder"));
    if (!fs::is_empty(target) && !fs::exists(target / marker))
      throw Error(Cat(path, ": not empty and holds no ", marker, ", so not an earlier output of this kind; give a new "
                      "folder (it is never deleted)"));
  }
  const fs::path temporary = target.parent_path() / Cat(".", target.filename().string(), ".tmp", ::getpid());
  fs::remove_all(temporary, ec);  // left by a killed run whose process id this one has
  fs::create_directories(temporary, ec);
  if (ec) throw Error(Cat(path, ": cannot create folder ", temporary.string(), " (", ec.message(), ")"));
  try {
    write_to(temporary.string());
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
