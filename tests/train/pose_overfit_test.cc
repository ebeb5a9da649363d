// The ego-motion net must be able to memorise a handful of depth pairs: if it cannot, no amount of data helps.
#include <gtest/gtest.h>

#include "core/config.h"
#include "core/se3.h"
#include "losses/pose_loss.h"
#include "nets/depth_encoding.h"
#include "nets/net_config.h"
#include "nets/tensor_image.h"
#include "tests/train/tiny_data.h"
#include "train/depth_sequences.h"

namespace ddvnb {
namespace {

TEST(PoseNetOverfit, AHandfulOfPairsToNearZeroError) {
  testing::TempDir dir;
  const int size = 64;
  const DepthSequence sequence = LoadDepthSequences(testing::TinyDataset(dir, 12, 1), size).at(0);
  // Forward and backward pairs, 5 frames apart: the net has to tell the order of the two maps.
  const std::vector<std::pair<int, int>> pairs = {{0, 5}, {2, 7}, {6, 1}, {9, 4}};
  const int n = static_cast<int>(pairs.size());
  std::vector<cv::Mat1f> maps_a, maps_b;
  torch::Tensor target = torch::empty({n, 6});
  for (int i = 0; i < n; ++i) {
    maps_a.push_back(sequence.depth[pairs[i].first]);
    maps_b.push_back(sequence.depth[pairs[i].second]);
    const Vector6d v = VectorFromPose(RelativePose(sequence.poses[pairs[i].first].world_from_cam,
                                                   sequence.poses[pairs[i].second].world_from_cam));
    for (int k = 0; k < 6; ++k) target[i][k] = float(v[k]);
  }
  torch::Tensor a = DepthToTensor(maps_a), b = DepthToTensor(maps_b);
  a = NormalizeDepth(a, 150);
  b = NormalizeDepth(b, 150);

  torch::manual_seed(1);
  PoseNet net(ReadPoseNetOptions(testing::ProfileConfig("lite/pose.yaml", {}).Section("pose_net")));
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(3e-4));
  const double rotation_weight = 100;
  const double initial_loss = PoseLoss(net->forward(a, b), target, rotation_weight).item<double>();
  for (int step = 0; step < 400; ++step) {
    if (step == 300) static_cast<torch::optim::AdamOptions&>(adam.param_groups()[0].options()).lr(3e-5);
    adam.zero_grad();
    PoseLoss(net->forward(a, b), target, rotation_weight).backward();
    adam.step();
  }
  torch::NoGradGuard no_grad;
  const torch::Tensor predicted = net->forward(a, b);
  const double final_loss = PoseLoss(predicted, target, rotation_weight).item<double>();
  EXPECT_LT(final_loss, 0.05 * initial_loss) << "initial " << initial_loss << ", final " << final_loss;
  for (int i = 0; i < n; ++i) {
    Vector6d p, t;
    for (int k = 0; k < 6; ++k) p[k] = predicted[i][k].item<double>(), t[k] = target[i][k].item<double>();
    const Eigen::Isometry3d pp = PoseFromVector(p), tt = PoseFromVector(t);
    // Targets are 0.5-0.9 mm and 0.5-0.8 deg.
    EXPECT_LT((pp.translation() - tt.translation()).norm(), 0.05) << "pair " << i;
    EXPECT_LT(RotationAngle(pp.linear(), tt.linear()) * 180 / M_PI, 0.05) << "pair " << i;
  }
}

}  // namespace
}  // namespace ddvnb
