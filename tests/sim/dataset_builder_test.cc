#include "sim/dataset_builder.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/frame_preparation.h"
#include "core/image_io.h"
#include "core/trajectory_io.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {
namespace fs = std::filesystem;

const std::string kTiny = std::string(DDVNB_SOURCE_DIR) + "/configs/sim/tiny.yaml";

std::map<std::string, std::string> ReadTree(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) files[fs::relative(entry.path(), root).string()] = ReadFile(entry.path().string());
  return files;
}

TEST(DatasetBuilder, TinyConfigWritesTheLayout) {
  testing::TempDir dir;
  const ConfigReader config = ConfigReader::FromFile(kTiny, {"dataset.sequences_per_case=2"});
  const DatasetOptions options = ReadDatasetOptions(config);
  const DatasetSummary summary = BuildDataset(options, dir.Path("ds"), config.EffectiveYaml(), 2);
  EXPECT_EQ(summary.sequences, 2);
  const std::string seq = dir.Path("ds/case_000/seq_001");
  for (const char* file : {"ds/dataset.yaml", "ds/config.yaml", "ds/case_000/airway.ply", "ds/case_000/centerline.yaml"})
    EXPECT_TRUE(fs::exists(dir.Path(file))) << file;
  const Trajectory poses = ReadTumTrajectory(seq + "/poses.txt");
  ASSERT_EQ(int(poses.size()), options.path.frames);
  int rgb = 0, depth = 0;
  for (const auto& entry : fs::directory_iterator(seq + "/rgb")) rgb += entry.path().extension() == ".png";
  for (const auto& entry : fs::directory_iterator(seq + "/depth")) depth += entry.path().extension() == ".png";
  EXPECT_EQ(rgb, options.path.frames);
  EXPECT_EQ(depth, options.path.frames);
  const Camera camera = LoadCamera(seq + "/camera.yaml");
  const cv::Mat1f first = ReadDepthPng(seq + "/depth/000000.png");
  EXPECT_EQ(first.cols, camera.width);
  EXPECT_EQ(first.rows, camera.height);
  EXPECT_EQ(camera.width, 64);
  EXPECT_GT(cv::countNonZero(first), int(first.total() / 2));  // inside the lumen
  EXPECT_EQ(ReadColorImage(seq + "/rgb/000000.png").size(), first.size());
  // dataset.yaml records what reproduces it.
  const ConfigReader meta = ConfigReader::FromFile(dir.Path("ds/dataset.yaml"));
  EXPECT_EQ(meta.Get<double>("depth_scale"), 100);
  EXPECT_EQ(meta.Get<std::string>("style"), "patient");
  EXPECT_EQ(meta.Get<int>("seed"), 7);
}

