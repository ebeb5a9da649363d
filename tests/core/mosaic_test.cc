#include "core/mosaic.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

// The colour OpenCV's map gives a grey level, looked up on its own: the reference the pictures are checked against.
cv::Vec3b MapColour(int level, int colormap) {
  cv::Mat1b grey(1, 1, static_cast<uchar>(level));
  cv::Mat3b colour;
  cv::applyColorMap(grey, colour, colormap);
  return colour(0, 0);
}

TEST(Mosaic, DepthErrorIsTheAbsoluteDifferenceToTheClampedTruthOnItsScale) {
  cv::Mat1f truth(1, 4), estimate(1, 4);
  truth << 10, 10, 0, 180;      // the third is invalid, the fourth beyond z_max = 150
  estimate << 20, 5, 30, 145;   // errors 10, 5, -, 5 (against 150, not 180)
  const cv::Mat3b heat = ColorizeDepthError(estimate, truth, 150, 20);
  EXPECT_EQ(heat(0, 0), MapColour(128, cv::COLORMAP_INFERNO));  // 10 of 20 mm: 127.5, rounded half to even
  EXPECT_EQ(heat(0, 1), MapColour(64, cv::COLORMAP_INFERNO));
  EXPECT_EQ(heat(0, 2), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(heat(0, 3), MapColour(64, cv::COLORMAP_INFERNO));
  EXPECT_ERROR_MENTIONS(ColorizeDepthError(cv::Mat1f(2, 2, 1.f), truth, 150), "2x2", "4x1");
}

TEST(Mosaic, EvenlySpacedFramesIncludeBothEnds) {
  EXPECT_EQ(EvenlySpacedFrames(300, 6), (std::vector<int>{0, 59, 119, 179, 239, 299}));
  EXPECT_EQ(EvenlySpacedFrames(11, 6), (std::vector<int>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(EvenlySpacedFrames(3, 6), (std::vector<int>{0, 1, 2}));  // never a frame twice
  EXPECT_EQ(EvenlySpacedFrames(1, 6), (std::vector<int>{0}));
  EXPECT_TRUE(EvenlySpacedFrames(0, 6).empty());
}

TEST(Mosaic, TilesGoRowByRowWithAGutter) {
  std::vector<cv::Mat3b> tiles;
  for (int k = 0; k < 5; ++k) tiles.push_back(cv::Mat3b(8, 8, cv::Vec3b(k * 40, 0, 0)));
  const cv::Mat3b mosaic = TileImages(tiles, 2, 4);  // resized to 4x4: 3 rows of 2, 2-pixel gutters
  ASSERT_EQ(mosaic.size(), cv::Size(2 * 4 + 2, 3 * 4 + 2 * 2));
  EXPECT_EQ(mosaic(0, 0)[0], 0);
  EXPECT_EQ(mosaic(0, 6)[0], 40);   // row 0, column 1
  EXPECT_EQ(mosaic(12, 1)[0], 160); // row 2, column 0: the fifth
  EXPECT_EQ(mosaic(12, 7), cv::Vec3b(24, 24, 24));  // no sixth: the background
  EXPECT_EQ(mosaic(4, 0), cv::Vec3b(24, 24, 24));   // the gutter
  EXPECT_ERROR_MENTIONS(TileImages({}, 2), "nothing");
}

}  // namespace
}  // namespace ddvnb
