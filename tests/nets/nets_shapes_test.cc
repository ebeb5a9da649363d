// Each net at both profiles' sizes (lite 128x128 narrow, paper 256x256 full widths), the generator's
// fully-convolutional behaviour, and initialisation.
#include <gtest/gtest.h>

#include "nets/patch_discriminator.h"
#include "nets/pose_net.h"
#include "nets/resnet_generator.h"

namespace ddvnb {
namespace {

TEST(NetShapes, GeneratorsAtBothProfiles) {
  torch::NoGradGuard no_grad;
  ResnetGenerator lite(ResnetGeneratorOptions{3, 1, 16, 4});
  EXPECT_EQ(lite->forward(torch::zeros({2, 3, 128, 128})).sizes(), (std::vector<int64_t>{2, 1, 128, 128}));
  ResnetGenerator paper(ResnetGeneratorOptions{1, 3, 64, 9});
  const torch::Tensor input = torch::rand({1, 1, 256, 256}) * 2 - 1;
  const torch::Tensor out = paper->forward(input);
  EXPECT_EQ(out.sizes(), (std::vector<int64_t>{1, 3, 256, 256}));
  // It answers its input: the same input the same output, another input another one.
  EXPECT_TRUE(torch::equal(paper->forward(input), out));
  EXPECT_GT((paper->forward(input.flip({3})) - out).abs().max().item<float>(), 1e-3f);
}

TEST(NetShapes, GeneratorIsFullyConvolutional) {
  torch::NoGradGuard no_grad;
  ResnetGenerator net(ResnetGeneratorOptions{3, 1, 8, 2});
  EXPECT_EQ(net->forward(torch::zeros({1, 3, 96, 64})).sizes(), (std::vector<int64_t>{1, 1, 96, 64}));
  EXPECT_EQ(net->forward(torch::zeros({1, 3, 32, 160})).sizes(), (std::vector<int64_t>{1, 1, 32, 160}));
}

TEST(NetShapes, DiscriminatorPatches) {
  torch::NoGradGuard no_grad;
  const PatchDiscriminatorOptions options{1, 64, 3};
  EXPECT_EQ(options.ReceptiveField(), 70);
  PatchDiscriminator paper(options);
  EXPECT_EQ(paper->forward(torch::zeros({1, 1, 256, 256})).sizes(), (std::vector<int64_t>{1, 1, 30, 30}));
  PatchDiscriminator lite(PatchDiscriminatorOptions{3, 16, 3});
  EXPECT_EQ(lite->forward(torch::zeros({2, 3, 128, 128})).sizes(), (std::vector<int64_t>{2, 1, 14, 14}));
}

TEST(NetShapes, PoseNetAtBothProfiles) {
  torch::NoGradGuard no_grad;
  PoseNetOptions lite;
  lite.width = 0.25;
  lite.correlation = {4, 1};
  PoseNet lite_net(lite);
  EXPECT_EQ(lite_net->forward(torch::zeros({3, 1, 128, 128}), torch::zeros({3, 1, 128, 128})).sizes(),
            (std::vector<int64_t>{3, 6}));
  PoseNet paper_net(PoseNetOptions{});  // FlowNetC widths, 21x21 displacements
  EXPECT_EQ(paper_net->options().correlation.OutputChannels(), 441);
  const torch::Tensor depth = torch::rand({1, 1, 256, 256});
  const torch::Tensor pose = paper_net->forward(depth, depth);
  EXPECT_EQ(pose.sizes(), (std::vector<int64_t>{1, 6}));
  // Initialised near the identity motion.
  EXPECT_LT(pose.abs().max().item<float>(), 1.0f);
}

// Centring removes the pair's depth level: the same relief nearer or farther gives the same motion, unless
// mean_depth_input gives the level back (one more trunk input channel).
TEST(NetShapes, PoseNetSeesTheDepthLevelOnlyWhenGivenIt) {
  torch::NoGradGuard no_grad;
  torch::manual_seed(3);
  PoseNetOptions options;
  options.width = 0.125;
  options.correlation = {4, 1};
  const torch::Tensor relief_a = torch::rand({1, 1, 64, 64}) * 0.05f, relief_b = relief_a.roll(2, 3);
  // The change of the motion between the two levels, relative to the motion (small near the identity at init).
  const auto level_effect = [&](PoseNet& net) {
    const torch::Tensor near = net->forward(relief_a - 0.9f, relief_b - 0.9f);
    const torch::Tensor far = net->forward(relief_a - 0.7f, relief_b - 0.7f);
    return ((near - far).abs().max() / near.abs().max()).item<float>();
  };
  PoseNet centred(options);
  EXPECT_LT(level_effect(centred), 1e-4f);
  options.mean_depth_input = true;
  PoseNet levelled(options);
  EXPECT_EQ(levelled->named_parameters()["trunk.0.weight"].size(1),
            centred->named_parameters()["trunk.0.weight"].size(1) + 1);
  EXPECT_GT(level_effect(levelled), 1e-2f);
}

TEST(NetShapes, NormalInitialisation) {
  ResnetGenerator net(ResnetGeneratorOptions{3, 1, 32, 2});
  std::vector<torch::Tensor> weights;
  for (const auto& p : net->named_parameters())
    if (p.key().find("weight") != std::string::npos && p.value().dim() == 4) weights.push_back(p.value().flatten());
  const torch::Tensor all = torch::cat(weights);
  EXPECT_NEAR(all.std().item<float>(), 0.02f, 0.002f);
  EXPECT_NEAR(all.mean().item<float>(), 0.0f, 0.001f);
}

}  // namespace
}  // namespace ddvnb
