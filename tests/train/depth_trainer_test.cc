#include "train/depth_trainer.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/frame_preparation.h"
#include "core/image_io.h"
#include "nets/checkpoint.h"
#include "nets/depth_encoding.h"
#include "nets/tensor_image.h"
#include "nets/trained_models.h"
#include "tests/train/tiny_data.h"
#include "train/frame_sequences.h"
#include "train/pose_trainer.h"

namespace ddvnb {
namespace {
namespace fs = std::filesystem;

using testing::ProfileConfig;
using testing::SameParameters;
using testing::TempDir;
using testing::TinyDataset;

// The lite depth profile at 64x64 with few pairs an epoch (a test's own overrides come after, and win).
ConfigReader DepthConfig(const std::string& profile, const std::vector<std::string>& overrides) {
  std::vector<std::string> all = {"image_size=64", "train.pairs_per_epoch=6", "train.validation_frames=4",
                                  "train.decay_epochs=0"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return ProfileConfig(profile, all);
}

// A pose net of the same (64x64) profile, briefly trained.
std::string TinyPoseNet(const TempDir& dir, const std::string& data) {
  PoseTrainRequest request;
  request.data_root = data;
  request.out_dir = dir.Path("pose");
  TrainPoseNet(ProfileConfig("lite/pose.yaml", {"image_size=64", "train.epochs=1", "train.pairs_per_epoch=4",
                                                "train.batch_size=4"}),
               request);
  return dir.Path("pose");
}

class DepthTrainerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    data_ = TinyDataset(dir_, 12, 2, /*rgb=*/true);
    pose_ = TinyPoseNet(dir_, data_);
  }
  DepthTrainRequest Request(const std::string& out) const {
    DepthTrainRequest r;
    r.real_root = r.virtual_root = r.validation_root = data_;
    r.pose_net_dir = pose_;
    r.out_dir = dir_.Path(out);
    return r;
  }
  TempDir dir_;
  std::string data_, pose_;
};

TEST_F(DepthTrainerTest, StepsLowerTheGeneratorLosses) {
  const DepthTrainSummary summary = TrainDepthNet(
      // 24 pairs an epoch: the epoch means of the consistency terms are of a few pairs each, and 6 drew them noisily.
      DepthConfig("lite/depth.yaml", {"train.epochs=4", "losses.warmup_epochs=1", "train.keep_epoch_weights=true",
                                      "train.pairs_per_epoch=24"}),
      Request("out"));
  ASSERT_EQ(summary.epochs.size(), 4u);
  const DepthEpochReport &first = summary.epochs[0], &second = summary.epochs[1], &last = summary.epochs[3];
  EXPECT_LT(last.cycle, first.cycle);
  EXPECT_LT(last.identity, first.identity);
  // Consistency terms exist only after the warm-up, and those of true poses fall with it. L_rec_x warps with the
  // pose net's poses, and this one saw 4 pairs: its warp is not one a depth net can meet (measured: 0.068 -> 0.075
  // over these epochs on the whole-procedure planner's opening).
  EXPECT_EQ(first.rec_x, 0);
  EXPECT_GT(second.rec_x, 0);
  EXPECT_LT(last.rec_xhat, second.rec_xhat);
  EXPECT_LT(last.gc, second.gc);
  ASSERT_TRUE(last.validated);
  EXPECT_GT(last.validation.frames, 0);
  for (const char* file : {"g_depth.pt", "g_image.pt", "d_depth.pt", "d_image.pt", "checkpoint.pt", "depth.yaml",
                           "train_log.csv", "train_log.png", "mosaics/epoch_004.png", "g_depth_best.pt"})
    EXPECT_TRUE(fs::exists(dir_.Path("out/") + file)) << file;
  // The tracker's loader takes what the trainer leaves.
  EXPECT_NO_THROW(LoadTrainedDepthNet(dir_.Path("out"), 64, 150));
  // Every epoch's G_depth is kept: the last is g_depth.pt, the one of lowest validation RMSE g_depth_best.pt.
  size_t best = 0;
  for (size_t e = 0; e < summary.epochs.size(); ++e)
    if (summary.epochs[e].validation.rmse_mean_mm < summary.epochs[best].validation.rmse_mean_mm) best = e;
  const auto epoch_file = [&](size_t e) { return dir_.Path(Cat("out/epochs/g_depth_00", e + 1, ".pt")); };
  const auto same_weights = [&](const std::string& a, const std::string& b) {
    ResnetGenerator net_a = LoadTrainedDepthNet(dir_.Path("out"), 64, 150);
    ResnetGenerator net_b = LoadTrainedDepthNet(dir_.Path("out"), 64, 150);
    LoadNet(*net_a, CheckpointArchitecture(a), a);
    LoadNet(*net_b, CheckpointArchitecture(b), b);
    return SameParameters(*net_a, *net_b);
  };
  for (size_t e = 0; e < summary.epochs.size(); ++e) ASSERT_TRUE(fs::exists(epoch_file(e))) << epoch_file(e);
  EXPECT_TRUE(same_weights(epoch_file(3), dir_.Path("out/g_depth.pt")));
  EXPECT_TRUE(same_weights(epoch_file(best), dir_.Path("out/g_depth_best.pt"))) << "best epoch " << best + 1;
  EXPECT_FALSE(same_weights(epoch_file(0), epoch_file(3)));  // the comparison can fail
}

TEST_F(DepthTrainerTest, ResumeGivesTheSameNextStep) {
  const auto config = [&](int epochs) {
    return DepthConfig("lite/depth.yaml", {Cat("train.epochs=", epochs), "losses.warmup_epochs=1"});
  };
  const DepthTrainSummary straight = TrainDepthNet(config(2), Request("straight"));
  TrainDepthNet(config(1), Request("resumed"));
  DepthTrainRequest resume = Request("resumed");
  resume.resume = true;
  const DepthTrainSummary resumed = TrainDepthNet(config(2), resume);
  ASSERT_EQ(resumed.epochs.size(), 2u);
  EXPECT_EQ(straight.epochs[1].generator, resumed.epochs[1].generator);
  EXPECT_EQ(straight.epochs[1].d_depth, resumed.epochs[1].d_depth);
  EXPECT_EQ(straight.epochs[1].step, resumed.epochs[1].step);
  const ResnetGenerator a = LoadTrainedDepthNet(dir_.Path("straight"), 64, 150);
  const ResnetGenerator b = LoadTrainedDepthNet(dir_.Path("resumed"), 64, 150);
  EXPECT_TRUE(SameParameters(*a, *b));
  // A fresh run into a folder that holds one is refused before it overwrites anything.
  EXPECT_ERROR_MENTIONS(TrainDepthNet(config(2), Request("straight")), "straight", "holds a training", "--resume");
  const ResnetGenerator c = LoadTrainedDepthNet(dir_.Path("straight"), 64, 150);
  EXPECT_TRUE(SameParameters(*a, *c));
}

TEST_F(DepthTrainerTest, WeightAverageIsWhatShipsAndSurvivesAResume) {
  const auto config = [&](int epochs, const char* decay) {
    return DepthConfig("lite/depth.yaml",
                       {Cat("train.epochs=", epochs), "losses.warmup_epochs=1", Cat("train.ema_decay=", decay)});
  };
  const auto weights = [&](const std::string& file) {
    ResnetGenerator net(ReadDepthTrainOptions(config(1, "0.5")).g_depth);
    LoadNet(*net, net->options().Describe(), dir_.Path(file));
    return net->parameters();
  };
  const auto max_difference = [](const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
    double d = 0;
    for (size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).abs().max().item<double>());
    return d;
  };
  // A decay near 0 averages over one step: the shipped net is the trained one.
  TrainDepthNet(config(1, "1e-9"), Request("short"));
  EXPECT_LT(max_difference(weights("short/g_depth.pt"), weights("short/g_depth_training.pt")), 1e-6);
  // A long average lags the trained weights, is what validation scored, and resumes to the same weights.
  const DepthTrainSummary straight = TrainDepthNet(config(2, "0.9"), Request("straight"));
  EXPECT_GT(max_difference(weights("straight/g_depth.pt"), weights("straight/g_depth_training.pt")), 1e-4);
  TrainDepthNet(config(1, "0.9"), Request("resumed"));
  DepthTrainRequest resume = Request("resumed");
  resume.resume = true;
  TrainDepthNet(config(2, "0.9"), resume);
  EXPECT_EQ(max_difference(weights("straight/g_depth.pt"), weights("resumed/g_depth.pt")), 0);
  EXPECT_EQ(max_difference(weights("straight/g_depth_training.pt"), weights("resumed/g_depth_training.pt")), 0);
  // Resuming across a change of the setting would continue from the wrong weights: refused, as any change of the
  // config but train.epochs is (training_data_test.cc).
  DepthTrainRequest resume_plain = Request("straight");
  resume_plain.resume = true;
  EXPECT_ERROR_MENTIONS(TrainDepthNet(config(3, "0"), resume_plain), "straight/depth.yaml", "train.ema_decay",
                        "'0.9'", "'0'");
  TrainDepthNet(config(1, "0"), Request("plain"));
  resume_plain.out_dir = dir_.Path("plain");
  EXPECT_ERROR_MENTIONS(TrainDepthNet(config(2, "0.9"), resume_plain), "plain/depth.yaml", "train.ema_decay");
  // The validation figure is the shipped net's, recomputed here from the file the tracker loads.
  ResnetGenerator shipped = LoadTrainedDepthNet(dir_.Path("straight"), 64, 150);
  const std::vector<FrameSequence> held_out = LoadFrameSequences(data_, 64, 1);
  torch::NoGradGuard no_grad;
  shipped->eval();
  // LoadValidation's pick of 4 of the 2 x 12 frames: every 6th, frames 0 and 6 of each sequence.
  std::vector<DepthFrameMetrics> recomputed;
  for (int sequence : {0, 1})
    for (int frame : {0, 6}) {
      // The true depth as the trainer reads it: through the lens with the frames (the tiny data's camera is the
      // default fisheye).
      const FramePreparer preparer(LoadCamera(Cat(held_out[sequence].path, "/camera.yaml")), 64);
      const std::string file = Cat(held_out[sequence].path, "/depth/", FrameName(frame));
      const cv::Mat1f truth = preparer.PrepareDepth(ReadDepthPng(file), file);
      const cv::Mat1f predicted = TensorToDepth(
          DenormalizeDepth(shipped->forward(FramesToTensor({held_out[sequence].frames[frame]})), 150));
      recomputed.push_back(EvaluateDepthFrame(truth, predicted, 150));
    }
  const DepthMetrics& logged = straight.epochs[1].validation;
  ASSERT_EQ(logged.frames, 4);
  EXPECT_NEAR(SummarizeDepth(recomputed).rmse_mean_mm, logged.rmse_mean_mm, 1e-4);
}

