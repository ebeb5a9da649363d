#include "core/frame_preparation.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/image_io.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

Camera TestCamera() { return testing::PinholeCamera(80, 60, 50, 50, 39.5, 29.5); }

cv::Mat3b Gradient(int width, int height) {
  cv::Mat3b image(height, width);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image(y, x) = cv::Vec3b(uchar(3 * x), uchar(4 * y), uchar(100));
  return image;
}

TEST(FramePreparer, MaskThenCentreSquareAsAHandMadeReference) {
  testing::TempDir dir;
  Camera camera = TestCamera();
  cv::Mat1b mask(60, 80, uchar(0));
  cv::circle(mask, {40, 30}, 25, 255, cv::FILLED);
  camera.mask_path = dir.Path("mask.png");
  WriteImage(camera.mask_path, mask);
  const FramePreparer preparer(camera, 32);
  const cv::Mat3b frame = Gradient(80, 60);
  cv::Mat3b masked(60, 80, cv::Vec3b(0, 0, 0));
  frame.copyTo(masked, mask);
  const cv::Mat reference = CenterSquareResize(masked, 32, cv::INTER_AREA);
  const cv::Mat3b prepared = preparer.Prepare(frame, "frame.png");
  ASSERT_EQ(prepared.size(), cv::Size(32, 32));
  EXPECT_EQ(cv::norm(prepared, reference, cv::NORM_INF), 0);
  EXPECT_EQ(prepared(0, 0), cv::Vec3b(0, 0, 0));  // outside the circle
  EXPECT_EQ(preparer.SquareMask().size(), cv::Size(32, 32));
  EXPECT_EQ(preparer.SquareMask()(16, 16), 255);
  EXPECT_EQ(preparer.SquareCamera().width, 32);
}

TEST(FramePreparer, DistortionMovesTheBorderNotThePrincipalPoint) {
  Camera camera = TestCamera();
  const cv::Mat3b frame = Gradient(80, 60);
  const cv::Mat3b plain = FramePreparer(camera, 60).Prepare(frame, "f");
  camera.distortion = {-0.3, 0, 0, 0, 0};
  const cv::Mat3b undistorted = FramePreparer(camera, 60).Prepare(frame, "f");
  // The centre square's middle is the principal point: a pure radial model leaves it (almost) in place.
  EXPECT_LE(cv::norm(undistorted(cv::Rect(29, 29, 2, 2)), plain(cv::Rect(29, 29, 2, 2)), cv::NORM_INF), 4);
  EXPECT_GT(cv::norm(undistorted.row(2), plain.row(2), cv::NORM_INF), 20);
}

// The maps computed once undistort as OpenCV's own functions do (cv::undistort for radial-tangential,
// cv::fisheye::undistortImage for the fisheye), away from the border where the two fill differently: to the lens's
// own K, and to other focal lengths (a wide lens to the nets' pinhole: OpenCV's new camera matrix).
TEST(FramePreparer, UndistortsAsOpenCvDoes) {
  const cv::Mat3b frame = Gradient(80, 60);
  for (const LensModel lens : {LensModel::kRadialTangential, LensModel::kFisheye})
    for (const double zoom : {1.0, 0.8}) {
      Camera camera = TestCamera();
      camera.lens = lens;
      camera.distortion = lens == LensModel::kFisheye ? std::array<double, 5>{-0.05, 0.01, 0, 0, 0}
                                                      : std::array<double, 5>{-0.3, 0.05, 0.002, -0.001, 0};
      if (zoom != 1.0) {
        camera.undistorted_fx = zoom * camera.fx;
        camera.undistorted_fy = 0.95 * zoom * camera.fy;
      }
      const Camera undistorted = camera.Undistorted();
      const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
      const cv::Matx33d k_new(undistorted.fx, 0, camera.cx, 0, undistorted.fy, camera.cy, 0, 0, 1);
      cv::Mat reference;
      if (lens == LensModel::kFisheye)
        cv::fisheye::undistortImage(frame, reference, k, cv::Vec4d(camera.distortion[0], camera.distortion[1], 0, 0),
                                    k_new);
      else
        cv::undistort(frame, reference, k, std::vector<double>(camera.distortion.begin(), camera.distortion.end()),
                      k_new);
      const FramePreparer preparer(camera, 60);
      const cv::Mat3b prepared = preparer.Prepare(frame, "f");
      const cv::Mat3b expected = CenterSquareResize(reference, 60, cv::INTER_AREA);
      const cv::Rect inner(6, 6, 48, 48);
      EXPECT_LE(cv::norm(prepared(inner), expected(inner), cv::NORM_INF), 2)
          << (lens == LensModel::kFisheye ? "fisheye" : "radtan") << " zoom " << zoom;
      EXPECT_FALSE(preparer.SquareCamera().HasDistortion());
      EXPECT_DOUBLE_EQ(preparer.SquareCamera().fx, zoom * camera.CenterSquare(60).fx);
    }
}

TEST(FramePreparer, WrongSizesAreNamed) {
  testing::TempDir dir;
  Camera camera = TestCamera();
  EXPECT_ERROR_MENTIONS(FramePreparer(camera, 32).Prepare(Gradient(64, 48), "000007.png"), "000007.png", "64x48",
                        "80x60");
  camera.mask_path = dir.Path("small_mask.png");
  WriteImage(camera.mask_path, cv::Mat1b(30, 40, uchar(255)));
  EXPECT_ERROR_MENTIONS(FramePreparer(camera, 32), "small_mask.png", "40x30", "80x60");
}

}  // namespace
}  // namespace ddvnb
