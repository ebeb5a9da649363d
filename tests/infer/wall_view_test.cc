#include "infer/wall_view.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "tests/infer/tracking_fixture.h"

namespace ddvnb {
namespace {

// Evenly lit grey, a little brighter in the middle: what the scope sees facing the wall.
cv::Mat3b LitWall(int size) {
  cv::Mat3b frame(size, size);
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) {
      const double r = std::hypot(u - size / 2.0, v - size / 2.0) / size;
      frame(v, u) = cv::Vec3b::all(cv::saturate_cast<uchar>(160 - 80 * r));
    }
  return frame;
}

TEST(WallView, ADarkDiscIsItsShareOfTheFrameAndAnEvenlyLitOneFacesTheWall) {
  const cv::Mat3b wall = LitWall(128);
  EXPECT_LT(DarkShare(wall), 0.01);
  EXPECT_TRUE(FacesWall(wall));
  // A lumen: a black disc of radius 28 px on an even wall, 15 % of the frame. Half the median is half-way up its
  // edge, so the smoothing leaves the edge where it was.
  cv::Mat3b lumen(128, 128, cv::Vec3b::all(150));
  cv::circle(lumen, {64, 64}, 28, cv::Scalar::all(0), cv::FILLED);
  EXPECT_NEAR(DarkShare(lumen), M_PI * 28 * 28 / (128.0 * 128), 0.005);
  EXPECT_FALSE(FacesWall(lumen));
  // The share is of brightness relative to the frame's own: a gain does not change it.
  cv::Mat3b dimmer;
  lumen.convertTo(dimmer, CV_8UC3, 0.5);
  EXPECT_NEAR(DarkShare(dimmer), DarkShare(lumen), 0.01);
}

TEST(WallView, OnlyThePixelsInsideTheMaskCount) {
  cv::Mat3b frame = LitWall(64);
  cv::Mat1b mask(64, 64, uchar(255));
  cv::rectangle(frame, {0, 0}, {63, 15}, cv::Scalar::all(0), cv::FILLED);  // black outside the scope's image
  mask.rowRange(0, 16).setTo(0);
  EXPECT_GT(DarkShare(frame), 0.2);
  EXPECT_LT(DarkShare(frame, mask), 0.01);
  EXPECT_THROW(DarkShare(frame, cv::Mat1b(32, 32, uchar(255))), Error);
  EXPECT_THROW(DarkShare(cv::Mat3b()), Error);
}

TEST(WallView, AShadedFrameDownTheTracheaShowsLumenAndOneFacingItsWallDoesNot) {
  const testing::TrackingCase scene(2);
  Camera camera = scene.camera.Resized(128, 128);
  const Material material = DrawMaterial("patient", 5);
  const std::vector<RingedSegment> rings = RingedSegments(scene.tree);
  const auto shade = [&](const Eigen::Isometry3d& world_from_cam) {
    return ShadeFrame(scene.renderer->RenderSurface(camera, world_from_cam), camera, world_from_cam, material, rings,
                      1);
  };
  const Eigen::Isometry3d along = scene.truth[0].world_from_cam;
  // Turned to the side and moved until the wall ahead is 3 mm away.
  Eigen::Isometry3d sideways = along * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  const float ahead_mm = scene.renderer->RenderDepth(camera, sideways)(64, 64);
  ASSERT_GT(ahead_mm, 3.5f);
  sideways.translation() += sideways.linear().col(2) * (ahead_mm - 3.0);
  const double down = DarkShare(shade(along)), facing = DarkShare(shade(sideways));
  EXPECT_GT(down, 1.5 * kWallDarkShare);
  EXPECT_LT(facing, kWallDarkShare);
}

}  // namespace
}  // namespace ddvnb
