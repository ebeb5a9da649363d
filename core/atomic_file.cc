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

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Cat(path, ": cannot open for reading"));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace ddvnb
