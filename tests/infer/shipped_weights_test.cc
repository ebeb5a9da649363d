// A regression guard on the shipped lite weights (weights/lite/, made by scripts/train-lite.sh): on frames of an
// airway they never saw, the depth net must stay close to what its own training log measured on unseen data and
// beat the best constant depth; the ego-motion net must beat "no motion".
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/depth_metrics.h"
#include "core/image_io.h"
#include "core/se3.h"
#include "infer/sources.h"
#include "nets/trained_models.h"
#include "sim/dataset_builder.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {
namespace fs = std::filesystem;

const std::string kSource = DDVNB_SOURCE_DIR;
const std::string kWeights = kSource + "/weights/lite";

// The value of `column` at `epoch` in a training log (CSV, the epoch in its first column).
double LoggedAt(const std::string& csv, const std::string& column, int epoch) {
  std::istringstream in(ReadFile(csv));
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream h(header);
  for (std::string f; std::getline(h, f, ',');) names.push_back(f);
  const size_t index = std::find(names.begin(), names.end(), column) - names.begin();
  if (index == names.size()) ADD_FAILURE() << csv << ": no column " << column;
  while (std::getline(in, line)) {
    std::vector<std::string> values;
    std::stringstream v(line);
    for (std::string f; std::getline(v, f, ',');) values.push_back(f);
    if (index < values.size() && !values[index].empty() && std::stoi(values[0]) == epoch)
      return std::stod(values[index]);
  }
  ADD_FAILURE() << csv << ": no " << column << " at epoch " << epoch;
  return std::numeric_limits<double>::quiet_NaN();
}

class ShippedWeightsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(kWeights + "/g_depth.pt")) return;
    // An unseen patient-style airway (seed outside the training set), kept small for test time.
    const ConfigReader config = ConfigReader::FromFile(
        kSource + "/configs/sim/patient.yaml",
        {"dataset.cases=1", "dataset.sequences_per_case=1", "dataset.seed=31337", "dataset.image_size=128",
         "path.frames=40", "airway.max_generation=4", "mesher.voxel_mm=0.8"});
    dir_ = new testing::TempDir;
    BuildDataset(ReadDatasetOptions(config), dir_->Path("data"), config.EffectiveYaml(), 2);
  }
  static void TearDownTestSuite() { delete dir_; }
  void SetUp() override {
    if (!fs::exists(kWeights + "/g_depth.pt")) GTEST_SKIP() << "no shipped weights in " << kWeights;
  }
  static std::string Sequence() { return dir_->Path("data/case_000/seq_000"); }
  static testing::TempDir* dir_;
};
testing::TempDir* ShippedWeightsTest::dir_ = nullptr;

TEST_F(ShippedWeightsTest, DepthNetOnAnUnseenAirway) {
  const double z_max = 150;
  NetworkDepthSource source(Sequence() + "/rgb", LoadCamera(Sequence() + "/camera.yaml"),
                            LoadTrainedDepthNet(kWeights, 128, z_max), 128, z_max, torch::kCPU);
  const std::vector<std::string> truth_files = ListFrames(Sequence() + "/depth");
  std::vector<DepthFrameMetrics> net, constant;
  for (int i = 0; i < source.Frames(); i += 4) {
    const cv::Mat1f truth = cv::min(ReadDepthPng(truth_files[i]), float(z_max));
    net.push_back(EvaluateDepthFrame(truth, source.Depth(i), z_max));
    // The best constant map: the true mean depth.
    constant.push_back(EvaluateDepthFrame(truth, cv::Mat1f(truth.size(), float(cv::mean(truth, truth > 0)[0])), z_max));
  }
  const DepthMetrics ours = SummarizeDepth(net), flat = SummarizeDepth(constant);
  std::cout << "shipped G_depth on an unseen airway: RMSE " << ours.rmse_mean_mm << " mm (best constant "
            << flat.rmse_mean_mm << " mm), NCC " << ours.ncc_mean << ", scale drift " << ours.scale_drift_mean << "\n";
  // The shipped epoch is the one that tracked best (scripts/choose-epoch.sh), not the one of lowest RMSE.
  const int epoch = ConfigReader::FromFile(kWeights + "/depth_chosen_epoch.yaml").Get<int>("epoch");
  const double logged_rmse = LoggedAt(kWeights + "/depth_train_log.csv", "val_rmse_mm", epoch);
  EXPECT_LT(ours.rmse_mean_mm, 1.5 * logged_rmse + 2.0)
      << "validation RMSE logged at epoch " << epoch << ": " << logged_rmse;
  EXPECT_LT(ours.rmse_mean_mm, flat.rmse_mean_mm);
  EXPECT_GT(ours.ncc_mean, 0.3);
}

TEST_F(ShippedWeightsTest, EgoMotionNetBeatsNoMotion) {
  PoseNetEgoMotion ego(LoadTrainedPoseNet(kWeights, 128, 150), 150, torch::kCPU);
  const Trajectory poses = ReadTumTrajectory(Sequence() + "/poses.txt");
  GroundTruthDepthSource depth(Sequence() + "/depth", LoadCamera(Sequence() + "/camera.yaml"), 128);
  double net_error = 0, motion = 0;
  int pairs = 0;
  for (int a = 0; a + 5 < depth.Frames(); a += 5, ++pairs) {
    const Eigen::Isometry3d truth = RelativePose(poses[a].world_from_cam, poses[a + 5].world_from_cam);
    const Eigen::Isometry3d estimate = ego.RefFromCur(a, depth.Depth(a), a + 5, depth);
    net_error += (estimate.translation() - truth.translation()).norm();
    motion += truth.translation().norm();
  }
  std::cout << "shipped ego-motion net, frames 5 apart: translation error " << net_error / pairs << " mm, motion "
            << motion / pairs << " mm\n";
  EXPECT_LT(net_error / pairs, motion / pairs) << "mean translation error vs mean motion, mm, frames 5 apart";
}

// A simulator change (other airways, paths or shading) must come with weights retrained on its frames: the guard
// above simulates with this build, and reproduce.sh uses the weights only on data of the version they record.
// Every input of both nets is recorded (train/training_data.h), each with this simulator's version.
TEST(ShippedWeights, TrainedOnThisSimulatorVersion) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> records = {
      {"pose_training_data.yaml", {"data"}}, {"depth_training_data.yaml", {"real", "virtual", "validation"}}};
  for (const auto& [file, roles] : records) {
    const ConfigReader record = ConfigReader::FromFile(kWeights + "/" + file);
    EXPECT_EQ(record.Keys(), roles) << file;
    for (const std::string& role : record.Keys())
      EXPECT_EQ(record.Section(role).Get<std::string>("generator_version"), kGeneratorVersion)
          << "weights/lite/" << file << ": " << role << " is from another simulator; retrain with scripts/train-lite.sh";
  }
}

}  // namespace
}  // namespace ddvnb
