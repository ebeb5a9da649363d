#include "losses/pose_conversion.h"

#include <random>

#include <gtest/gtest.h>

#include "core/se3.h"

namespace ddvnb {
namespace {

TEST(PoseConversion, AgreesWithEigen) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> t(-50, 50), a(-3.1, 3.1), b(-1.55, 1.55);
  torch::Tensor vectors = torch::empty({64, 6}, torch::kFloat64);
  for (int i = 0; i < 64; ++i) {
    const double values[6] = {t(rng), t(rng), t(rng), a(rng), b(rng), a(rng)};
    for (int k = 0; k < 6; ++k) vectors[i][k] = values[k];
  }
  const torch::Tensor matrices = PoseVectorToMatrix(vectors);
  for (int i = 0; i < 64; ++i) {
    Vector6d v;
    for (int k = 0; k < 6; ++k) v[k] = vectors[i][k].item<double>();
    const Eigen::Matrix4d expected = PoseFromVector(v).matrix();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(matrices[i][r][c].item<double>(), expected(r, c), 1e-6);
  }
  // And back, in float32 as the nets use it.
  const torch::Tensor back = MatrixToPoseVector(matrices.to(torch::kFloat32)).to(torch::kFloat64);
  EXPECT_LT((back - vectors).abs().max().item<double>(), 1e-4);
  const torch::Tensor back64 = MatrixToPoseVector(matrices);
  EXPECT_LT((back64 - vectors).abs().max().item<double>(), 1e-9);
}

TEST(PoseConversion, IsDifferentiable) {
  const torch::Tensor v = torch::tensor({{1.0, 2.0, 3.0, 0.1, 0.2, 0.3}}, torch::kFloat64).requires_grad_(true);
  PoseVectorToMatrix(v).sum().backward();
  EXPECT_TRUE(torch::isfinite(v.grad()).all().item<bool>());
  EXPECT_GT(v.grad().abs().sum().item<double>(), 0);
}

}  // namespace
}  // namespace ddvnb
