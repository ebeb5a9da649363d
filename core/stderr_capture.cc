#include "core/stderr_capture.h"

#include <unistd.h>

#include <iostream>

namespace ddvnb {
namespace {
std::mutex& CaptureMutex() {
  static std::mutex mutex;
  return mutex;
}
}  // namespace

StderrCapture::StderrCapture() : lock_(CaptureMutex()) {
  file_ = std::tmpfile();
  if (!file_) return;  // nothing to capture into: output goes where it went
  std::fflush(stderr);
  std::cerr.flush();
  saved_fd_ = ::dup(2);
  if (saved_fd_ < 0 || ::dup2(::fileno(file_), 2) < 0) {
    if (saved_fd_ >= 0) ::close(saved_fd_);
    saved_fd_ = -1;
  }
}

StderrCapture::~StderrCapture() {
  if (saved_fd_ >= 0) {
    std::fflush(stderr);
    std::cerr.flush();
    ::dup2(saved_fd_, 2);
    ::close(saved_fd_);
  }
  if (file_) std::fclose(file_);
}

std::string StderrCapture::LastLine() const {
  if (!file_ || saved_fd_ < 0) return "";
  std::fflush(stderr);
  std::string text;
  char buffer[4096];
  for (off_t at = 0;; ) {
    const ssize_t n = ::pread(::fileno(file_), buffer, sizeof(buffer), at);
    if (n <= 0) break;
    text.append(buffer, static_cast<size_t>(n));
    at += n;
    if (text.size() > (1u << 20)) text.erase(0, text.size() - (1u << 16));  // only the end matters
  }
  std::string last;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    const size_t first = line.find_first_not_of(" \t\r"), final = line.find_last_not_of(" \t\r");
    if (first != std::string::npos) last = line.substr(first, final - first + 1);
    start = end + 1;
  }
  return last.size() > 160 ? last.substr(0, 157) + "..." : last;
}

}  // namespace ddvnb
