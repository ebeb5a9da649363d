#include "core/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ddvnb {
namespace fs = std::filesystem;

FolderLock::FolderLock(const std::string& folder, const std::string& who) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw Error(Cat(folder, ": cannot create folder (", ec.message(), ")"));
  const std::string path = (fs::path(folder) / ".ddvnb.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(Cat(path, ": cannot open (", std::strerror(errno), ")"));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) throw Error(Cat(path, ": cannot lock (", std::strerror(error), ")"));
    std::string holder = ReadFile(path);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    throw Error(Cat(folder, ": another ", who, " is writing here (", holder.empty() ? "pid unknown" : holder,
                    "); wait for it to end or choose another folder"));
  }
  // Who holds it, for the message above; the lock, not this text, is what excludes.
  const std::string holder = Cat("pid ", ::getpid(), "\n");
  if (::ftruncate(fd_, 0) != 0 || ::write(fd_, holder.data(), holder.size()) != static_cast<ssize_t>(holder.size())) {
    const int error = errno;
    ::close(fd_);
    throw Error(Cat(path, ": cannot write (", std::strerror(error), ")"));
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the lock
}

}  // namespace ddvnb
