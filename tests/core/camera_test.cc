#include "core/camera.h"

#include <fstream>

#include <Eigen/LU>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "core/error.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

Camera TestCamera() { return testing::PinholeCamera(640, 480, 300, 310, 319.5, 239.5); }

TEST(Camera, BackProjectedPixelsProjectBack) {
  const Camera camera = TestCamera();
  for (double u : {0.0, 17.25, 319.5, 639.0})
    for (double v : {0.0, 100.5, 479.0})
      for (double z : {3.0, 55.5}) {
        const Eigen::Vector3d p = camera.BackProject({u, v}, z);
        EXPECT_DOUBLE_EQ(p.z(), z);  // depth is camera-space z, not ray length
        EXPECT_TRUE(camera.Project(p).isApprox(Eigen::Vector2d(u, v), 1e-12));
      }
}

TEST(Camera, RayIsKInverse) {
  const Camera camera = TestCamera();
  const Eigen::Vector3d pixel(100, 50, 1);
  EXPECT_TRUE(camera.Ray({100, 50}).isApprox(camera.K().inverse() * pixel, 1e-12));
  // The principal point looks straight ahead.
  EXPECT_TRUE(camera.Ray({319.5, 239.5}).isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
}

TEST(Camera, ResizeKeepsTheImageEdgesFixed) {
  // With integer pixel centres the left image edge is u = -0.5 and the right one u = width - 0.5. Halving the
  // resolution must keep the same edge rays.
  const Camera camera = TestCamera();
  const Camera half = camera.Resized(320, 240);
  EXPECT_DOUBLE_EQ(half.fx, 150);
  EXPECT_DOUBLE_EQ(half.cx, 0.5 * (319.5 + 0.5) - 0.5);
  for (double edge_u : {-0.5, 639.5}) {
    const Eigen::Vector3d full_ray = camera.Ray({edge_u, 0});
    const Eigen::Vector3d half_ray = half.Ray({(edge_u + 0.5) * 0.5 - 0.5, 0});
    EXPECT_NEAR(full_ray.x(), half_ray.x(), 1e-12);
  }
}

TEST(Camera, CropThenResizeFollowsTheDesignRule) {
  const Camera camera = TestCamera();
  const Camera square = camera.CenterSquare(128);
  // Crop 480x480 at x0 = 80, then scale by 128 / 480.
  const double s = 128.0 / 480.0;
  EXPECT_EQ(square.width, 128);
  EXPECT_EQ(square.height, 128);
  EXPECT_DOUBLE_EQ(square.fx, s * 300);
  EXPECT_DOUBLE_EQ(square.fy, s * 310);
  EXPECT_DOUBLE_EQ(square.cx, s * (319.5 - 80 + 0.5) - 0.5);
  EXPECT_DOUBLE_EQ(square.cy, s * (239.5 - 0 + 0.5) - 0.5);
  // A world point seen by both cameras lands on corresponding pixels.
  const Eigen::Vector3d point(4, -3, 20);
  const Eigen::Vector2d full = camera.Project(point);
  const Eigen::Vector2d small = square.Project(point);
  EXPECT_NEAR(small.x(), s * (full.x() - 80 + 0.5) - 0.5, 1e-9);
  EXPECT_NEAR(small.y(), s * (full.y() + 0.5) - 0.5, 1e-9);
}

TEST(Camera, LoadsYamlWithOptionalFields) {
  testing::TempDir dir;
  std::ofstream(dir.Path("camera.yaml")) << "width: 64\nheight: 48\nfx: 30\nfy: 31\ncx: 31.5\ncy: 23.5\n"
                                             "far: 150\nk1: -0.2\nmask: mask.png\n";
  const Camera camera = LoadCamera(dir.Path("camera.yaml"));
  EXPECT_EQ(camera.width, 64);
  EXPECT_DOUBLE_EQ(camera.fy, 31);
  EXPECT_DOUBLE_EQ(camera.far_mm, 150);
  EXPECT_DOUBLE_EQ(camera.distortion[0], -0.2);
  EXPECT_TRUE(camera.HasDistortion());
  EXPECT_EQ(camera.mask_path, dir.Path("mask.png"));

  SaveCamera(camera, dir.Path("copy/camera.yaml"));
  const Camera copy = LoadCamera(dir.Path("copy/camera.yaml"));
  EXPECT_EQ(copy.K(), camera.K());
  EXPECT_EQ(copy.distortion, camera.distortion);
  EXPECT_EQ(std::filesystem::weakly_canonical(copy.mask_path), std::filesystem::weakly_canonical(camera.mask_path));
}

TEST(Camera, BadYamlNamesFileAndField) {
  testing::TempDir dir;
  const std::string path = dir.Path("camera.yaml");
  std::ofstream(path) << "width: 64\nheight: 48\nfy: 31\ncx: 31.5\ncy: 23.5\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "fx", "missing");
  std::ofstream(path) << "width: 64\nheight: 48\nfx: -3\nfy: 31\ncx: 31.5\ncy: 23.5\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "fx", "-3");
  std::ofstream(path) << "width: 64\nheight: 48\nfx: 3\nfy: 31\ncx: 31.5\ncy: 23.5\nfar: 900\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "far");
  std::ofstream(path) << "width: 64\nheight: 48\nfx: 3\nfy: 31\ncx: 31.5\ncy: 23.5\nfx_typo: 1\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "unknown key 'fx_typo'");
  // A size no image could have is a message, not a failed allocation later on.
  std::ofstream(path) << "width: 100000000\nheight: 48\nfx: 3\nfy: 31\ncx: 31.5\ncy: 23.5\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "width", "8192", "100000000");
  EXPECT_ERROR_MENTIONS(LoadCamera(dir.Path("missing.yaml")), "missing.yaml");
}

// OpenCV's own projection through each model is the second implementation.
std::vector<cv::Point2d> OpenCvDistorted(const Camera& camera, const std::vector<cv::Point2d>& ideal) {
  std::vector<cv::Point2d> seen;
  if (camera.lens == LensModel::kFisheye) {
    cv::fisheye::distortPoints(ideal, seen, cv::Matx33d::eye(),
                               cv::Vec4d(camera.distortion[0], camera.distortion[1], camera.distortion[2],
                                         camera.distortion[3]));
    return seen;
  }
  std::vector<cv::Point3d> rays;
  for (const cv::Point2d& p : ideal) rays.emplace_back(p.x, p.y, 1.0);
  cv::projectPoints(rays, cv::Vec3d(), cv::Vec3d(), cv::Matx33d::eye(),
                    std::vector<double>(camera.distortion.begin(), camera.distortion.end()), seen);
  return seen;
}

class LensTest : public ::testing::TestWithParam<LensModel> {
 protected:
  Camera Lens() const {
    Camera camera = TestCamera();
    camera.lens = GetParam();
    camera.distortion = GetParam() == LensModel::kFisheye ? std::array<double, 5>{-0.02, 0.004, -0.001, 0.0002, 0}
                                                          : std::array<double, 5>{-0.28, 0.09, 0.001, -0.0015, -0.01};
    return camera;
  }
};

TEST_P(LensTest, DistortsAsOpenCvDoes) {
  const Camera camera = Lens();
  std::vector<cv::Point2d> ideal;
  for (double y = -0.9; y <= 0.9; y += 0.15)
    for (double x = -0.9; x <= 0.9; x += 0.15) ideal.emplace_back(x, y);
  const std::vector<cv::Point2d> reference = OpenCvDistorted(camera, ideal);
  for (size_t i = 0; i < ideal.size(); ++i) {
    const Eigen::Vector2d seen = camera.Distort({ideal[i].x, ideal[i].y});
    EXPECT_NEAR(seen.x(), reference[i].x, 1e-9) << ideal[i];
    EXPECT_NEAR(seen.y(), reference[i].y, 1e-9) << ideal[i];
  }
}

TEST_P(LensTest, PixelToRayToPixelRoundTrips) {
  const Camera camera = Lens();
  for (int v = 0; v < camera.height; v += 37)
    for (int u = 0; u < camera.width; u += 41) {
      const Eigen::Vector2d seen((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
      const Eigen::Vector2d ray = camera.Undistort(seen);
      const Eigen::Vector2d back = camera.Distort(ray);
      EXPECT_NEAR(camera.fx * back.x() + camera.cx, u, 1e-6) << u << "," << v;
      EXPECT_NEAR(camera.fy * back.y() + camera.cy, v, 1e-6) << u << "," << v;
    }
  // Without coefficients the radial-tangential model is the pinhole, the fisheye the equidistant lens (the angle
  // from the axis is the image radius).
  Camera plain = camera;
  plain.distortion = {};
  const Eigen::Vector2d ideal(0.3, -0.7);
  const Eigen::Vector2d expected =
      GetParam() == LensModel::kFisheye ? Eigen::Vector2d(ideal * std::atan(ideal.norm()) / ideal.norm()) : ideal;
  EXPECT_TRUE(plain.Distort(ideal).isApprox(expected, 1e-12));
  EXPECT_EQ(plain.HasDistortion(), GetParam() == LensModel::kFisheye);
}

TEST_P(LensTest, YamlRoundTrips) {
  testing::TempDir dir;
  const Camera camera = Lens();
  SaveCamera(camera, dir.Path("camera.yaml"));
  const Camera copy = LoadCamera(dir.Path("camera.yaml"));
  EXPECT_EQ(copy.lens, camera.lens);
  EXPECT_EQ(copy.distortion, camera.distortion);
  EXPECT_FALSE(copy.Undistorted().HasDistortion());
  EXPECT_EQ(copy.Undistorted().K(), camera.K());
}

INSTANTIATE_TEST_SUITE_P(Models, LensTest, ::testing::Values(LensModel::kRadialTangential, LensModel::kFisheye),
                         [](const ::testing::TestParamInfo<LensModel>& info) {
                           return info.param == LensModel::kFisheye ? "fisheye" : "radtan";
                         });

// A wide lens is undistorted to the focal lengths camera.yaml gives (OpenCV's new camera matrix): they go with a
// resize, round-trip through the YAML, and need a lens.
TEST(Camera, UndistortedFocalLengths) {
  Camera camera = TestCamera();
  camera.lens = LensModel::kFisheye;
  camera.undistorted_fx = 24;
  camera.undistorted_fy = 25;
  const Camera undistorted = camera.Undistorted();
  EXPECT_EQ(undistorted.fx, 24);
  EXPECT_EQ(undistorted.fy, 25);
  EXPECT_EQ(undistorted.cx, camera.cx);
  EXPECT_FALSE(undistorted.HasDistortion());
  const Camera half = camera.Resized(camera.width / 2, camera.height / 2);
  EXPECT_DOUBLE_EQ(half.Undistorted().fx, 12);
  EXPECT_DOUBLE_EQ(half.fx, camera.fx / 2);
  testing::TempDir dir;
  const std::string path = dir.Path("camera.yaml");
  SaveCamera(camera, path);
  const Camera copy = LoadCamera(path);
  EXPECT_EQ(copy.undistorted_fx, 24);
  EXPECT_EQ(copy.undistorted_fy, 25);
  const std::string base = "width: 64\nheight: 48\nfx: 30\nfy: 31\ncx: 31.5\ncy: 23.5\n";
  std::ofstream(path) << base << "undistorted_fx: 20\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "undistorted_fx", "needs a lens");
  std::ofstream(path) << base << "distortion_model: fisheye\nundistorted_fy: -3\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "undistorted_fy", "> 0");
}

TEST(Camera, FisheyeYamlNamesItsKeys) {
  testing::TempDir dir;
  const std::string path = dir.Path("camera.yaml");
  const std::string base = "width: 64\nheight: 48\nfx: 30\nfy: 31\ncx: 31.5\ncy: 23.5\n";
  std::ofstream(path) << base << "distortion_model: fisheye\nk1: 0.01\nk4: -0.002\n";
  const Camera camera = LoadCamera(path);
  EXPECT_EQ(camera.lens, LensModel::kFisheye);
  EXPECT_DOUBLE_EQ(camera.distortion[3], -0.002);
  std::ofstream(path) << base << "distortion_model: fisheye\np1: 0.01\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "p1");
  std::ofstream(path) << base << "distortion_model: kannala\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "distortion_model", "none, radtan or fisheye");
  std::ofstream(path) << base << "distortion_model: none\n";
  EXPECT_FALSE(LoadCamera(path).HasDistortion());
  std::ofstream(path) << base << "distortion_model: none\nk1: 0.1\n";
  EXPECT_ERROR_MENTIONS(LoadCamera(path), path, "k1");
}

}  // namespace
}  // namespace ddvnb
