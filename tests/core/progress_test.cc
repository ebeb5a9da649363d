#include "core/progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ddvnb {
namespace {

using ::testing::HasSubstr;

TEST(Progress, LineShowsCountRateAndEta) {
  // 25 of 100 in 5 s: 5 it/s, 75 left -> 15 s.
  const std::string line = ProgressBar::Format("train", 25, 100, 5.0, "it", "loss 0.5", 80);
  EXPECT_THAT(line, HasSubstr("25/100"));
  EXPECT_THAT(line, HasSubstr(" 25% "));
  EXPECT_THAT(line, HasSubstr("5 it/s"));
  EXPECT_THAT(line, HasSubstr("5.0s<15.0s"));
  EXPECT_THAT(line, HasSubstr("loss 0.5"));
}

TEST(Progress, UnknownTotalHasNoEta) {
  const std::string line = ProgressBar::Format("frames", 7, 0, 2.0, "frame", "", 80);
  EXPECT_THAT(line, HasSubstr("7 [2.0s, 3.5 frame/s]"));
}

TEST(Progress, Durations) {
  EXPECT_EQ(FormatDuration(7.25), "7.2s");
  EXPECT_EQ(FormatDuration(65), "1:05");
  EXPECT_EQ(FormatDuration(3723), "1:02:03");
  EXPECT_EQ(FormatDuration(-1), "?");
}

}  // namespace
}  // namespace ddvnb