TEST_F(DepthTrainerTest, RealFramesNeverNeedTheirDepthOrPoses) {
  // A copy of the real set whose depth and poses are garbage or gone trains exactly as the original.
  fs::copy(data_, dir_.Path("real"), fs::copy_options::recursive);
  const std::string real_sequence = dir_.Path("real/case_000/seq_000");
  fs::remove_all(real_sequence + "/depth");
  std::ofstream(real_sequence + "/poses.txt") << "not a trajectory\n";
  fs::remove(dir_.Path("real/case_000/seq_001/poses.txt"));
  for (const std::string& file : ListFrames(dir_.Path("real/case_000/seq_001/depth"))) std::ofstream(file) << "x";

  const std::vector<FrameSequence> loaded = LoadFrameSequences(dir_.Path("real"), 64, 1);
  ASSERT_EQ(loaded.size(), 2u);
  EXPECT_EQ(loaded[0].frames.size(), 12u);
  // The frame as FramePreparer makes it (undistorted: the tiny data's camera is the default fisheye; 64x64
  // already, so not resized).
  const std::string original = data_ + "/case_000/seq_000/rgb/000003.png";
  const cv::Mat3b prepared = FramePreparer(LoadCamera(data_ + "/case_000/seq_000/camera.yaml"), 64)
                                 .Prepare(ReadColorImage(original), original);
  EXPECT_EQ(cv::norm(loaded[0].frames[3], prepared, cv::NORM_INF), 0);

  const ConfigReader config = DepthConfig("lite/depth.yaml", {"train.epochs=2", "losses.warmup_epochs=1"});
  DepthTrainRequest with_truth = Request("a"), without = Request("b");
  with_truth.validation_root = without.validation_root = "";
  without.real_root = dir_.Path("real");
  const DepthTrainSummary a = TrainDepthNet(config, with_truth), b = TrainDepthNet(config, without);
  EXPECT_EQ(a.epochs[1].generator, b.epochs[1].generator);
  EXPECT_FALSE(b.epochs[1].validated);
}

