#include "core/lens_rays.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

Camera Square(int size, double f) {
  Camera camera;
  camera.width = camera.height = size;
  camera.fx = camera.fy = f;
  camera.cx = camera.cy = (size - 1) / 2.0;
  return camera;
}

TEST(LensRays, APinholesRaysAreKInverse) {
  const Camera camera = Square(16, 12);
  const cv::Mat3f& rays = *LensRays(camera);
  for (int v = 0; v < 16; ++v)
    for (int u = 0; u < 16; ++u) {
      const Eigen::Vector3d expected = camera.Ray({double(u), double(v)});
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(rays(v, u)[k], expected[k], 1e-6);
    }
}

// Equidistant: r pixels from the centre is theta = r / f off the axis, the ray's tangent tan(theta); in the
// pixel's direction.
TEST(LensRays, AnEquidistantLensSeesThetaEqualsROverF) {
  Camera camera = Square(40, 14);  // the corners beyond 90 deg
  camera.lens = LensModel::kFisheye;
  const cv::Mat3f& rays = *LensRays(camera);
  int with_ray = 0, without = 0;
  for (int v = 0; v < 40; ++v)
    for (int u = 0; u < 40; ++u) {
      const double du = u - camera.cx, dv = v - camera.cy, theta = std::hypot(du, dv) / camera.fx;
      const cv::Vec3f ray = rays(v, u);
      if (theta >= 0.5 * M_PI - 0.01) {  // a pinhole ray of z = 1 cannot point there
        if (theta > 0.5 * M_PI) {
          EXPECT_EQ(ray[2], 0.0f) << u << "," << v;
        }
        without += ray[2] == 0;
        continue;
      }
      ASSERT_EQ(ray[2], 1.0f) << u << "," << v;
      ++with_ray;
      EXPECT_NEAR(std::hypot(ray[0], ray[1]), std::tan(theta), 1e-4 * (1 + std::tan(theta))) << u << "," << v;
      if (theta > 0) {
        EXPECT_NEAR(std::atan2(ray[1], ray[0]), std::atan2(dv, du), 1e-5) << u << "," << v;
      }
    }
  EXPECT_GT(with_ray, 1000);
  EXPECT_GT(without, 0);
}

// With coefficients, each ray lands back on its pixel through Distort (pixel -> ray -> pixel).
TEST(LensRays, RaysRoundTripThroughTheLens) {
  for (const LensModel lens : {LensModel::kFisheye, LensModel::kRadialTangential}) {
    Camera camera = Square(32, 20);
    camera.lens = lens;
    camera.distortion = lens == LensModel::kFisheye ? std::array<double, 5>{-0.03, 0.004, 0, 0, 0}
                                                    : std::array<double, 5>{-0.2, 0.03, 0.001, -0.002, 0};
    const cv::Mat3f& rays = *LensRays(camera);
    for (int v = 0; v < 32; ++v)
      for (int u = 0; u < 32; ++u) {
        const cv::Vec3f ray = rays(v, u);
        if (ray[2] == 0) continue;
        const Eigen::Vector2d seen = camera.Distort({ray[0], ray[1]});
        EXPECT_NEAR(camera.fx * seen.x() + camera.cx, u, 1e-3);
        EXPECT_NEAR(camera.fy * seen.y() + camera.cy, v, 1e-3);
      }
    // Cached: the same camera gives the same table, another camera another one.
    EXPECT_EQ(LensRays(camera).get(), LensRays(camera).get());
    Camera other = camera;
    other.distortion[0] *= 1.0000001;
    EXPECT_NE(LensRays(other).get(), LensRays(camera).get());
  }
}

}  // namespace
}  // namespace ddvnb
