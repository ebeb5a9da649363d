#pragma once
// Whether a frame shows any lumen. With the light at the scope, the lumen ahead is the dark part of a frame; a
// scope facing the wall, close, sees it lit nearly evenly, and a scope against it sees nearly nothing. The depth
// net reads a lumen into such frames as into any other (docs/tuning.md), and
// the tracker can leave them unregistered (tracker.wall_frames).
#include <opencv2/core.hpp>

namespace ddvnb {

// The share of the frame's pixels (inside `mask` where given) darker than half its median brightness, after
// smoothing at 3 px in 128.
double DarkShare(const cv::Mat3b& frame, const cv::Mat1b& mask = cv::Mat1b());

// Below this dark share a frame faces the wall. Measured on the prepared frames of 8 selection procedures (patient,
// phantom-style, phantom; 128 px): facing the wall mostly below 0.01 and all below 0.03, looking along the airway
// above 0.03 (its 1st percentile 0.04-0.06).
constexpr double kWallDarkShare = 0.03;

inline bool FacesWall(const cv::Mat3b& frame, const cv::Mat1b& mask = cv::Mat1b()) {
  return DarkShare(frame, mask) < kWallDarkShare;
}

}  // namespace ddvnb
