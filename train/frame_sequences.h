#pragma once
// Real (or real-style) bronchoscopy sequences for the depth net: every folder under a root holding rgb/ and
// camera.yaml (DESIGN.md's layout, so a user's own video frames drop in). Only rgb/, camera.yaml, the mask it
// names and timestamps.txt are read; depth/ and poses.txt are never opened, since real frames are unpaired.
// Frames are decoded once (in parallel), undistorted, masked, centre-cropped and resized to the profile's square
// input with K adjusted by core's rule.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/frame_preparation.h"

namespace ddvnb {

struct FrameSequence {
  std::string path;
  Camera camera;                   // at the profile's size
  std::shared_ptr<const FramePreparer> preparer;  // camera.yaml's: how a file's frame (or true depth) is made this
  cv::Mat1b mask;                  // size x size, 255 = scope image; empty when the camera has none
  std::vector<cv::Mat3b> frames;   // BGR, size x size
};

// Throws Error before any training for an empty root, a frame whose size differs from its camera.yaml, or an
// unreadable frame.
std::vector<FrameSequence> LoadFrameSequences(const std::string& root, int size, int threads);

}  // namespace ddvnb