TEST(DatasetBuilder, WithAMismatchTheFramesAreTheBodysAndTheTruthStaysTheModels) {
  testing::TempDir dir;
  const ConfigReader rigid = ConfigReader::FromFile(kTiny, {"path.frames=6"});
  const ConfigReader body =
      ConfigReader::FromFile(kTiny, {"path.frames=6", "mismatch.static_rms_mm=2", "mismatch.breathing_mm=6"});
  BuildDataset(ReadDatasetOptions(rigid), dir.Path("rigid"), rigid.EffectiveYaml(), 2);
  BuildDataset(ReadDatasetOptions(body), dir.Path("body"), body.EffectiveYaml(), 2);
  const std::string a = dir.Path("rigid/case_000/seq_000"), b = dir.Path("body/case_000/seq_000");
  // The same airway model and the same truth (where on the model the scope is).
  EXPECT_EQ(ReadFile(dir.Path("rigid/case_000/airway.ply")), ReadFile(dir.Path("body/case_000/airway.ply")));
  EXPECT_EQ(ReadFile(a + "/poses.txt"), ReadFile(b + "/poses.txt"));
  EXPECT_FALSE(fs::exists(a + "/poses_body.txt"));
  const Trajectory model = ReadTumTrajectory(b + "/poses.txt"), in_body = ReadTumTrajectory(b + "/poses_body.txt");
  ASSERT_EQ(in_body.size(), model.size());
  for (size_t i = 0; i < model.size(); ++i) {
    EXPECT_EQ(in_body[i].timestamp_s, model[i].timestamp_s);
    const double moved = (in_body[i].world_from_cam.translation() - model[i].world_from_cam.translation()).norm();
    EXPECT_GT(moved, 0.01) << "frame " << i;
    EXPECT_LT(moved, 15) << "frame " << i;
  }
  // The frames are rendered from the body: other depth, still inside the lumen.
  const cv::Mat1f rigid_depth = ReadDepthPng(a + "/depth/000003.png"), body_depth = ReadDepthPng(b + "/depth/000003.png");
  EXPECT_GT(cv::countNonZero(body_depth), int(body_depth.total() / 2));
  EXPECT_GT(cv::norm(rigid_depth, body_depth, cv::NORM_L1) / double(rigid_depth.total()), 0.05);
  const ConfigReader meta = ConfigReader::FromFile(dir.Path("body/dataset.yaml"));
  EXPECT_EQ(meta.Get<double>("mismatch.breathing_mm"), 6);
  EXPECT_FALSE(ConfigReader::FromFile(dir.Path("rigid/dataset.yaml")).Has("mismatch"));
  EXPECT_ERROR_MENTIONS(ReadDatasetOptions(ConfigReader::FromFile(kTiny, {"mismatch.breathing_mm=-2"})), "mismatch",
                        "breathing_mm");
  EXPECT_ERROR_MENTIONS(
      ReadDatasetOptions(ConfigReader::FromFile(kTiny, {"mismatch.breathing_mm=2", "dataset.backend=osmesa"})),
      "dataset.backend", "breathing", "raycast");
}

// A scope mask blacks out the frames beyond the rim and nothing else: inside it the frames are the unmasked
// dataset's, the depth is the whole frame's, and the mask goes with the sequence, named in its camera.yaml.
TEST(DatasetBuilder, AScopeMaskBlacksOutTheFramesBeyondTheRimAndGoesWithTheSequence) {
  testing::TempDir dir;
  const ConfigReader plain = ConfigReader::FromFile(kTiny, {"path.frames=3"});
  const ConfigReader masked =
      ConfigReader::FromFile(kTiny, {"path.frames=3", "scope_mask.shape=round", "scope_mask.radius=0.8"});
  BuildDataset(ReadDatasetOptions(plain), dir.Path("plain"), plain.EffectiveYaml(), 2);
  BuildDataset(ReadDatasetOptions(masked), dir.Path("masked"), masked.EffectiveYaml(), 2);
  const std::string a = dir.Path("plain/case_000/seq_000"), b = dir.Path("masked/case_000/seq_000");
  const Camera camera = LoadCamera(b + "/camera.yaml");
  EXPECT_EQ(fs::path(camera.mask_path), fs::path(b + "/mask.png"));
  EXPECT_TRUE(LoadCamera(a + "/camera.yaml").mask_path.empty());
  const cv::Mat1b mask = ReadMask(camera.mask_path);
  ScopeMaskOptions round;
  round.shape = "round";
  round.radius = 0.8;
  EXPECT_EQ(cv::norm(mask, DrawScopeMask(camera, round), cv::NORM_INF), 0);
  EXPECT_EQ(ReadFile(a + "/depth/000002.png"), ReadFile(b + "/depth/000002.png"));
  const cv::Mat3b whole = ReadColorImage(a + "/rgb/000002.png"), within = ReadColorImage(b + "/rgb/000002.png");
  int inside = 0, lit_beyond = 0, differ_inside = 0;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      if (!mask(v, u)) {
        lit_beyond += within(v, u) != cv::Vec3b(0, 0, 0);
        continue;
      }
      ++inside;
      differ_inside += within(v, u) != whole(v, u);
    }
  EXPECT_GT(inside, int(0.4 * mask.total()));
  EXPECT_LT(inside, int(0.6 * mask.total()));  // pi 0.8^2 / 4 = 0.50 of the frame
  EXPECT_EQ(lit_beyond, 0);
  EXPECT_EQ(differ_inside, 0);
  // The net's frames are made with it: the pipeline reads the mask from camera.yaml.
  EXPECT_FALSE(FramePreparer(camera, 32).SquareMask().empty());
  const ConfigReader meta = ConfigReader::FromFile(dir.Path("masked/dataset.yaml"));
  EXPECT_EQ(meta.Get<std::string>("scope_mask.shape"), "round");
  EXPECT_FALSE(ConfigReader::FromFile(dir.Path("plain/dataset.yaml")).Has("scope_mask"));
  EXPECT_ERROR_MENTIONS(ReadDatasetOptions(ConfigReader::FromFile(kTiny, {"scope_mask.shape=oval"})),
                        "scope_mask.shape");
}

