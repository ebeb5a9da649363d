#include "train/pose_trainer.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/image_io.h"
#include "nets/checkpoint.h"
#include "train/depth_sequences.h"
#include "nets/tensor_image.h"
#include "nets/depth_encoding.h"
#include "core/se3.h"
#include "tests/train/tiny_data.h"

namespace ddvnb {
namespace {
namespace fs = std::filesystem;

using testing::SameParameters;
using testing::TinyDataset;

PoseTrainRequest Request(const std::string& data, const std::string& out, bool resume) {
  PoseTrainRequest request;
  request.data_root = data;
  request.out_dir = out;
  request.resume = resume;
  return request;
}

ConfigReader PoseConfig(std::vector<std::string> overrides) {
  return testing::ProfileConfig("lite/pose.yaml", std::move(overrides));
}

TEST(PoseTrainer, ResumeGivesTheSameNextStep) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 12, 2);
  const std::vector<std::string> base = {"image_size=64", "train.pairs_per_epoch=8", "train.batch_size=4"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), base.begin(), base.end());
    return PoseConfig(extra);
  };
  const PoseTrainSummary straight = TrainPoseNet(with({"train.epochs=2"}), Request(data, dir.Path("straight"), false));
  TrainPoseNet(with({"train.epochs=1"}), Request(data, dir.Path("resumed"), false));
  const PoseTrainSummary resumed = TrainPoseNet(with({"train.epochs=2"}), Request(data, dir.Path("resumed"), true));
  ASSERT_EQ(resumed.epochs.size(), 2u);
  const PoseTrainOptions options = ReadPoseTrainOptions(with({"train.epochs=2"}));
  PoseNet a(options.net), b(options.net);
  LoadNet(*a, options.net.Describe(), dir.Path("straight/pose_net.pt"));
  LoadNet(*b, options.net.Describe(), dir.Path("resumed/pose_net.pt"));
  EXPECT_TRUE(SameParameters(*a, *b));
  EXPECT_EQ(straight.epochs[1].loss, resumed.epochs[1].loss);
  EXPECT_EQ(straight.epochs[1].step, resumed.epochs[1].step);
  // The log read back at the resume is the log written (the held-out sequence's validation included).
  EXPECT_TRUE(resumed.epochs[0].validated);
  EXPECT_NEAR(resumed.epochs[0].val_translation_mm, straight.epochs[0].val_translation_mm, 1e-4);
  EXPECT_NEAR(resumed.epochs[0].val_rotation_deg, straight.epochs[0].val_rotation_deg, 1e-4);
  // Training again into a folder that holds a run is refused: it would mix two runs' files.
  EXPECT_ERROR_MENTIONS(TrainPoseNet(with({"train.epochs=2"}), Request(data, dir.Path("straight"), false)),
                        "straight", "holds a training", "--resume");
}

// A run killed after it wrote epoch 2's pose_net.pt but before epoch 2's checkpoint.pt: the resume starts from
// the checkpoint's own net of epoch 1, not from the newer file beside it (with epoch 1's optimiser), and ends
// where a run never killed ends.
TEST(PoseTrainer, AResumeStartsFromTheCheckpointsOwnNet) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 12, 2);
  const auto with = [](const std::string& epochs) {
    return PoseConfig({epochs, "image_size=64", "train.pairs_per_epoch=8", "train.batch_size=4"});
  };
  TrainPoseNet(with("train.epochs=2"), Request(data, dir.Path("straight"), false));
  TrainPoseNet(with("train.epochs=1"), Request(data, dir.Path("killed"), false));
  const std::string epoch_one = ReadFile(dir.Path("killed/checkpoint.pt"));
  TrainPoseNet(with("train.epochs=2"), Request(data, dir.Path("killed"), true));
  WriteFileAtomically(dir.Path("killed/checkpoint.pt"), epoch_one);  // as if killed before this write
  TrainPoseNet(with("train.epochs=2"), Request(data, dir.Path("killed"), true));
  const PoseTrainOptions options = ReadPoseTrainOptions(with("train.epochs=2"));
  PoseNet a(options.net), b(options.net);
  LoadNet(*a, options.net.Describe(), dir.Path("straight/pose_net.pt"));
  LoadNet(*b, options.net.Describe(), dir.Path("killed/pose_net.pt"));
  EXPECT_TRUE(SameParameters(*a, *b));
}

