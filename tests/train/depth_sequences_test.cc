#include "train/depth_sequences.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/image_io.h"
#include "core/trajectory_io.h"
#include "nets/depth_encoding.h"
#include "nets/tensor_image.h"
#include "nets/trained_models.h"
#include "tests/train/tiny_data.h"
#include "train/frame_sequences.h"

namespace ddvnb {
namespace {
namespace fs = std::filesystem;

using testing::TinyDataset;

constexpr int kSize = 128;  // the shipped lite depth net's input
constexpr double kZMaxMm = 150;

ResnetGenerator ShippedDepthNet() {
  return LoadTrainedDepthNet(std::string(DDVNB_SOURCE_DIR) + "/weights/lite", kSize, kZMaxMm);
}

// Against a second route: the net run on each prepared frame alone (the loader runs batches).
TEST(LoadEstimatedDepthSequences, IsTheDepthNetOnEachPreparedFrame) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 5, 2, /*rgb=*/true);
  ResnetGenerator g_depth = ShippedDepthNet();
  const std::vector<DepthSequence> estimated =
      LoadEstimatedDepthSequences(data, kSize, g_depth, kZMaxMm, torch::kCPU, 1);
  const std::vector<DepthSequence> truth = LoadDepthSequences(data, kSize);
  const std::vector<FrameSequence> videos = LoadFrameSequences(data, kSize, 1);
  ASSERT_EQ(estimated.size(), 2u);
  torch::NoGradGuard no_grad;
  for (size_t k = 0; k < estimated.size(); ++k) {
    EXPECT_EQ(estimated[k].path, truth[k].path);
    EXPECT_EQ(estimated[k].camera.K(), truth[k].camera.K());
    ASSERT_EQ(estimated[k].poses.size(), truth[k].poses.size());
    ASSERT_EQ(estimated[k].depth.size(), 5u);
    for (size_t i = 0; i < estimated[k].depth.size(); ++i) {
      EXPECT_TRUE(estimated[k].poses[i].world_from_cam.isApprox(truth[k].poses[i].world_from_cam, 0));
      const cv::Mat1f alone = TensorToDepth(
          DenormalizeDepth(g_depth->forward(FramesToTensor({videos[k].frames[i]})), kZMaxMm));
      EXPECT_LT(cv::norm(estimated[k].depth[i], alone, cv::NORM_INF), 1e-3) << "sequence " << k << " frame " << i;
      // Estimated, not the true depth passed through.
      EXPECT_GT(cv::norm(estimated[k].depth[i], truth[k].depth[i], cv::NORM_INF), 0.1);
    }
  }
}

TEST(LoadEstimatedDepthSequences, NeedsTheTruePosesOfEveryFrame) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 4, 1, /*rgb=*/true);
  const std::string poses = data + "/case_000/seq_000/poses.txt";
  std::string text = ReadFile(poses);
  WriteFileAtomically(poses, text.substr(0, text.rfind('\n', text.size() - 2) + 1));  // the last pose dropped
  EXPECT_ERROR_MENTIONS(LoadEstimatedDepthSequences(data, kSize, ShippedDepthNet(), kZMaxMm, torch::kCPU, 1),
                        "poses.txt", "3 poses", "4 frames");
  fs::remove(poses);
  EXPECT_ERROR_MENTIONS(LoadEstimatedDepthSequences(data, kSize, ShippedDepthNet(), kZMaxMm, torch::kCPU, 1),
                        "poses.txt", "missing");
}

// A sequence rendered from a deforming body: its frames' geometry is the body's, so the poses that relate one frame
// to another are poses_body.txt's (poses.txt is where on the model the scope is).
TEST(LoadDepthSequences, TakesTheBodysPosesWhereTheSequenceHasThem) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 4, 1, /*rgb=*/false);
  const std::string folder = data + "/case_000/seq_000";
  Trajectory body = ReadTumTrajectory(folder + "/poses.txt");
  for (StampedPose& pose : body) pose.world_from_cam.translation() += Eigen::Vector3d(0.5, 0, 1);
  WriteTumTrajectory(folder + "/poses_body.txt", body);
  const std::vector<DepthSequence> loaded = LoadDepthSequences(data, kSize);
  ASSERT_EQ(loaded.size(), 1u);
  ASSERT_EQ(loaded[0].poses.size(), body.size());
  for (size_t i = 0; i < body.size(); ++i)
    EXPECT_TRUE(loaded[0].poses[i].world_from_cam.isApprox(body[i].world_from_cam, 1e-12)) << "frame " << i;
  body.pop_back();
  WriteTumTrajectory(folder + "/poses_body.txt", body);
  EXPECT_ERROR_MENTIONS(LoadDepthSequences(data, kSize), "poses_body.txt", "3 poses");
}

}  // namespace
}  // namespace ddvnb