// A dataset camera whose camera.yaml names its own mask (a user's scope): the mask is taken to the dataset's frames
// as the camera is (the centred square, resized), and a drawn mask beside it is refused.
TEST(DatasetBuilder, TheCamerasOwnMaskIsTakenToTheDatasetsSize) {
  testing::TempDir dir;
  Camera camera = LoadCamera(std::string(DDVNB_SOURCE_DIR) + "/configs/camera.yaml");
  camera.width = 480;  // 400 x 400 within a wider frame: the centred square is its middle
  camera.cx += 40;
  cv::Mat1b own(camera.height, camera.width, uchar(255));
  own.colRange(0, 240).setTo(0);  // the left half of the frame, and of its centred square
  WriteImage(dir.Path("own_mask.png"), own);
  camera.mask_path = dir.Path("own_mask.png");
  SaveCamera(camera, dir.Path("scope.yaml"));
  const std::string camera_key = "dataset.camera=" + dir.Path("scope.yaml");
  const ConfigReader config = ConfigReader::FromFile(kTiny, {"path.frames=2", camera_key});
  BuildDataset(ReadDatasetOptions(config), dir.Path("ds"), config.EffectiveYaml(), 2);
  const cv::Mat1b mask = ReadMask(dir.Path("ds/case_000/seq_000/mask.png"));
  ASSERT_EQ(mask.size(), cv::Size(64, 64));
  EXPECT_EQ(cv::countNonZero(mask.colRange(0, 32)), 0);
  EXPECT_EQ(cv::countNonZero(mask.colRange(32, 64)), 32 * 64);
  const cv::Mat3b frame = ReadColorImage(dir.Path("ds/case_000/seq_000/rgb/000001.png"));
  EXPECT_EQ(cv::countNonZero(frame.reshape(1).colRange(0, 32 * 3)), 0);
  EXPECT_ERROR_MENTIONS(
      ReadDatasetOptions(ConfigReader::FromFile(kTiny, {camera_key, "scope_mask.shape=round"})), "scope_mask.shape",
      "its own mask");
}

TEST(DatasetBuilder, EveryShippedSimConfigReads) {
  int read = 0;
  for (const auto& entry : fs::directory_iterator(std::string(DDVNB_SOURCE_DIR) + "/configs/sim")) {
    if (entry.path().extension() != ".yaml") continue;
    const DatasetOptions options = ReadDatasetOptions(ConfigReader::FromFile(entry.path().string()));
    // The mismatch protocol is the only one whose frames are not the model's; the patient styles' frames have
    // real frames' artefacts.
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(options.mismatch.Active(), name == "mismatch.yaml") << entry.path();
    EXPECT_EQ(options.artefacts.Active(), name == "mismatch.yaml" || name.rfind("patient", 0) == 0) << entry.path();
    ++read;
  }
  EXPECT_GE(read, 5);
}

