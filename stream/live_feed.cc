#include "stream/live_feed.h"

#include <cmath>
#include <filesystem>

#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/interrupt.h"
#include "core/video_input.h"

namespace ddvnb {
namespace fs = std::filesystem;

std::string LiveFeedSummary::BriefReport() const {
  return Cat("live feed: ", arrived, " frames arrived (", Fps(), " fps), ", taken, " tracked, ", dropped,
             " dropped");
}

LiveFeed::LiveFeed(const std::string& camera, const FramePreparer& preparer) : source_(camera), preparer_(preparer) {
  auto capture = std::make_shared<cv::VideoCapture>(OpenCamera(camera));
  thread_ = std::thread([this, capture] {
    Capture([capture](cv::Mat& raw, int) { return capture->read(raw); }, std::nullopt);
  });
}

LiveFeed::LiveFeed(const std::string& recording, const FramePreparer& preparer, std::vector<double> timestamps_s,
                   const std::string& timestamps_from, double fps)
    : source_(recording), preparer_(preparer) {
  std::shared_ptr<cv::VideoCapture> video;
  if (!fs::is_directory(recording)) video = std::make_shared<cv::VideoCapture>(OpenVideoFile(recording));
  Replay replay{std::move(timestamps_s), timestamps_from, 0.0};
  if (replay.timestamps_s.empty()) {
    replay.fps = fps > 0 || !video ? fps : video->get(cv::CAP_PROP_FPS);
    replay.timestamps_from = fps > 0 || !video ? std::string("--fps") : Cat(recording, "'s frame rate");
    if (!(replay.fps > 0) || !std::isfinite(replay.fps))
      throw Error(Cat(replay.timestamps_from, ": no frame rate to replay ", recording, " at (got ", replay.fps,
                      "): give --fps or --timestamps"));
  }
  if (video) {
    thread_ = std::thread([this, video, replay] {
      Capture([video](cv::Mat& raw, int) { return video->read(raw); }, replay);
    });
    return;
  }
  const std::vector<std::string> files = ListFrames(recording);
  thread_ = std::thread([this, files, replay] {
    Capture(
        [&files](cv::Mat& raw, int k) {
          if (k >= static_cast<int>(files.size())) return false;
          raw = ReadColorImage(files[k]);
          return true;
        },
        replay);
  });
}

LiveFeed::~LiveFeed() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

template <typename Read>
void LiveFeed::Capture(Read read, const std::optional<Replay>& replay) {
  Clock::time_point start;  // a replay's first frame's arrival, which the others' times count from
  try {
    for (int k = 0;; ++k) {
      cv::Mat raw;
      const bool more = read(raw, k);  // a camera's read waits for its next frame
      if (replay && replay->fps == 0) {  // as many frames as timestamps
        const int stamps = static_cast<int>(replay->timestamps_s.size());
        if (more ? k >= stamps : k != stamps)
          throw Error(Cat(replay->timestamps_from, ": ", stamps, " timestamps for ", more ? "more than " : "", k,
                          " frames of ", source_));
      }
      if (!more) break;
      const double timestamp_s = replay ? replay->TimestampS(k) : 0.0;
      Clock::time_point arrived = Clock::now();
      if (k == 0) start = arrived;
      if (replay && k > 0) {  // frame k is not there before its time (decoded beforehand, as a camera's is)
        const Clock::time_point due =
            start + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(timestamp_s - replay->TimestampS(0)));
        std::unique_lock<std::mutex> lock(mutex_);
        if (changed_.wait_until(lock, due, [&] { return stop_; })) break;
        arrived = std::max(due, Clock::now());
      }
      Arrival frame;
      frame.arrived = arrived;
      frame.frame = preparer_.Prepare(raw, Cat(source_, " frame ", k));
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) break;
      if (k == 0) first_arrival_ = arrived;
      last_arrival_ = arrived;
      frame.timestamp_s = replay ? timestamp_s : std::chrono::duration<double>(arrived - first_arrival_).count();
      frames_.emplace(k, std::move(frame));
      arrived_ = k + 1;
      changed_.notify_all();
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ended_ = true;
  changed_.notify_all();
}

double LiveFeed::Replay::TimestampS(int k) const { return fps > 0 ? k / fps : timestamps_s[k]; }

std::optional<int> LiveFeed::Newest(int last) {
  std::unique_lock<std::mutex> lock(mutex_);
  // In slices, so that Ctrl-C ends a wait for a camera that has stopped sending.
  while (!error_ && arrived_ - 1 <= last && !ended_ && !Interrupted())
    changed_.wait_for(lock, std::chrono::milliseconds(100));
  if (error_) std::rethrow_exception(error_);
  if (arrived_ - 1 <= last) return std::nullopt;
  const int newest = arrived_ - 1;
  for (auto it = frames_.upper_bound(last); it != frames_.end() && it->first < newest;) {
    it = frames_.erase(it);
    ++dropped_;
  }
  ++taken_;
  return newest;
}

void LiveFeed::Release(int index) {
  std::lock_guard<std::mutex> lock(mutex_);
  frames_.erase(frames_.begin(), frames_.upper_bound(index));
}

const LiveFeed::Arrival& LiveFeed::At(int index) const {
  const auto it = frames_.find(index);
  if (it == frames_.end())
    throw Error(Cat(source_, ": frame ", index, index < arrived_ ? " is no longer held" : " has not arrived"));
  return it->second;
}

LiveFeed::Clock::time_point LiveFeed::Arrived(int index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return At(index).arrived;
}

double LiveFeed::Timestamp(int index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return At(index).timestamp_s;
}

bool LiveFeed::Has(int index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_.count(index) > 0;
}

cv::Mat3b LiveFeed::Frame(int index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return At(index).frame;
}

int LiveFeed::Count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return arrived_;
}

LiveFeedSummary LiveFeed::Summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  LiveFeedSummary summary;
  summary.arrived = arrived_;
  summary.taken = taken_;
  summary.dropped = dropped_;
  summary.seconds = arrived_ > 0 ? std::chrono::duration<double>(last_arrival_ - first_arrival_).count() : 0;
  return summary;
}

}  // namespace ddvnb
