#pragma once
// Trained nets as the trainers leave them in a models folder: pose.yaml + pose_net.pt (ddvnb-train pose),
// depth.yaml + g_depth.pt (ddvnb-train depth). The caller states the input size and z_max it runs at; a net of
// another profile is a clear error naming the YAML file and the field, before any work starts.
#include <string>

#include "nets/pose_net.h"
#include "nets/resnet_generator.h"

namespace ddvnb {

PoseNet LoadTrainedPoseNet(const std::string& models_dir, int image_size, double z_max_mm);
ResnetGenerator LoadTrainedDepthNet(const std::string& models_dir, int image_size, double z_max_mm);

}  // namespace ddvnb
