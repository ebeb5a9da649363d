#include "nets/net_config.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

const std::string kConfigs = std::string(DDVNB_SOURCE_DIR) + "/configs/";

TEST(NetConfig, ProfilesBuildNetsThatRunAtTheirSize) {
  torch::NoGradGuard no_grad;
  for (const std::string profile : {"lite", "paper"}) {
    const ConfigReader pose = ConfigReader::FromFile(kConfigs + profile + "/pose.yaml");
    const int size = pose.Get<int>("image_size");
    PoseNet pose_net(ReadPoseNetOptions(pose.Section("pose_net")));
    const torch::Tensor depth = torch::zeros({1, 1, size, size});
    EXPECT_EQ(pose_net->forward(depth, depth).size(1), 6);
    for (const std::string variant : {"depth", "cyclegan"}) {
      const ConfigReader depth_config = ConfigReader::FromFile(kConfigs + profile + "/" + variant + ".yaml");
      EXPECT_EQ(depth_config.Get<int>("image_size"), size);
      ResnetGenerator g_depth(ReadResnetGeneratorOptions(depth_config.Section("g_depth"), 3, 1));
      PatchDiscriminator d_depth(ReadPatchDiscriminatorOptions(depth_config.Section("d_depth"), 1));
      if (profile == "lite") {
        const torch::Tensor z = g_depth->forward(torch::zeros({1, 3, size, size}));
        EXPECT_EQ(z.size(2), size);
        EXPECT_EQ(d_depth->forward(z).size(1), 1);
      }
    }
  }
}

TEST(NetConfig, PaperProfileHasThePapersWidths) {
  const ConfigReader depth = ConfigReader::FromFile(kConfigs + "paper/depth.yaml");
  const ResnetGeneratorOptions g = ReadResnetGeneratorOptions(depth.Section("g_depth"), 3, 1);
  EXPECT_EQ(g.ngf, 64);
  EXPECT_EQ(g.n_blocks, 9);
  const PoseNetOptions pose = ReadPoseNetOptions(ConfigReader::FromFile(kConfigs + "paper/pose.yaml").Section("pose_net"));
  EXPECT_EQ(pose.width, 1.0);
  EXPECT_EQ(pose.correlation.OutputChannels(), 441);
}

TEST(NetConfig, BadValuesNameTheFileAndKey) {
  const ConfigReader bad = ConfigReader::FromString("g: {ngf: 0, n_blocks: 2}\np: {width: 1, correlation: {max_displacement: 3, stride: 2}}\n", "bad.yaml");
  EXPECT_ERROR_MENTIONS(ReadResnetGeneratorOptions(bad.Section("g"), 3, 1), "bad.yaml", "ngf");
  EXPECT_ERROR_MENTIONS(ReadPoseNetOptions(bad.Section("p")), "bad.yaml", "stride");
  const ConfigReader missing = ConfigReader::FromString("g: {ngf: 8}\n", "missing.yaml");
  EXPECT_ERROR_MENTIONS(ReadResnetGeneratorOptions(missing.Section("g"), 3, 1), "missing.yaml", "g.n_blocks");
}

}  // namespace
}  // namespace ddvnb
