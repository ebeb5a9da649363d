#pragma once
// A progress bar on stderr with count, rate and ETA, redrawn at most 10 times a second. When stderr is not a
// terminal (CI, logs) it draws nothing and logs one summary line at Finish().
#include <chrono>
#include <cstdint>
#include <string>

namespace ddvnb {

class ProgressBar {
 public:
  // `total` <= 0 means unknown (no ETA).
  ProgressBar(std::string label, int64_t total, std::string unit = "it");
  ~ProgressBar();
  // `done` items so far; `status` is shown after the bar (e.g. "loss 0.123").
  void Update(int64_t done, const std::string& status = "");
  void Increment(const std::string& status = "") { Update(done_ + 1, status); }
  void Finish(const std::string& status = "");

  // The line drawn for `done` of `total` after `seconds`, `width` columns wide (for tests).
  static std::string Format(const std::string& label, int64_t done, int64_t total, double seconds,
                            const std::string& unit, const std::string& status, int width);

 private:
  double Elapsed() const;
  std::string label_, unit_, status_;
  int64_t total_ = 0, done_ = 0;
  bool interactive_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

// "1:02:03", "4:05" or "7.2s".
std::string FormatDuration(double seconds);

}  // namespace ddvnb
