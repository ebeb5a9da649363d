#include "nets/depth_prediction.h"

#include <gtest/gtest.h>

#include "nets/depth_encoding.h"
#include "nets/tensor_image.h"

namespace ddvnb {
namespace {

// Against the encoding written out by hand (DESIGN.md: z = (d + 1) / 2 * z_max), frame by frame, for a batch.
TEST(PredictDepth, IsTheNetsOutputInMillimetresPerFrame) {
  torch::manual_seed(3);
  ResnetGenerator g_depth(ResnetGeneratorOptions{3, 1, 8, 2});
  g_depth->eval();
  std::vector<cv::Mat3b> frames;
  for (int i = 0; i < 3; ++i) {
    cv::Mat3b frame(32, 32);
    cv::randu(frame, cv::Scalar::all(0), cv::Scalar::all(255));
    frames.push_back(frame);
  }
  const double z_max_mm = 150;
  const std::vector<cv::Mat1f> depth = PredictDepth(g_depth, frames, z_max_mm, torch::kCPU);
  ASSERT_EQ(depth.size(), frames.size());
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < frames.size(); ++i) {
    ASSERT_EQ(depth[i].size(), frames[i].size());
    const torch::Tensor d = g_depth->forward(FramesToTensor({frames[i]}));
    const cv::Mat1f by_hand = TensorToDepth((d + 1) * 0.5 * z_max_mm);
    EXPECT_LT(cv::norm(depth[i], by_hand, cv::NORM_INF), 1e-3) << "frame " << i;
  }
  // The encoding's ends and middle, in closed form: -1 is 0 mm, 0 half of z_max, 1 z_max; beyond them, clamped.
  const torch::Tensor encoded = torch::tensor({-1.5, -1.0, 0.0, 0.5, 1.0, 2.0}, torch::kFloat64);
  const torch::Tensor expected = torch::tensor({0.0, 0.0, 75.0, 112.5, 150.0, 150.0}, torch::kFloat64);
  EXPECT_TRUE(torch::allclose(DenormalizeDepth(encoded, z_max_mm), expected));
  // True depth's misses (0) are z_max as a net sees them; other depths go the inverse way.
  const torch::Tensor true_mm = torch::tensor({0.0, 37.5, 150.0, 300.0}, torch::kFloat64);
  EXPECT_TRUE(torch::allclose(NormalizeTrueDepth(true_mm, z_max_mm), torch::tensor({1.0, -0.5, 1.0, 1.0}, torch::kFloat64)));
  EXPECT_TRUE(torch::allclose(NormalizeDepth(true_mm, z_max_mm), torch::tensor({-1.0, -0.5, 1.0, 1.0}, torch::kFloat64)));
  EXPECT_GT(cv::norm(depth[0], depth[1], cv::NORM_INF), 0) << "each frame its own map";
}

}  // namespace
}  // namespace ddvnb
