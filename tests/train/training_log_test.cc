#include "train/training_log.h"

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(TrainingLog, EveryLineOfTheHeadersShapeReachesTheReaderAndABadOneIsNamed) {
  testing::TempDir dir;
  const std::string path = dir.Path("train_log.csv");
  std::vector<std::vector<std::string>> lines;
  const auto keep = [&](const std::vector<std::string>& fields) { lines.push_back(fields); };
  WriteFileAtomically(path, "epoch,loss,val,seconds\n1,0.5,,2\n2,0.25,3.5,2\n");
  ReadTrainingLog(path, "epoch,loss,val,seconds", "test log", keep);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], (std::vector<std::string>{"1", "0.5", "", "2"}));  // an empty field stays
  EXPECT_EQ(lines[1][2], "3.5");
  EXPECT_ERROR_MENTIONS(ReadTrainingLog(path, "epoch,loss", "test log", keep), "train_log.csv", "not a test log");
  WriteFileAtomically(path, "epoch,loss,val,seconds\n1,0.5,,2\n2,0.25\n");
  EXPECT_ERROR_MENTIONS(ReadTrainingLog(path, "epoch,loss,val,seconds", "test log", keep), "train_log.csv:3",
                        "2 fields, not 4");
  WriteFileAtomically(path, "epoch,loss,val,seconds\nx,0.5,,2\n");
  EXPECT_ERROR_MENTIONS(ReadTrainingLog(path, "epoch,loss,val,seconds", "test log",
                                        [](const std::vector<std::string>& f) { std::stoi(f[0]); }),
                        "train_log.csv:2", "not a log line", "x,0.5,,2");
}

}  // namespace
}  // namespace ddvnb
