#include "train/frame_pairs.h"

#include <map>

#include <gtest/gtest.h>

#include "losses/consistency_losses.h"
#include "nets/tensor_image.h"
#include "train/frame_sequences.h"
#include "tests/train/tiny_data.h"

namespace ddvnb {
namespace {

// Every valid pair (t - n, t) of two sequences of 3 and 10 frames with n in [1, 2] comes equally often; before,
// every frame below n was moved to n, so frame n of each sequence came twice as often.
TEST(FramePairs, EveryPairOfAGapIsDrawnAlike) {
  const std::vector<int64_t> offsets = {0, 3, 13};
  std::mt19937_64 rng(5);
  std::map<std::tuple<int, int, int>, int> counts;
  const int draws = 200000;
  for (int i = 0; i < draws; ++i) {
    const FramePair p = DrawFramePair(offsets, 2, rng);
    ASSERT_GE(p.previous, 0);
    ASSERT_LT(p.current, p.sequence == 0 ? 3 : 10);
    ASSERT_TRUE(p.current - p.previous == 1 || p.current - p.previous == 2);
    ++counts[{p.sequence, p.previous, p.current}];
  }
  // Gap 1: 2 + 9 pairs, gap 2: 1 + 8; a gap drawn uniformly and a frame uniformly, redrawn when it has no frame n
  // before it, make all 20 equally likely.
  ASSERT_EQ(counts.size(), 20u);
  for (const auto& [pair, count] : counts) EXPECT_NEAR(count, draws / 20.0, draws / 20.0 * 0.05);
  EXPECT_FALSE(HasFramePairs({0, 1, 2}));
  EXPECT_TRUE(HasFramePairs({0, 1, 3}));
}

// A view-independent paint of frame f of a sequence: each pixel's colour a smooth function of the world point its
// true depth puts there (0 where no surface), as a G_image true to the geometry would draw.
torch::Tensor PaintedFrame(const DepthSequence& s, int f) {
  const Camera& c = s.camera;
  const cv::Mat1f& depth = s.depth[f];
  torch::Tensor image = torch::zeros({1, 3, depth.rows, depth.cols});
  auto pixels = image.accessor<float, 4>();
  const Eigen::Vector3d directions[3] = {{1, 0.3, 0.2}, {-0.2, 1, 0.4}, {0.3, -0.4, 1}};
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      if (!(depth(v, u) > 0)) continue;
      const Eigen::Vector3d point = s.poses[f].world_from_cam * c.BackProject(Eigen::Vector2d(u, v), depth(v, u));
      for (int k = 0; k < 3; ++k) pixels[0][k][v][u] = static_cast<float>(std::sin(point.dot(directions[k]) / 3.0));
    }
  return image;
}

// The trainer's own L_rec_x^ path (its pair batch, its loss) on one simulated pair of true depth and true pose, its
// frames painted by world point: the warp lines them up to interpolation error. The depth maps swapped, the frames
// swapped or the pose inverted, it does not. Before, swapping z_prev and z_cur or passing cur_from_prev passed
// every test.
TEST(FramePairs, TheTrainersViewConsistencyOfAVirtualPairIsSmallOnlyForTheTruth) {
  testing::TempDir dir;
  const std::vector<DepthSequence> depth = LoadDepthSequences(testing::TinyDataset(dir, 40, 1), 64);
  const FramePair pair{0, 0, 39};
  const VirtualPairBatch batch = MakeVirtualPairBatch(depth, {pair});
  const torch::Tensor prev_mm = batch.depth_mm.slice(0, 0, 1), cur_mm = batch.depth_mm.slice(0, 1);
  const torch::Tensor x_prev = PaintedFrame(depth[0], pair.previous), x_cur = PaintedFrame(depth[0], pair.current);
  const auto loss = [&](const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& a_mm,
                        const torch::Tensor& b_mm, const torch::Tensor& pose) {
    return GeneratedViewConsistencyLoss(a, b, a_mm, b_mm, pose, batch.K).item<double>();
  };
  const double truth = loss(x_prev, x_cur, prev_mm, cur_mm, batch.prev_from_cur);
  const double depth_swapped = loss(x_prev, x_cur, cur_mm, prev_mm, batch.prev_from_cur);
  const double frames_swapped = loss(x_cur, x_prev, prev_mm, cur_mm, batch.prev_from_cur);
  const double inverted = loss(x_prev, x_cur, prev_mm, cur_mm, torch::inverse(batch.prev_from_cur));
  const double unmoved = loss(x_prev, x_cur, prev_mm, cur_mm, torch::eye(4).unsqueeze(0));
  EXPECT_LT(truth, 0.05) << "truth " << truth;  // bilinear interpolation of the paint, of amplitude 1 (0.023)
  for (const double wrong : {depth_swapped, frames_swapped, inverted, unmoved})
    EXPECT_GT(wrong, 3 * truth) << "truth " << truth << " depth swapped " << depth_swapped << " frames swapped "
                                << frames_swapped << " inverted " << inverted << " unmoved " << unmoved;
}

}  // namespace
}  // namespace ddvnb
