#pragma once
// Sequences for the ego-motion net: every folder under a dataset root holding poses.txt, depth/ and
// camera.yaml (the layout of DESIGN.md). Depth maps are decoded once into memory, centre-cropped and resized
// (nearest, so invalid pixels stay invalid) to the profile's square input, with K adjusted by core's rule.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/trajectory_io.h"
#include "nets/resnet_generator.h"

namespace ddvnb {

struct DepthSequence {
  std::string path;
  Camera camera;                 // at the profile's size
  Trajectory poses;              // world_from_cam per frame (poses_body.txt where there is one)
  std::vector<cv::Mat1f> depth;  // mm, size x size
};

// Throws Error before any training for an empty root, a sequence whose depth maps differ in size from its
// camera.yaml, a frame count that differs from poses.txt, or a gap in the frame numbering.
std::vector<DepthSequence> LoadDepthSequences(const std::string& root, int size);

// The same sequences with G_depth's depth of their rgb/ frames in place of depth/ (which is not read): the depth
// the tracker feeds the ego-motion net, prepared as the tracker prepares frames. Needs rgb/, camera.yaml and
// poses.txt; throws Error for a sequence without poses.txt or with another number of frames than poses.
std::vector<DepthSequence> LoadEstimatedDepthSequences(const std::string& root, int size, ResnetGenerator g_depth,
                                                       double z_max_mm, torch::Device device, int threads);

}  // namespace ddvnb
