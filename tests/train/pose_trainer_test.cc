#include "train/pose_trainer.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/image_io.h"
#include "nets/checkpoint.h"
#include "tests/train/tiny_data.h"

namespace ddvnb {
namespace {
namespace fs = std::filesystem;

using testing::SameParameters;
using testing::TinyDataset;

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
  const PoseTrainSummary straight = TrainPoseNet(with({"train.epochs=2"}), data, dir.Path("straight"), false);
  TrainPoseNet(with({"train.epochs=1"}), data, dir.Path("resumed"), false);
  const PoseTrainSummary resumed = TrainPoseNet(with({"train.epochs=2"}), data, dir.Path("resumed"), true);
  ASSERT_EQ(resumed.epochs.size(), 2u);
  const PoseTrainOptions options = ReadPoseTrainOptions(with({"train.epochs=2"}));
  PoseNet a(options.net), b(options.net);
  LoadNet(*a, options.net.Describe(), dir.Path("straight/pose_net.pt"));
  LoadNet(*b, options.net.Describe(), dir.Path("resumed/pose_net.pt"));
  EXPECT_TRUE(SameParameters(*a, *b));
  EXPECT_EQ(straight.epochs[1].loss, resumed.epochs[1].loss);
  EXPECT_EQ(straight.epochs[1].step, resumed.epochs[1].step);
}

TEST(PoseTrainer, ResumeOnOtherDataIsRefused) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 8, 2);
  const ConfigReader config = PoseConfig({"image_size=64", "train.epochs=2", "train.pairs_per_epoch=4",
                                          "train.batch_size=4"});
  TrainPoseNet(config, data, dir.Path("out"), false);
  const std::string other = TinyDataset(dir, 6, 2, false, "other");
  EXPECT_ERROR_MENTIONS(TrainPoseNet(config, other, dir.Path("out"), true), "training_data.yaml", "data.frames is 16",
                        "gives 12");
  // The same frames from another simulator version.
  std::string meta = ReadFile(data + "/dataset.yaml");
  const std::string version = ConfigReader::FromFile(data + "/dataset.yaml").Get<std::string>("generator_version");
  meta.replace(meta.find(version), version.size(), "ddvnb-sim 0.0");
  WriteFileAtomically(data + "/dataset.yaml", meta);
  EXPECT_ERROR_MENTIONS(TrainPoseNet(config, data, dir.Path("out"), true), "training_data.yaml",
                        "data.generator_version is '" + version + "'", "'ddvnb-sim 0.0'");
}

TEST(PoseTrainer, LiteProfileTrainsOnTinyDataResized) {
  testing::TempDir dir;
  const std::string data = TinyDataset(dir, 8, 2);  // 64x64 depth, resized to the profile's 128
  const PoseTrainSummary summary =
      TrainPoseNet(PoseConfig({"train.epochs=1", "train.pairs_per_epoch=4", "train.batch_size=4"}), data,
                   dir.Path("out"), false);
  EXPECT_EQ(summary.epochs.size(), 1u);
  EXPECT_GT(summary.epochs[0].val_translation_mm, 0);
}

TEST(PoseTrainer, BadInputFailsBeforeTraining) {
  testing::TempDir dir;
  fs::create_directories(dir.Path("empty"));
  EXPECT_ERROR_MENTIONS(TrainPoseNet(PoseConfig({}), dir.Path("empty"), dir.Path("out"), false), "empty", "no sequences");
  const std::string data = TinyDataset(dir, 4, 1);
  EXPECT_ERROR_MENTIONS(TrainPoseNet(PoseConfig({}), data, dir.Path("out"), true), "checkpoint.pt", "resume");
  // A depth map of another size than camera.yaml.
  WriteDepthPng(data + "/case_000/seq_000/depth/000000.png", cv::Mat1f(32, 48, 10.0f));
  EXPECT_ERROR_MENTIONS(TrainPoseNet(PoseConfig({}), data, dir.Path("out"), false), "000000.png", "48x32", "64x64");
  EXPECT_ERROR_MENTIONS(ReadPoseTrainOptions(PoseConfig({"train.epocs=3"})), "train.epocs");
}

}  // namespace
}  // namespace ddvnb
