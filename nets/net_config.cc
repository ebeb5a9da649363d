#include "nets/net_config.h"

namespace ddvnb {
namespace {
// Options' Check() names the field; this adds the file.
template <typename Options>
Options Checked(const Options& options, const ConfigReader& section) {
  try {
    options.Check();
  } catch (const InvalidOptions& e) {
    throw InvalidOptions(Cat(section.source(), ": ", e.what()));
  }
  return options;
}
}  // namespace

ResnetGeneratorOptions ReadResnetGeneratorOptions(const ConfigReader& section, int in_channels, int out_channels) {
  ResnetGeneratorOptions o;
  o.in_channels = in_channels;
  o.out_channels = out_channels;
  o.ngf = section.Get<int>("ngf");
  o.n_blocks = section.Get<int>("n_blocks");
  return Checked(o, section);
}

PatchDiscriminatorOptions ReadPatchDiscriminatorOptions(const ConfigReader& section, int in_channels) {
  PatchDiscriminatorOptions o;
  o.in_channels = in_channels;
  o.ndf = section.Get<int>("ndf");
  o.n_layers = section.Get<int>("n_layers", o.n_layers);
  return Checked(o, section);
}

PoseNetOptions ReadPoseNetOptions(const ConfigReader& section) {
  PoseNetOptions o;
  o.width = section.Get<double>("width");
  const ConfigReader correlation = section.Section("correlation");
  o.correlation.max_displacement = correlation.Get<int>("max_displacement");
  o.correlation.stride = correlation.Get<int>("stride");
  o.translation_scale_mm = section.Get<double>("translation_scale_mm", o.translation_scale_mm);
  o.rotation_scale_rad = section.Get<double>("rotation_scale_rad", o.rotation_scale_rad);
  o.input_gain = section.Get<double>("input_gain", o.input_gain);
  o.batch_norm = section.Get<bool>("batch_norm", o.batch_norm);
  o.mean_depth_input = section.Get<bool>("mean_depth_input", o.mean_depth_input);
  return Checked(o, section);
}

}  // namespace ddvnb
