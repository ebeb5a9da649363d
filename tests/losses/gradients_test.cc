// Every loss backpropagates a finite, non-zero gradient into the parameters it should train.
#include <gtest/gtest.h>

#include "losses/consistency_losses.h"
#include "losses/gan_losses.h"
#include "losses/pose_conversion.h"
#include "losses/pose_loss.h"
#include "nets/depth_encoding.h"
#include "nets/patch_discriminator.h"
#include "nets/pose_net.h"
#include "nets/resnet_generator.h"

namespace ddvnb {
namespace {

constexpr double kZMax = 100;

bool FiniteNonZeroGradients(torch::nn::Module& module) {
  double total = 0;
  for (const torch::Tensor& p : module.parameters()) {
    if (!p.grad().defined()) continue;
    if (!torch::isfinite(p.grad()).all().item<bool>()) return false;
    total += p.grad().abs().sum().item<double>();
  }
  return total > 0;
}

torch::Tensor K() { return IntrinsicsTensor(12.8, 12.8, 15.5, 15.5).to(torch::kFloat32); }

torch::Tensor Motion() {
  return PoseVectorToMatrix(torch::tensor({{0.5f, -0.2f, 1.0f, 0.01f, 0.02f, -0.01f}}));
}

// The real pair's terms as the trainer runs them (RealPairConsistencyLosses), inside a round scope mask.
TEST(LossGradients, ViewAndGeometryConsistencyOfRealFramesTrainGDepth) {
  torch::manual_seed(5);
  const torch::Tensor frames = torch::rand({2, 3, 32, 32}) * 2 - 1;
  const torch::Tensor v = torch::arange(32).view({32, 1}).expand({32, 32}), u = v.t();
  const torch::Tensor mask = (((u - 15.5).pow(2) + (v - 15.5).pow(2)) < 14.0 * 14.0).to(torch::kFloat32).view({1, 1, 32, 32});
  for (const bool geometry : {false, true}) {
    ResnetGenerator g_depth(ResnetGeneratorOptions{3, 1, 4, 1});
    const torch::Tensor depth_mm = DenormalizeDepth(g_depth->forward(frames), kZMax);  // (2,1,H,W)
    const RealPairLosses losses = RealPairConsistencyLosses(frames.slice(0, 0, 1), frames.slice(0, 1, 2),
                                                            depth_mm.slice(0, 0, 1), depth_mm.slice(0, 1, 2),
                                                            Motion(), K(), mask);
    (geometry ? losses.gc : losses.rec_x).backward();
    EXPECT_TRUE(FiniteNonZeroGradients(*g_depth)) << (geometry ? "L_gc" : "L_rec_x");
  }
}

// L_rec_x^ as the trainer runs it (GeneratedViewConsistencyLoss): G_image's frames of a virtual pair, warped with
// the true depth, train G_image.
TEST(LossGradients, ViewConsistencyOfGeneratedFramesTrainsGImage) {
  torch::manual_seed(6);
  ResnetGenerator g_image(ResnetGeneratorOptions{1, 3, 4, 1});
  const torch::Tensor true_mm = torch::rand({2, 1, 32, 32}) * 25 + 25;
  const torch::Tensor generated = g_image->forward(NormalizeTrueDepth(true_mm, kZMax));
  GeneratedViewConsistencyLoss(generated.slice(0, 0, 1), generated.slice(0, 1, 2), true_mm.slice(0, 0, 1),
                               true_mm.slice(0, 1, 2), Motion(), K())
      .backward();
  EXPECT_TRUE(FiniteNonZeroGradients(*g_image));
}

TEST(LossGradients, AdversarialCycleAndIdentity) {
  torch::manual_seed(8);
  ResnetGenerator g_depth(ResnetGeneratorOptions{3, 1, 4, 1}), g_image(ResnetGeneratorOptions{1, 3, 4, 1});
  PatchDiscriminator d_depth(PatchDiscriminatorOptions{1, 4, 2});
  const torch::Tensor x = torch::rand({1, 3, 32, 32}) * 2 - 1, z = torch::rand({1, 1, 32, 32}) * 2 - 1;
  const torch::Tensor fake_z = g_depth->forward(x);
  const torch::Tensor loss = LsganGeneratorLoss(d_depth->forward(fake_z)) + 10 * L1Loss(g_image->forward(fake_z), x) +
                             5 * L1Loss(g_depth->forward(DepthAsImage(z)), z);
  loss.backward();
  EXPECT_TRUE(FiniteNonZeroGradients(*g_depth));
  EXPECT_TRUE(FiniteNonZeroGradients(*g_image));
  d_depth->zero_grad();
  LsganDiscriminatorLoss(d_depth->forward(z), d_depth->forward(fake_z.detach())).backward();
  EXPECT_TRUE(FiniteNonZeroGradients(*d_depth));
}

TEST(LossGradients, PoseLossTrainsThePoseNet) {
  torch::manual_seed(9);
  PoseNetOptions options;
  options.width = 0.125;
  options.correlation = {2, 1};
  PoseNet net(options);
  const torch::Tensor a = torch::rand({2, 1, 64, 64}), b = torch::rand({2, 1, 64, 64});
  PoseLoss(net->forward(a, b), torch::ones({2, 6})).backward();
  EXPECT_TRUE(FiniteNonZeroGradients(*net));
}

}  // namespace
}  // namespace ddvnb