TEST(PoseTrainer, OneSequenceHasNoValidationRatherThanAZeroError) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 12, 1);
  const std::vector<std::string> base = {"image_size=64", "train.pairs_per_epoch=4", "train.batch_size=4"};
  auto with = [&](std::string epochs) {
    std::vector<std::string> all = base;
    all.push_back("train.epochs=" + epochs);
    return PoseConfig(all);
  };
  const PoseTrainSummary one = TrainPoseNet(with("1"), Request(data, dir.Path("out"), false));
  ASSERT_EQ(one.epochs.size(), 1u);
  EXPECT_FALSE(one.epochs[0].validated);
  EXPECT_NE(one.BriefReport().find("no validation"), std::string::npos) << one.BriefReport();
  const std::string log = ReadFile(dir.Path("out/train_log.csv"));
  EXPECT_NE(log.find("\n1,1,"), std::string::npos) << log;
  EXPECT_NE(log.find(",,,"), std::string::npos) << log;  // empty validation fields, not 0 mm
  const PoseTrainSummary resumed = TrainPoseNet(with("2"), Request(data, dir.Path("out"), true));
  ASSERT_EQ(resumed.epochs.size(), 2u);
  EXPECT_FALSE(resumed.epochs[0].validated);
  EXPECT_NEAR(resumed.epochs[0].loss, one.epochs[0].loss, 1e-4);  // as the log keeps it
  // A log that is not one is named at the resume.
  WriteFileAtomically(dir.Path("out/train_log.csv"), "epoch,step,loss,val_translation_mm,val_rotation_deg,seconds\n1,x\n");
  EXPECT_ERROR_MENTIONS(TrainPoseNet(with("3"), Request(data, dir.Path("out"), true)), "train_log.csv:2", "fields");
}

TEST(PoseTrainer, ResumeOnOtherDataIsRefused) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 8, 2);
  const ConfigReader config = PoseConfig({"image_size=64", "train.epochs=2", "train.pairs_per_epoch=4",
                                          "train.batch_size=4"});
  TrainPoseNet(config, Request(data, dir.Path("out"), false));
  const std::string other = TinyDataset(dir, 6, 2, false, "other");
  EXPECT_ERROR_MENTIONS(TrainPoseNet(config, Request(other, dir.Path("out"), true)), "training_data.yaml",
                        "data.frames is 16", "gives 12");
  // The same frames from another simulator version.
  std::string meta = ReadFile(data + "/dataset.yaml");
  const std::string version = ConfigReader::FromFile(data + "/dataset.yaml").Get<std::string>("generator_version");
  meta.replace(meta.find(version), version.size(), "ddvnb-sim 0.0");
  WriteFileAtomically(data + "/dataset.yaml", meta);
  EXPECT_ERROR_MENTIONS(TrainPoseNet(config, Request(data, dir.Path("out"), true)), "training_data.yaml",
                        "data.generator_version is '" + version + "'", "'ddvnb-sim 0.0'");
}