TEST(DatasetBuilder, ASecondDatasetInTheSameFolderLeavesNothingOfTheFirst) {
  testing::TempDir dir;
  const ConfigReader two = ConfigReader::FromFile(kTiny, {"dataset.sequences_per_case=2", "path.frames=3"});
  BuildDataset(ReadDatasetOptions(two), dir.Path("ds"), two.EffectiveYaml(), 2);
  ASSERT_TRUE(fs::exists(dir.Path("ds/case_000/seq_001/poses.txt")));
  // One sequence now: a trainer reading every sequence of the folder must not find the first dataset's second one.
  const ConfigReader one = ConfigReader::FromFile(kTiny, {"path.frames=3"});
  BuildDataset(ReadDatasetOptions(one), dir.Path("ds"), one.EffectiveYaml(), 2);
  EXPECT_FALSE(fs::exists(dir.Path("ds/case_000/seq_001")));
  EXPECT_EQ(ReadFile(dir.Path("ds/config.yaml")), one.EffectiveYaml());
  // A folder of something else is refused, and kept.
  WriteFileAtomically(dir.Path("notes/todo.txt"), "keep");
  EXPECT_ERROR_MENTIONS(BuildDataset(ReadDatasetOptions(one), dir.Path("notes"), one.EffectiveYaml(), 2), "notes",
                        kOutputMarker);
  EXPECT_EQ(ReadFile(dir.Path("notes/todo.txt")), "keep");
  // Nor is a folder that holds a dataset.yaml of its own (the mark before): it may be a user's.
  WriteFileAtomically(dir.Path("mine/dataset.yaml"), "generator_version: mine\n");
  WriteFileAtomically(dir.Path("mine/paper.tex"), "keep");
  EXPECT_ERROR_MENTIONS(BuildDataset(ReadDatasetOptions(one), dir.Path("mine"), one.EffectiveYaml(), 2), "mine",
                        kOutputMarker);
  EXPECT_EQ(ReadFile(dir.Path("mine/paper.tex")), "keep");
}

TEST(DatasetBuilder, SameConfigGivesTheSameBytes) {
  testing::TempDir dir;
  const ConfigReader config = ConfigReader::FromFile(kTiny);
  const DatasetOptions options = ReadDatasetOptions(config);
  BuildDataset(options, dir.Path("a"), config.EffectiveYaml(), 2);
  BuildDataset(options, dir.Path("b"), config.EffectiveYaml(), 1);  // thread count must not matter
  const auto a = ReadTree(dir.Path("a")), b = ReadTree(dir.Path("b"));
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) EXPECT_TRUE(b.count(name) && b.at(name) == bytes) << name;
}

// Held-out sequences: a dataset from first_sequence on holds the later sequences of a longer dataset, byte for byte.
// N jobs of a cluster array write shards; merged, they are the dataset written whole, byte for byte.
TEST(DatasetBuilder, ThreeShardsMergedAreTheWholeDataset) {
  testing::TempDir dir;
  const ConfigReader config =
      ConfigReader::FromFile(kTiny, {"dataset.cases=4", "path.frames=3", "airway.max_generation=2"});
  BuildDataset(ReadDatasetOptions(config), dir.Path("whole"), config.EffectiveYaml(), 2);
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    DatasetOptions options = ReadDatasetOptions(config);
    std::tie(options.shard_index, options.shard_count) = ParseShard(Cat(i, "/3"), "--shard");
    shards.push_back(dir.Path(Cat("shard", i)));
    const DatasetSummary written = BuildDataset(options, shards.back(), config.EffectiveYaml(), 2);
    EXPECT_EQ(written.cases, i == 0 ? 2 : 1);  // cases 0 and 3; 1; 2
  }
  EXPECT_TRUE(fs::exists(dir.Path("shard0/case_003"))) << "case 3 is shard 0's";
  EXPECT_FALSE(fs::exists(dir.Path("shard0/case_001")));
  const DatasetSummary merged = MergeDatasetShards({shards[2], shards[0], shards[1]}, dir.Path("merged"));
  EXPECT_EQ(merged.cases, 4);
  EXPECT_EQ(merged.frames, 4 * 3);
  const auto whole = ReadTree(dir.Path("whole")), together = ReadTree(dir.Path("merged"));
  EXPECT_EQ(whole.size(), together.size());
  for (const auto& [file, bytes] : whole) {
    ASSERT_TRUE(together.count(file)) << file;
    EXPECT_TRUE(together.at(file) == bytes) << file << " differs";
  }
}

