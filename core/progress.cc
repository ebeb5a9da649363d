#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/log.h"

namespace ddvnb {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60) {
    char buffer[16];
    std::snprintf(buffer, sizeof(buffer), "%.1fs", seconds);
    return buffer;
  }
  const int64_t total = static_cast<int64_t>(std::llround(seconds));
  char buffer[32];
  if (total >= 3600)
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld:%02ld", long(total / 3600), long(total / 60 % 60), long(total % 60));
  else
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld", long(total / 60), long(total % 60));
  return buffer;
}

ProgressBar::ProgressBar(std::string label, int64_t total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), interactive_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_draw_(start_ - std::chrono::seconds(1)) {}

ProgressBar::~ProgressBar() {
  if (!finished_ && interactive_) std::fputc('\n', stderr);
}

double ProgressBar::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string ProgressBar::Format(const std::string& label, int64_t done, int64_t total, double seconds,
                                const std::string& unit, const std::string& status, int width) {
  const double rate = seconds > 0 ? done / seconds : 0.0;
  char counts[96];
  if (total > 0) {
    const double eta = rate > 0 ? (total - done) / rate : NAN;
    std::snprintf(counts, sizeof(counts), " %ld/%ld [%s<%s, %.3g %s/s]", long(done), long(total),
                  FormatDuration(seconds).c_str(), FormatDuration(eta).c_str(), rate, unit.c_str());
  } else {
    std::snprintf(counts, sizeof(counts), " %ld [%s, %.3g %s/s]", long(done), FormatDuration(seconds).c_str(), rate,
                  unit.c_str());
  }
  std::string line = label + " ";
  if (total > 0) {
    const double fraction = std::clamp(double(done) / total, 0.0, 1.0);
    char percent[8];
    std::snprintf(percent, sizeof(percent), "%3d%% ", int(fraction * 100));
    line += percent;
    const int bar = std::max(10, width - int(line.size() + std::string(counts).size() + status.size()) - 4);
    const int filled = static_cast<int>(fraction * bar);
    line += "|" + std::string(filled, '#') + std::string(bar - filled, '-') + "|";
  }
  line += counts;
  if (!status.empty()) line += " " + status;
  return line;
}

void ProgressBar::Update(int64_t done, const std::string& status) {
  done_ = done;
  status_ = status;
  if (!interactive_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done != total_) return;
  last_draw_ = now;
  const std::string line = Format(label_, done_, total_, Elapsed(), unit_, status_, 100);
  std::fprintf(stderr, "\r%s\033[K", line.c_str());
  std::fflush(stderr);
}

void ProgressBar::Finish(const std::string& status) {
  if (finished_) return;
  finished_ = true;
  if (!status.empty()) status_ = status;
  const std::string line = Format(label_, done_, total_, Elapsed(), unit_, status_, 100);
  if (interactive_) {
    std::fprintf(stderr, "\r%s\033[K\n", line.c_str());
  } else {
    LogInfo(line);
  }
}

}  // namespace ddvnb