TEST(PoseTrainer, LiteProfileTrainsOnTinyDataResized) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 8, 2);  // 64x64 depth, resized to the profile's 128
  const ConfigReader config = PoseConfig({"train.epochs=1", "train.pairs_per_epoch=4", "train.batch_size=4"});
  const PoseTrainSummary summary = TrainPoseNet(config, Request(data, dir.Path("out"), false));
  ASSERT_EQ(summary.epochs.size(), 1u);
  ASSERT_TRUE(summary.epochs[0].validated);
  // The validation error, recomputed by hand from the saved net on the held-out sequence (the last one): its
  // pairs of frames 5 apart, at the profile's 128 px, true depth's misses at z_max.
  const PoseTrainOptions options = ReadPoseTrainOptions(config);
  PoseNet net(options.net);
  LoadNet(*net, options.net.Describe(), dir.Path("out/pose_net.pt"));
  net->eval();
  torch::NoGradGuard no_grad;
  const DepthSequence held_out = LoadDepthSequences(data, 128).back();
  ASSERT_EQ(held_out.depth.front().cols, 128);
  double error_mm = 0;
  int pairs = 0;
  for (int a = 0; a + 5 < static_cast<int>(held_out.depth.size()); a += 5, ++pairs) {
    const auto input = [&](int f) { return NormalizeTrueDepth(DepthToTensor({held_out.depth[f]}), options.z_max_mm); };
    const torch::Tensor predicted = net->forward(input(a), input(a + 5)).to(torch::kFloat64);
    Vector6d v;
    for (int k = 0; k < 6; ++k) v[k] = predicted[0][k].item<double>();
    const Eigen::Isometry3d truth = RelativePose(held_out.poses[a].world_from_cam, held_out.poses[a + 5].world_from_cam);
    error_mm += (PoseFromVector(v).translation() - truth.translation()).norm();
  }
  ASSERT_GT(pairs, 0);
  EXPECT_NEAR(summary.epochs[0].val_translation_mm, error_mm / pairs, 1e-4);
}

TEST(PoseTrainer, TrainsOnADepthNetsEstimatesWhenGivenOne) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 6, 2, /*rgb=*/true);
  const ConfigReader config = PoseConfig({"train.epochs=1", "train.pairs_per_epoch=4", "train.batch_size=4"});
  PoseTrainRequest request = Request(data, dir.Path("estimated"), false);
  request.depth_net_dir = std::string(DDVNB_SOURCE_DIR) + "/weights/lite";
  const PoseTrainSummary estimated = TrainPoseNet(config, request);
  const PoseTrainSummary virtual_depth = TrainPoseNet(config, Request(data, dir.Path("virtual"), false));
  // Same seed, same pairs: only the depth differs, so the first epoch's loss does too.
  ASSERT_EQ(estimated.epochs.size(), 1u);
  EXPECT_NE(estimated.epochs[0].loss, virtual_depth.epochs[0].loss);
  const ConfigReader record = ConfigReader::FromFile(dir.Path("estimated/training_data.yaml"));
  EXPECT_EQ(record.Section("depth_net").Get<int64_t>("frames"), 12);
  // What the net was trained on includes the depth net: resuming on the true depth is refused.
  EXPECT_ERROR_MENTIONS(TrainPoseNet(config, Request(data, dir.Path("estimated"), true)), "training_data.yaml",
                        "depth_net is recorded");
  // A dataset without frames for the depth net.
  request.data_root = TinyDataset(dir, 4, 1, /*rgb=*/false, "depth_only");
  request.out_dir = dir.Path("depth_only_out");
  EXPECT_ERROR_MENTIONS(TrainPoseNet(config, request), "depth_only", "rgb/");
}

TEST(PoseTrainer, BadInputFailsBeforeTraining) {
  testing::TempDir dir;
  fs::create_directories(dir.Path("empty"));
  EXPECT_ERROR_MENTIONS(TrainPoseNet(PoseConfig({}), Request(dir.Path("empty"), dir.Path("out"), false)), "empty",
                        "no sequences");
  const std::string data = TinyDataset(dir, 4, 1);
  EXPECT_ERROR_MENTIONS(TrainPoseNet(PoseConfig({}), Request(data, dir.Path("out"), true)), "checkpoint.pt", "resume");
  // A depth map of another size than camera.yaml.
  WriteDepthPng(data + "/case_000/seq_000/depth/000000.png", cv::Mat1f(32, 48, 10.0f));
  EXPECT_ERROR_MENTIONS(TrainPoseNet(PoseConfig({}), Request(data, dir.Path("out"), false)), "000000.png", "48x32",
                        "64x64");
  EXPECT_ERROR_MENTIONS(ReadPoseTrainOptions(PoseConfig({"train.epocs=3"})), "train.epocs");
}

}  // namespace
}  // namespace ddvnb
