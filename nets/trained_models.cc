#include "nets/trained_models.h"

#include <filesystem>

#include "core/config.h"
#include "core/error.h"
#include "nets/checkpoint.h"
#include "nets/net_config.h"

namespace ddvnb {
namespace fs = std::filesystem;

namespace {
ConfigReader ReadProfile(const std::string& models_dir, const std::string& yaml, int image_size, double z_max_mm) {
  const ConfigReader config = ConfigReader::FromFile((fs::path(models_dir) / yaml).string());
  const int trained_size = config.Get<int>("image_size");
  const double trained_z_max = config.Get<double>("z_max_mm");
  if (trained_size != image_size)
    throw Error(Cat(config.source(), ": image_size ", trained_size, " but this run needs ", image_size,
                    " (a net of another profile)"));
  if (trained_z_max != z_max_mm)
    throw Error(Cat(config.source(), ": z_max_mm ", trained_z_max, " but this run needs ", z_max_mm,
                    " (a net of another profile)"));
  return config;
}
}  // namespace

PoseNet LoadTrainedPoseNet(const std::string& models_dir, int image_size, double z_max_mm) {
  const ConfigReader config = ReadProfile(models_dir, "pose.yaml", image_size, z_max_mm);
  const PoseNetOptions options = ReadPoseNetOptions(config.Section("pose_net"));
  PoseNet net(options);
  LoadNet(*net, options.Describe(), (fs::path(models_dir) / "pose_net.pt").string());
  return net;
}

ResnetGenerator LoadTrainedDepthNet(const std::string& models_dir, int image_size, double z_max_mm) {
  const ConfigReader config = ReadProfile(models_dir, "depth.yaml", image_size, z_max_mm);
  const ResnetGeneratorOptions options = ReadResnetGeneratorOptions(config.Section("g_depth"), 3, 1);
  ResnetGenerator net(options);
  LoadNet(*net, options.Describe(), (fs::path(models_dir) / "g_depth.pt").string());
  return net;
}

}  // namespace ddvnb
