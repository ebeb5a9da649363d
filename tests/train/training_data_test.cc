#include "train/training_data.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/config.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {
namespace fs = std::filesystem;

TEST(TrainingData, GeneratorVersionIsFoundFromADatasetItsCasesAndItsSequences) {
  testing::TempDir dir;
  WriteFileAtomically(dir.Path("ds/dataset.yaml"), "generator_version: sim A\ncases: 1\n");
  fs::create_directories(dir.Path("ds/case_000/seq_000"));
  EXPECT_EQ(DatasetGeneratorVersion(dir.Path("ds")), "sim A");
  EXPECT_EQ(DatasetGeneratorVersion(dir.Path("ds/")), "sim A");
  EXPECT_EQ(DatasetGeneratorVersion(dir.Path("ds/case_000")), "sim A");
  EXPECT_EQ(DatasetGeneratorVersion(dir.Path("ds/case_000/seq_000")), "sim A");
  WriteFileAtomically(dir.Path("old/dataset.yaml"), "cases: 1\n");
  EXPECT_EQ(DatasetGeneratorVersion(dir.Path("old")), "unrecorded");
  fs::create_directories(dir.Path("videos/patient_1"));
  EXPECT_EQ(DatasetGeneratorVersion(dir.Path("videos/patient_1")), "none");
}

TEST(TrainingData, ARunFolderHoldsOneTraining) {
  testing::TempDir dir;
  const std::string checkpoint = dir.Path("run/checkpoint.pt");
  CheckRunFolder(checkpoint, /*resume=*/false);  // nothing there: a fresh run
  EXPECT_ERROR_MENTIONS(CheckRunFolder(checkpoint, true), "run/checkpoint.pt", "nothing to resume");
  WriteFileAtomically(checkpoint, "a run");
  CheckRunFolder(checkpoint, true);
  EXPECT_ERROR_MENTIONS(CheckRunFolder(checkpoint, false), dir.Path("run"), "holds a training", "--resume",
                        "move it away");
}

TEST(TrainingData, AResumeKeepsItsConfigButForEpochsAndDevice) {
  testing::TempDir dir;
  const std::string saved = dir.Path("run/depth.yaml");
  WriteFileAtomically(saved, "device: auto\nimage_size: 64\ntrain: {epochs: 4, lr: 2.0e-4, betas: [0.5, 0.999]}\n");
  const auto resume_with = [&](std::vector<std::string> overrides) {
    CheckResumedConfig(saved, ConfigReader::FromFile(saved, overrides));
  };
  resume_with({});
  resume_with({"train.epochs=16", "device=cuda"});  // extended, moved
  resume_with({"train.lr=0.0002"});                  // the same number written otherwise
  EXPECT_ERROR_MENTIONS(resume_with({"train.lr=1e-3"}), "run/depth.yaml", "train.lr", "'2.0e-4'", "'1e-3'",
                        "only train.epochs");
  EXPECT_ERROR_MENTIONS(resume_with({"train.betas=[0.5, 0.9]"}), "train.betas", "[0.5, 0.9]");
  EXPECT_ERROR_MENTIONS(resume_with({"train.seed=2"}), "train.seed", "absent", "'2'");
  EXPECT_ERROR_MENTIONS(resume_with({"image_size=128"}), "image_size");
  EXPECT_ERROR_MENTIONS(CheckResumedConfig(dir.Path("none.yaml"), ConfigReader::FromFile(saved)), "none.yaml");
}

