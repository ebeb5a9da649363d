#include "losses/inverse_warp.h"

#include <gtest/gtest.h>

#include "losses/pose_conversion.h"

namespace ddvnb {
namespace {

constexpr int kH = 24, kW = 32;
constexpr double kFx = 20, kFy = 22, kCx = 15.5, kCy = 11.5;

torch::Tensor K() { return IntrinsicsTensor(kFx, kFy, kCx, kCy); }

// An image that bilinear sampling reproduces exactly: I = a u + b v + c per channel.
torch::Tensor LinearImage(double a, double b, double c) {
  const torch::Tensor v = torch::arange(kH, torch::kFloat64).view({kH, 1}).expand({kH, kW});
  const torch::Tensor u = torch::arange(kW, torch::kFloat64).view({1, kW}).expand({kH, kW});
  return (a * u + b * v + c).view({1, 1, kH, kW});
}

torch::Tensor Pose(double tx, double ty, double tz, double rx, double ry, double rz) {
  return PoseVectorToMatrix(torch::tensor({{tx, ty, tz, rx, ry, rz}}, torch::kFloat64));
}

TEST(InverseWarp, ZeroMotionReturnsTheInput) {
  const torch::Tensor image = torch::rand({1, 3, kH, kW}, torch::kFloat64);
  const torch::Tensor depth = torch::full({1, 1, kH, kW}, 30.0, torch::kFloat64);
  const WarpResult r = InverseWarp(image, depth, Pose(0, 0, 0, 0, 0, 0), K());
  EXPECT_EQ(r.valid.sum().item<double>(), kH * kW);
  EXPECT_LT((r.warped - image).abs().max().item<double>(), 1e-9);
  EXPECT_LT((r.projected_depth - depth).abs().max().item<double>(), 1e-9);
}

TEST(InverseWarp, PureTranslationShiftsByFxTxOverZ) {
  // source_from_target = translation tx: target pixel u samples the source at u + fx tx / z, here 3 pixels.
  const double z = 40, tx = 3 * z / kFx;
  const torch::Tensor image = torch::rand({1, 2, kH, kW}, torch::kFloat64);
  const WarpResult r = InverseWarp(image, torch::full({1, 1, kH, kW}, z, torch::kFloat64), Pose(tx, 0, 0, 0, 0, 0), K());
  const torch::Tensor expected = image.slice(3, 3, kW);
  EXPECT_LT((r.warped.slice(3, 0, kW - 3) - expected).abs().max().item<double>(), 1e-9);
  // The last three columns project outside the source: masked out, and zero.
  EXPECT_EQ(r.valid.slice(3, kW - 3, kW).sum().item<double>(), 0);
  EXPECT_EQ(r.valid.slice(3, 0, kW - 3).sum().item<double>(), kH * (kW - 3));
  EXPECT_EQ(r.warped.slice(3, kW - 3, kW).abs().sum().item<double>(), 0);
}

TEST(InverseWarp, RotationFollowsTheHomography) {
  // A pure rotation maps pixel p to K R K^-1 p whatever the depth; on a linear image bilinear sampling is exact.
  const torch::Tensor image = LinearImage(0.7, -0.3, 5);
  const torch::Tensor source_from_target = Pose(0, 0, 0, 0.02, -0.03, 0.05);
  const torch::Tensor depth = torch::rand({1, 1, kH, kW}, torch::kFloat64) * 50 + 10;
  const WarpResult r = InverseWarp(image, depth, source_from_target, K());
  const torch::Tensor H = K().matmul(source_from_target[0].slice(0, 0, 3).slice(1, 0, 3)).matmul(torch::inverse(K()));
  int checked = 0;
  for (int v = 0; v < kH; v += 3)
    for (int u = 0; u < kW; u += 3) {
      const torch::Tensor p = H.matmul(torch::tensor({double(u), double(v), 1.0}, torch::kFloat64));
      const double us = (p[0] / p[2]).item<double>(), vs = (p[1] / p[2]).item<double>();
      const bool inside = us >= 0 && us <= kW - 1 && vs >= 0 && vs <= kH - 1;
      EXPECT_EQ(r.valid[0][0][v][u].item<double>(), inside ? 1.0 : 0.0);
      if (!inside) continue;
      EXPECT_NEAR(r.warped[0][0][v][u].item<double>(), 0.7 * us - 0.3 * vs + 5, 1e-9);
      ++checked;
    }
  EXPECT_GT(checked, 40);
}

// The source's scope mask is warped with it: a target pixel counts only where every source pixel it samples is
// inside. A 3-pixel shift samples the source at u + 3 exactly; half a pixel more makes the sampling straddle two.
TEST(InverseWarp, TheSourceMaskIsCarriedAlong) {
  const double z = 40;
  torch::Tensor source_mask = torch::ones({1, 1, kH, kW}, torch::kFloat64);
  source_mask.slice(3, 0, 10).zero_();  // the source sees nothing left of column 10
  const torch::Tensor depth = torch::full({1, 1, kH, kW}, z, torch::kFloat64);
  const torch::Tensor image = torch::rand({1, 1, kH, kW}, torch::kFloat64);
  const WarpResult whole = InverseWarp(image, depth, Pose(3 * z / kFx, 0, 0, 0, 0, 0), K(), {}, source_mask);
  for (int u = 0; u < kW; ++u)  // valid for 10 <= u + 3 <= kW - 1
    EXPECT_EQ(whole.valid[0][0][5][u].item<double>(), u >= 7 && u <= kW - 4 ? 1.0 : 0.0) << "column " << u;
  const WarpResult straddling = InverseWarp(image, depth, Pose(2.5 * z / kFx, 0, 0, 0, 0, 0), K(), {}, source_mask);
  for (int u = 0; u < kW; ++u)  // u + 2.5 samples columns u + 2 and u + 3: both inside from u = 8
    EXPECT_EQ(straddling.valid[0][0][5][u].item<double>(), u >= 8 && u + 2.5 <= kW - 1 ? 1.0 : 0.0) << "column " << u;
  // Without a mask nothing changes.
  const WarpResult unmasked = InverseWarp(image, depth, Pose(3 * z / kFx, 0, 0, 0, 0, 0), K());
  EXPECT_EQ(unmasked.valid.sum().item<double>(), kH * (kW - 3));
}

TEST(InverseWarp, InvalidTargetDepthAndPointsBehindAreMasked) {
  torch::Tensor depth = torch::full({1, 1, kH, kW}, 10.0, torch::kFloat64);
  depth[0][0][5][6] = 0;
  const WarpResult r = InverseWarp(torch::rand({1, 1, kH, kW}, torch::kFloat64), depth, Pose(0, 0, -20, 0, 0, 0), K());
  EXPECT_EQ(r.valid.sum().item<double>(), 0);  // every point ends up behind the source camera
  const WarpResult s = InverseWarp(torch::rand({1, 1, kH, kW}, torch::kFloat64), depth, Pose(0, 0, 0, 0, 0, 0), K());
  EXPECT_EQ(s.valid[0][0][5][6].item<double>(), 0);
}

TEST(InverseWarp, SamplesTheSourceDepth) {
  const torch::Tensor depth = torch::full({1, 1, kH, kW}, 25.0, torch::kFloat64);
  const WarpResult r = InverseWarp(torch::zeros({1, 1, kH, kW}, torch::kFloat64), depth, Pose(0, 0, 5, 0, 0, 0), K(),
                                   torch::full({1, 1, kH, kW}, 30.0, torch::kFloat64));
  // Moving the target's points 5 mm forward in the source: z = 30 there, and the source depth is 30.
  const torch::Tensor valid = r.valid > 0;
  EXPECT_GT(valid.sum().item<int64_t>(), 0);
  EXPECT_LT((r.projected_depth.masked_select(valid) - 30).abs().max().item<double>(), 1e-9);
  EXPECT_LT((r.sampled_source_depth.masked_select(valid) - 30).abs().max().item<double>(), 1e-9);
}

}  // namespace
}  // namespace ddvnb
