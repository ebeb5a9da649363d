#include "sim/scope_mask.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

// 64 x 48 with the principal point off the frame's centre, on a pixel centre.
Camera OffCentreCamera() { return testing::PinholeCamera(64, 48, 40, 40, 30, 20); }

// The mask's area (pixels) and centroid.
struct Moments {
  double area = 0, u = 0, v = 0;
};
Moments MomentsOf(const cv::Mat1b& mask) {
  Moments m;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u)
      if (mask(v, u)) {
        m.area += 1;
        m.u += u;
        m.v += v;
      }
  m.u /= m.area;
  m.v /= m.area;
  return m;
}

TEST(ScopeMaskTest, RoundIsTheDiskAboutThePrincipalPoint) {
  ScopeMaskOptions options;
  options.shape = "round";
  options.radius = 0.5;  // 12 px: half of half the shorter side (48)
  const cv::Mat1b mask = DrawScopeMask(OffCentreCamera(), options);
  ASSERT_EQ(mask.size(), cv::Size(64, 48));
  const Moments m = MomentsOf(mask);
  EXPECT_NEAR(m.area, M_PI * 12 * 12, 0.03 * M_PI * 12 * 12);
  EXPECT_NEAR(m.u, 30, 1e-9);  // symmetric about the principal point
  EXPECT_NEAR(m.v, 20, 1e-9);
  EXPECT_EQ(mask(20, 42), 255);  // 12 px to the right: on the rim
  EXPECT_EQ(mask(20, 43), 0);
  EXPECT_EQ(mask(8, 30), 255);
  EXPECT_EQ(mask(7, 30), 0);
  EXPECT_EQ(mask(28, 38), 255);  // 11.3 px on the diagonal
  EXPECT_EQ(mask(25, 41), 0);    // 12.1 px
}

TEST(ScopeMaskTest, OctagonIsRegularWithItsFlatsAtTheRim) {
  ScopeMaskOptions options;
  options.shape = "octagon";
  options.radius = 0.5;
  const cv::Mat1b mask = DrawScopeMask(OffCentreCamera(), options);
  // A regular octagon of apothem a has the area 8 a^2 tan(22.5 deg).
  const double area = 8 * 12 * 12 * std::tan(M_PI / 8);
  const Moments m = MomentsOf(mask);
  EXPECT_NEAR(m.area, area, 0.03 * area);
  EXPECT_NEAR(m.u, 30, 1e-9);
  EXPECT_NEAR(m.v, 20, 1e-9);
  EXPECT_EQ(mask(20, 42), 255);  // the right flat
  EXPECT_EQ(mask(20, 43), 0);
  EXPECT_EQ(mask(25, 41), 255);  // beyond the circle, inside the octagon: 11 + 5 <= 12 sqrt(2)
  EXPECT_EQ(mask(28, 38), 255);  // 8 + 8 = 16 <= 16.97
  EXPECT_EQ(mask(29, 39), 0);    // 9 + 9 = 18: beyond the diagonal flat
  EXPECT_EQ(mask(32, 42), 0);    // the square's corner
}

TEST(ScopeMaskTest, RadiusOneTouchesTheFramesEdges) {
  const Camera camera = testing::PinholeCamera(64, 64, 40, 40, 31.5, 31.5);
  ScopeMaskOptions options;
  options.shape = "round";
  const cv::Mat1b mask = DrawScopeMask(camera, options);
  EXPECT_EQ(mask(31, 0), 255);
  EXPECT_EQ(mask(0, 32), 255);
  EXPECT_EQ(mask(63, 31), 255);
  EXPECT_EQ(mask(0, 0), 0);
  EXPECT_EQ(mask(63, 63), 0);
  EXPECT_TRUE(DrawScopeMask(camera, ScopeMaskOptions()).empty());  // none: the whole frame
}

TEST(ScopeMaskTest, BadOptionsNameTheField) {
  ScopeMaskOptions options;
  options.shape = "oval";
  EXPECT_ERROR_MENTIONS(options.Check("sim.yaml"), "sim.yaml", "scope_mask.shape", "oval");
  options.shape = "round";
  options.radius = 0;
  EXPECT_ERROR_MENTIONS(options.Check("sim.yaml"), "scope_mask.radius");
  options.radius = std::nan("");
  EXPECT_ERROR_MENTIONS(options.Check("sim.yaml"), "scope_mask.radius");
}

}  // namespace
}  // namespace ddvnb
