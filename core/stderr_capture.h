#pragma once
// Third-party libraries (FFmpeg, GStreamer) print their complaints on the process's stderr, so that an error a
// user gets would be several lines. Around such a call, their output is captured instead, and what matters of it
// goes into the one-line error.
#include <cstdio>
#include <mutex>
#include <string>

namespace ddvnb {

// While it lives, file descriptor 2 goes to a temporary file; the destructor restores it. One capture at a time
// in a process (others wait): fd 2 is the process's, not a thread's.
class StderrCapture {
 public:
  StderrCapture();
  ~StderrCapture();
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  // The last non-blank line captured so far, trimmed to at most 160 characters ("" when none).
  std::string LastLine() const;

 private:
  std::unique_lock<std::mutex> lock_;
  std::FILE* file_ = nullptr;
  int saved_fd_ = -1;
};

}  // namespace ddvnb
