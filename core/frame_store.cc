#include "core/frame_store.h"

#include "core/error.h"

namespace ddvnb {

cv::Mat3b RecordedFrames::Frame(int index) const {
  if (!Has(index)) throw Error(Cat("frame ", index, ": not among the ", Count(), " frames"));
  return frames_[index];
}

}  // namespace ddvnb
