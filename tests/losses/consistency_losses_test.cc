#include "losses/consistency_losses.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "losses/pose_conversion.h"

namespace ddvnb {
namespace {

constexpr int kH = 24, kW = 32;
constexpr double kFx = 20, kFy = 20, kCx = 15.5, kCy = 11.5;

torch::Tensor K() { return IntrinsicsTensor(kFx, kFy, kCx, kCy); }

// Depth of the plane n . X = d seen from a camera whose frame is cam_from_plane_frame (4x4) applied to the plane.
// The plane in camera coordinates: n_c . X = d_c; the ray (xn, yn, 1) z hits it at z = d_c / (n_c . (xn, yn, 1)).
torch::Tensor PlaneDepth(const Eigen::Vector3d& n_c, double d_c) {
  torch::Tensor depth = torch::zeros({1, 1, kH, kW}, torch::kFloat64);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      const Eigen::Vector3d ray((u - kCx) / kFx, (v - kCy) / kFy, 1);
      depth[0][0][v][u] = d_c / n_c.dot(ray);
    }
  return depth;
}

TEST(GeometryConsistency, ZeroForOneRigidSceneAndTheTruePose) {
  // A tilted plane seen by a target camera and by a source camera moved by source_from_target.
  const Eigen::Vector3d n_t = Eigen::Vector3d(0.2, -0.1, 1).normalized();
  const double d_t = 30;
  const torch::Tensor pose = PoseVectorToMatrix(torch::tensor({{1.0, -0.5, 2.0, 0.02, 0.01, -0.03}}, torch::kFloat64));
  Eigen::Matrix4d source_from_target;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) source_from_target(r, c) = pose[0][r][c].item<double>();
  // Plane in the source frame: n_s = R n_t, d_s = d_t + n_s . t.
  const Eigen::Vector3d n_s = source_from_target.topLeftCorner<3, 3>() * n_t;
  const double d_s = d_t + n_s.dot(source_from_target.topRightCorner<3, 1>());
  const torch::Tensor target_depth = PlaneDepth(n_t, d_t), source_depth = PlaneDepth(n_s, d_s);
  const WarpResult warp = InverseWarp(source_depth, target_depth, pose, K(), source_depth);
  ASSERT_GT(warp.valid.sum().item<double>(), kH * kW / 2);
  // Bilinear interpolation of 1/linear depth leaves a tiny residue.
  EXPECT_LT(GeometryConsistencyLoss(warp).item<double>(), 1e-4);
  // A wrong scale of the target depth breaks it.
  const WarpResult scaled = InverseWarp(source_depth, target_depth * 1.3, pose, K(), source_depth);
  EXPECT_GT(GeometryConsistencyLoss(scaled).item<double>(), 0.05);
}

TEST(GeometryConsistency, SmallMasksStillCount) {
  // Four valid pixels with a known difference: |40 - 60| / 100 = 0.2; no early return to zero.
  WarpResult warp;
  warp.valid = torch::zeros({1, 1, 8, 8}, torch::kFloat64);
  warp.projected_depth = torch::full({1, 1, 8, 8}, 40.0, torch::kFloat64);
  warp.sampled_source_depth = torch::full({1, 1, 8, 8}, 60.0, torch::kFloat64);
  warp.valid.slice(2, 2, 4).slice(3, 2, 4).fill_(1);
  EXPECT_NEAR(GeometryConsistencyLoss(warp).item<double>(), 0.2, 1e-12);
  // The scope mask removes pixels too.
  torch::Tensor mask = torch::ones({1, 1, 8, 8}, torch::kFloat64);
  mask[0][0][2][2] = 0;
  EXPECT_NEAR(GeometryConsistencyLoss(warp, mask).item<double>(), 0.2, 1e-12);
  EXPECT_EQ(GeometryConsistencyLoss(WarpResult{warp.warped, warp.valid * 0, warp.projected_depth,
                                               warp.sampled_source_depth})
                .item<double>(),
            0.0);
}

TEST(ViewConsistency, ZeroForAnExactWarpPair) {
  // The source is linear in (u, v); the target is, by construction, the source seen through the homography of a
  // pure rotation, so the warped source equals the target exactly on V.
  const torch::Tensor pose = PoseVectorToMatrix(torch::tensor({{0.0, 0.0, 0.0, 0.03, -0.02, 0.04}}, torch::kFloat64));
  const torch::Tensor H = K().matmul(pose[0].slice(0, 0, 3).slice(1, 0, 3)).matmul(torch::inverse(K()));
  torch::Tensor source = torch::zeros({1, 1, kH, kW}, torch::kFloat64), target = torch::zeros_like(source);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      source[0][0][v][u] = 0.5 * u + 0.25 * v;
      const torch::Tensor p = H.matmul(torch::tensor({double(u), double(v), 1.0}, torch::kFloat64));
      target[0][0][v][u] = 0.5 * (p[0] / p[2]) + 0.25 * (p[1] / p[2]);
    }
  const WarpResult warp = InverseWarp(source, torch::full({1, 1, kH, kW}, 20.0, torch::kFloat64), pose, K());
  EXPECT_LT(ViewConsistencyLoss(warp, target).item<double>(), 1e-9);
  EXPECT_GT(ViewConsistencyLoss(warp, target + 0.1).item<double>(), 0.09);
}

}  // namespace
}  // namespace ddvnb
