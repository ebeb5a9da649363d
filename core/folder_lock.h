#pragma once
// One writer per output folder: two runs training into the same --out would interleave their checkpoints and logs,
// and a resumed run would continue from whichever wrote last.
#include <string>

namespace ddvnb {

// Holds an exclusive advisory lock (flock) on FOLDER/.ddvnb.lock for its lifetime, creating FOLDER. The kernel
// drops the lock when the process ends however it ends, so a killed run never leaves the folder locked.
class FolderLock {
 public:
  // Throws Error("FOLDER: another WHO is writing here (pid N) ...") when another process (or another FolderLock of
  // this one) holds the folder, and Error naming the folder when it cannot be created.
  FolderLock(const std::string& folder, const std::string& who);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace ddvnb
