#include "losses/gan_losses.h"

#include <gtest/gtest.h>

#include "losses/image_pool.h"
#include "losses/pose_loss.h"

namespace ddvnb {
namespace {

TEST(GanLosses, LsganClosedForms) {
  const torch::Tensor ones = torch::ones({2, 1, 4, 4}), zeros = torch::zeros({2, 1, 4, 4});
  EXPECT_FLOAT_EQ(LsganGeneratorLoss(ones).item<float>(), 0);
  EXPECT_FLOAT_EQ(LsganGeneratorLoss(zeros).item<float>(), 1);
  EXPECT_FLOAT_EQ(LsganDiscriminatorLoss(ones, zeros).item<float>(), 0);
  EXPECT_FLOAT_EQ(LsganDiscriminatorLoss(zeros, ones).item<float>(), 1);
  EXPECT_FLOAT_EQ(L1Loss(ones, zeros).item<float>(), 1);
}

TEST(GanLosses, IdentityRuleAcrossChannels) {
  const torch::Tensor depth = torch::rand({2, 1, 4, 4}) * 2 - 1;
  const torch::Tensor image = DepthAsImage(depth);
  EXPECT_EQ(image.size(1), 3);
  EXPECT_TRUE(torch::equal(image.slice(1, 2, 3), depth));
  // Grey of a grey image is the image.
  EXPECT_LT((ImageAsDepth(image) - depth).abs().max().item<float>(), 1e-6f);
  const torch::Tensor red = torch::cat({torch::ones({1, 1, 2, 2}), -torch::ones({1, 2, 2, 2})}, 1);
  EXPECT_NEAR(ImageAsDepth(red)[0][0][0][0].item<float>(), 0.299 - 0.587 - 0.114, 1e-6);
}

TEST(PoseLoss, PaperFormula) {
  // ||(3, 4, 0)|| + 100 ||(0, 0, 0.01)|| = 5 + 1.
  const torch::Tensor truth = torch::zeros({1, 6});
  const torch::Tensor predicted = torch::tensor({{3.0f, 4.0f, 0.0f, 0.0f, 0.0f, 0.01f}});
  EXPECT_NEAR(PoseLoss(predicted, truth).item<float>(), 6.0, 1e-5);
  EXPECT_NEAR(PoseLoss(predicted, truth, 10).item<float>(), 5.1, 1e-5);
}

TEST(ImagePool, KeepsHistoryOnceFull) {
  ImagePool pool(4, 1);
  for (int i = 0; i < 4; ++i) {
    const torch::Tensor fake = torch::full({1, 1, 2, 2}, float(i));
    EXPECT_TRUE(torch::equal(pool.Query(fake), fake));  // filling: returned as is
  }
  EXPECT_EQ(pool.size(), 4);
  int historical = 0;
  for (int i = 0; i < 200; ++i) {
    const torch::Tensor out = pool.Query(torch::full({1, 1, 2, 2}, 100.0f + i));
    historical += out[0][0][0][0].item<float>() != 100.0f + i;
  }
  EXPECT_GT(historical, 70);   // about half
  EXPECT_LT(historical, 130);
}

}  // namespace
}  // namespace ddvnb