TEST(TrainingData, AResumeOnOtherDataIsRefusedNamingTheField) {
  testing::TempDir dir;
  WriteFileAtomically(dir.Path("sim/dataset.yaml"), "generator_version: sim A\n");
  fs::create_directories(dir.Path("videos"));
  const std::vector<TrainingDataSource> data = {{"real", dir.Path("videos"), 40}, {"virtual", dir.Path("sim"), 60}};
  RecordTrainingData(dir.Path("run"), data, false);
  const ConfigReader record = ConfigReader::FromFile(dir.Path("run/training_data.yaml"));
  EXPECT_EQ(record.Get<std::string>("real.generator_version"), "none");
  EXPECT_EQ(record.Get<std::string>("virtual.generator_version"), "sim A");
  EXPECT_EQ(record.Get<int64_t>("virtual.frames"), 60);
  EXPECT_EQ(record.Get<std::string>("virtual.root"), dir.Path("sim"));

  EXPECT_NO_THROW(RecordTrainingData(dir.Path("run"), data, true));
  std::vector<TrainingDataSource> fewer_frames = data;
  fewer_frames[1].frames = 59;
  EXPECT_ERROR_MENTIONS(RecordTrainingData(dir.Path("run"), fewer_frames, true), "training_data.yaml",
                        "virtual.frames is 60", "gives 59", "new --out");
  std::vector<TrainingDataSource> with_validation = data;
  with_validation.push_back({"validation", dir.Path("sim"), 10});
  EXPECT_ERROR_MENTIONS(RecordTrainingData(dir.Path("run"), with_validation, true), "training_data.yaml",
                        "no validation data recorded");
  EXPECT_ERROR_MENTIONS(RecordTrainingData(dir.Path("run"), {data[1]}, true), "training_data.yaml",
                        "real is recorded");
  WriteFileAtomically(dir.Path("sim/dataset.yaml"), "generator_version: sim B\n");
  EXPECT_ERROR_MENTIONS(RecordTrainingData(dir.Path("run"), data, true), "training_data.yaml",
                        "virtual.generator_version is 'sim A'", "'sim B'");

  // A run from before records: the resume records what it trains on from then on.
  fs::remove(dir.Path("run/training_data.yaml"));
  RecordTrainingData(dir.Path("run"), data, true);
  EXPECT_EQ(ConfigReader::FromFile(dir.Path("run/training_data.yaml")).Get<std::string>("virtual.generator_version"),
            "sim B");
}

// Another dataset of the same size and version was accepted on --resume, and training_data.yaml kept naming the
// old one.
TEST(TrainingData, AResumeOnAnotherDatasetOfTheSameSizeIsRefusedByItsFingerprint) {
  testing::TempDir dir;
  WriteFileAtomically(dir.Path("a/dataset.yaml"), "generator_version: sim A\n");
  WriteFileAtomically(dir.Path("a/case_000/seq_000/depth/000000.png"), "frame of a");
  const std::vector<TrainingDataSource> data = {{"virtual", dir.Path("a"), 1}};
  RecordTrainingData(dir.Path("run"), data, false);
  EXPECT_EQ(ConfigReader::FromFile(dir.Path("run/training_data.yaml")).Get<std::string>("virtual.fingerprint"),
            DataFingerprint(dir.Path("a")));

  fs::copy(dir.Path("a"), dir.Path("b"), fs::copy_options::recursive);
  WriteFileAtomically(dir.Path("b/case_000/seq_000/depth/000000.png"), "frame of b");  // same size, other bytes
  EXPECT_NE(DataFingerprint(dir.Path("b")), DataFingerprint(dir.Path("a")));
  EXPECT_ERROR_MENTIONS(RecordTrainingData(dir.Path("run"), {{"virtual", dir.Path("b"), 1}}, true),
                        "training_data.yaml", "virtual.fingerprint", dir.Path("b"), "new --out");
  // The same data moved is the same data.
  fs::rename(dir.Path("a"), dir.Path("moved"));
  EXPECT_NO_THROW(RecordTrainingData(dir.Path("run"), {{"virtual", dir.Path("moved"), 1}}, true));
  // A file renamed inside it is not.
  fs::rename(dir.Path("moved/case_000/seq_000/depth/000000.png"), dir.Path("moved/case_000/seq_000/depth/000001.png"));
  EXPECT_ERROR_MENTIONS(RecordTrainingData(dir.Path("run"), {{"virtual", dir.Path("moved"), 1}}, true),
                        "virtual.fingerprint");
}

}  // namespace
}  // namespace ddvnb