TEST(DatasetBuilder, ShardsThatDoNotMakeOneDatasetAreRefused) {
  testing::TempDir dir;
  const ConfigReader config = ConfigReader::FromFile(kTiny, {"dataset.cases=2", "path.frames=2", "airway.max_generation=2"});
  const auto shard = [&](const ConfigReader& from, int index, int count, const std::string& name) {
    DatasetOptions options = ReadDatasetOptions(from);
    options.shard_index = index;
    options.shard_count = count;
    BuildDataset(options, dir.Path(name), from.EffectiveYaml(), 2);
    return dir.Path(name);
  };
  const std::string first = shard(config, 0, 2, "a"), second = shard(config, 1, 2, "b");
  EXPECT_ERROR_MENTIONS(MergeDatasetShards({first}, dir.Path("out")), "shard 1/2 is missing");
  EXPECT_ERROR_MENTIONS(MergeDatasetShards({first, first}, dir.Path("out")), "shard 0 of 2 again");
  const ConfigReader other = ConfigReader::FromFile(kTiny, {"dataset.cases=2", "path.frames=2", "dataset.seed=8",
                                                            "airway.max_generation=2"});
  EXPECT_ERROR_MENTIONS(MergeDatasetShards({first, shard(other, 1, 2, "c")}, dir.Path("out")), "config.yaml",
                        "another config");
  BuildDataset(ReadDatasetOptions(config), dir.Path("whole"), config.EffectiveYaml(), 2);
  EXPECT_ERROR_MENTIONS(MergeDatasetShards({first, dir.Path("whole")}, dir.Path("out")), "whole", "not a shard");
  EXPECT_FALSE(fs::exists(dir.Path("out")));
  EXPECT_NO_THROW(MergeDatasetShards({second, first}, dir.Path("out")));
  for (const char* bad : {"3/3", "1", "-1/2", "a/b", "1/2/3", "0/0"})
    EXPECT_ERROR_MENTIONS(ParseShard(bad, "--shard"), "--shard", "I/N", bad);
}

TEST(DatasetBuilder, FirstSequenceWritesTheLongerDatasetsLaterSequences) {
  testing::TempDir dir;
  const ConfigReader both = ConfigReader::FromFile(kTiny, {"dataset.sequences_per_case=2"});
  BuildDataset(ReadDatasetOptions(both), dir.Path("both"), both.EffectiveYaml(), 2);
  const ConfigReader later = ConfigReader::FromFile(kTiny, {"dataset.first_sequence=1"});
  const DatasetSummary summary = BuildDataset(ReadDatasetOptions(later), dir.Path("later"), later.EffectiveYaml(), 2);
  EXPECT_EQ(summary.sequences, 1);
  EXPECT_FALSE(fs::exists(dir.Path("later/case_000/seq_000")));
  const auto expected = ReadTree(dir.Path("both/case_000/seq_001"));
  const auto written = ReadTree(dir.Path("later/case_000/seq_001"));
  ASSERT_EQ(written.size(), expected.size());
  for (const auto& [name, bytes] : expected) EXPECT_TRUE(written.count(name) && written.at(name) == bytes) << name;
  EXPECT_NE(ReadFile(dir.Path("both/case_000/seq_000/poses.txt")), ReadFile(dir.Path("later/case_000/seq_001/poses.txt")));
}

TEST(DatasetBuilder, ConfigErrorsNameTheKey) {
  EXPECT_ERROR_MENTIONS(ReadDatasetOptions(ConfigReader::FromFile(kTiny, {"dataset.first_sequence=-1"})),
                        "dataset.first_sequence");
  EXPECT_ERROR_MENTIONS(ReadDatasetOptions(ConfigReader::FromFile(kTiny, {"dataset.style=cartoon"})), "style");
  EXPECT_ERROR_MENTIONS(ReadDatasetOptions(ConfigReader::FromFile(kTiny, {"path.frmes=3"})), "unknown key 'path.frmes'");
  EXPECT_ERROR_MENTIONS(ReadDatasetOptions(ConfigReader::FromFile(kTiny, {"dataset.camera=nope.yaml"})), "nope.yaml");
}

}  // namespace
}  // namespace ddvnb
