#pragma once
// The nets' options from a profile's YAML sections (configs/lite/*.yaml, configs/paper/*.yaml), checked like every
// config: an unknown key, a missing key or a wrong type names the file and the key.
#include "core/config.h"
#include "nets/patch_discriminator.h"
#include "nets/pose_net.h"
#include "nets/resnet_generator.h"

namespace ddvnb {

// Section keys: ngf, n_blocks (channels are fixed by the net's role: G_depth 3 -> 1, G_image 1 -> 3).
ResnetGeneratorOptions ReadResnetGeneratorOptions(const ConfigReader& section, int in_channels, int out_channels);
// Section keys: ndf, n_layers.
PatchDiscriminatorOptions ReadPatchDiscriminatorOptions(const ConfigReader& section, int in_channels);
// Section keys: width, correlation {max_displacement, stride}, translation_scale_mm, rotation_scale_rad,
// input_gain, batch_norm, mean_depth_input.
PoseNetOptions ReadPoseNetOptions(const ConfigReader& section);

}  // namespace ddvnb