TEST_F(DepthTrainerTest, LiteProfileTrainsOnTinyDataResized) {
  // 64x64 frames and depth, resized to the profile's 128; a cyclegan config needs no pose net.
  DepthTrainRequest request = Request("out");
  request.pose_net_dir = "";
  const DepthTrainSummary summary =
      TrainDepthNet(ProfileConfig("lite/cyclegan.yaml", {"train.epochs=1", "train.pairs_per_epoch=1",
                                                         "train.validation_frames=2"}),
                    request);
  ASSERT_EQ(summary.epochs.size(), 1u);
  EXPECT_EQ(summary.epochs[0].validation.frames, 2);
  EXPECT_EQ(ReadColorImage(dir_.Path("out/mosaics/epoch_001.png")).cols, 4 * 128 + 3 * 2);
}

TEST_F(DepthTrainerTest, BadInputFailsBeforeTraining) {
  const ConfigReader config = DepthConfig("lite/depth.yaml", {"train.epochs=1"});
  DepthTrainRequest request = Request("out");
  fs::create_directories(dir_.Path("empty"));
  request.real_root = dir_.Path("empty");
  EXPECT_ERROR_MENTIONS(TrainDepthNet(config, request), "empty", "no sequences");
  // A pose net of another profile: the 128x128 lite pose.yaml for a 64x64 depth run.
  request = Request("out");
  fs::copy(pose_, dir_.Path("pose128"), fs::copy_options::recursive);
  const ConfigReader pose128 = ProfileConfig("lite/pose.yaml", {});
  pose128.SaveEffective(dir_.Path("pose128/pose.yaml"));
  request.pose_net_dir = dir_.Path("pose128");
  EXPECT_ERROR_MENTIONS(TrainDepthNet(config, request), "pose.yaml", "image_size", "128", "64");
  // A pose net of another architecture under the right profile.
  const ConfigReader wider = ProfileConfig("lite/pose.yaml", {"image_size=64", "pose_net.width=0.25"});
  wider.SaveEffective(dir_.Path("pose128/pose.yaml"));
  EXPECT_ERROR_MENTIONS(TrainDepthNet(config, request), "pose_net.pt", "width=0.25");
  // Consistency weights without a pose net.
  request.pose_net_dir = "";
  EXPECT_ERROR_MENTIONS(TrainDepthNet(config, request), "--pose-net");
  // A frame of another size than its camera.yaml.
  request = Request("out");
  WriteImage(data_ + "/case_000/seq_001/rgb/000005.png", cv::Mat3b(32, 48, cv::Vec3b(10, 20, 30)));
  EXPECT_ERROR_MENTIONS(TrainDepthNet(config, request), "000005.png", "48x32", "64x64");
  EXPECT_FALSE(fs::exists(dir_.Path("out/checkpoint.pt")));
  EXPECT_ERROR_MENTIONS(ReadDepthTrainOptions(DepthConfig("lite/depth.yaml", {"losses.tua1=1"})), "losses.tua1");
  request.resume = true;
  EXPECT_ERROR_MENTIONS(TrainDepthNet(config, request), "checkpoint.pt", "resume");
}

}  // namespace
}  // namespace ddvnb
