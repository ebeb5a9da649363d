#pragma once
// A live feed: the frames of a camera (a V4L2 device, a camera index, a GStreamer pipeline: core/video_input.h), or
// of a recording replayed at its timestamps as a stand-in for one, captured on a thread of their own and prepared
// for the nets (core/frame_preparation.h) as they arrive. The tracker takes the newest frame each time it is ready
// for one; the frames it had no time for are dropped (counted), so it never falls behind the video by more than
// the frame it is working on, and a frame is held only until it has been tracked (Release).
#include <chrono>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/frame_preparation.h"
#include "core/frame_store.h"

namespace ddvnb {

struct LiveFeedSummary {
  int arrived = 0, taken = 0, dropped = 0;
  double seconds = 0;  // from the first frame's arrival to the last's
  double Fps() const { return arrived > 1 && seconds > 0 ? (arrived - 1) / seconds : 0; }
  std::string BriefReport() const;
};

class LiveFeed : public FrameStore {
 public:
  using Clock = std::chrono::steady_clock;
  // A camera (IsCameraSource); its frames' timestamps are seconds since its first frame arrived.
  LiveFeed(const std::string& camera, const FramePreparer& preparer);
  // A recording (a frames folder or a video file) replayed as a camera would deliver it: frame k arrives
  // timestamps_s[k] - timestamps_s[0] after the first, read and decoded beforehand. A recording with more or fewer
  // frames than timestamps ends the feed with an Error naming `timestamps_from`. No timestamps: frame k's is
  // k / fps, and fps 0 is a video's own rate (Error if it has none).
  LiveFeed(const std::string& recording, const FramePreparer& preparer, std::vector<double> timestamps_s,
           const std::string& timestamps_from, double fps);
  ~LiveFeed() override;  // stops the capture
  LiveFeed(const LiveFeed&) = delete;
  LiveFeed& operator=(const LiveFeed&) = delete;

  // The newest frame after `last` (-1: any), once one has arrived; the frames between `last` and it that were
  // never taken are dropped. nullopt: the feed has ended (the camera stopped, the recording is over) or Ctrl-C
  // (core/interrupt.h). What went wrong in the capture (a frame of the wrong size, a bad timestamps file) is
  // rethrown here.
  std::optional<int> Newest(int last);
  // Frames up to `index` are no longer needed.
  void Release(int index);
  Clock::time_point Arrived(int index) const;  // Error unless the frame is there
  double Timestamp(int index) const;           // s
  const std::string& Source() const { return source_; }
  LiveFeedSummary Summary() const;

  bool Has(int index) const override;
  cv::Mat3b Frame(int index) const override;
  int Count() const override;

 private:
  struct Arrival {
    cv::Mat3b frame;
    Clock::time_point arrived;
    double timestamp_s = 0;
  };
  struct Replay {
    std::vector<double> timestamps_s;  // one a frame, or none: at fps
    std::string timestamps_from;
    double fps = 0;
    double TimestampS(int k) const;
  };
  // Reads frame after frame until `read` has none; a replay's each held back until its time.
  template <typename Read>
  void Capture(Read read, const std::optional<Replay>& replay);
  const Arrival& At(int index) const;  // the caller holds mutex_

  std::string source_;
  FramePreparer preparer_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<int, Arrival> frames_;
  int arrived_ = 0, taken_ = 0, dropped_ = 0;
  Clock::time_point first_arrival_, last_arrival_;
  bool ended_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace ddvnb
