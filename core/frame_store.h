#pragma once
// The frames the nets and the flow see (prepared: core/frame_preparation.h), by index: a recording's, every one
// there from the start, or a live feed's (stream/live_feed.h), each there from its arrival until it is released.
// The depth source, the flow and the outputs share one store, so a frame is decoded and prepared once.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ddvnb {

class FrameStore {
 public:
  virtual ~FrameStore() = default;
  // Whether frame `index` is there now (a live feed's frames come and go; a recording's never go).
  virtual bool Has(int index) const = 0;
  // Frame `index` (shares its pixels); Error naming the index unless Has(index).
  virtual cv::Mat3b Frame(int index) const = 0;
  // Frames there so far: all of a recording's; a live feed's that have arrived, released or not.
  virtual int Count() const = 0;
};

class RecordedFrames : public FrameStore {
 public:
  explicit RecordedFrames(std::vector<cv::Mat3b> frames) : frames_(std::move(frames)) {}
  bool Has(int index) const override { return index >= 0 && index < Count(); }
  cv::Mat3b Frame(int index) const override;
  int Count() const override { return static_cast<int>(frames_.size()); }
  const std::vector<cv::Mat3b>& All() const { return frames_; }

 private:
  std::vector<cv::Mat3b> frames_;
};

}  // namespace ddvnb
