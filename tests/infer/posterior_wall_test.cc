#include "infer/posterior_wall.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "tests/infer/tracking_fixture.h"

namespace ddvnb {
namespace {

double AngleBetweenDeg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::abs(std::remainder(std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x()), 2 * M_PI)) * 180 / M_PI;
}

// The simulator's shader leaves the rings off the trachea's back (PosteriorAxis): seen from its axis at any roll, the
// back the frame shows is where that direction projects.
TEST(PosteriorWall, TheRinglessArcIsWhereTheShaderPutTheBackAtEveryRoll) {
  const testing::TrackingCase scene(1);
  const Camera camera = scene.camera.Resized(128, 128);
  const std::vector<RingedSegment> rings = RingedSegments(scene.tree);
  const Branch& trachea = scene.tree.branches[0];
  const Eigen::Vector3d z = trachea.Direction();
  const Eigen::Vector3d axis = PosteriorAxis(scene.tree);
  const Eigen::Vector3d back = (axis - axis.dot(z) * z).normalized();
  std::vector<double> errors_deg;
  for (uint64_t patient : {5, 6}) {
    const Material material = DrawMaterial("patient", patient);
    for (int roll_deg = 0; roll_deg < 360; roll_deg += 45) {
      const Eigen::Vector3d y = Eigen::AngleAxisd(roll_deg * M_PI / 180, z) * back;
      Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
      world_from_cam.linear() << y.cross(z), y, z;
      world_from_cam.translation() = trachea.AxisPoint(15);
      const cv::Mat3b frame = ShadeFrame(scene.renderer->RenderSurface(camera, world_from_cam), camera,
                                         world_from_cam, material, rings, 1);
      const PosteriorWall wall = FindPosteriorWall(frame);
      EXPECT_TRUE(wall.found) << "roll " << roll_deg << ": " << wall.BriefReport();
      const Eigen::Vector3d seen = world_from_cam.linear().transpose() * back;
      errors_deg.push_back(AngleBetweenDeg(wall.back_in_image, seen.head<2>()));
      // A lumen black to the sensor (here everything darker than a tenth of full scale) is still the lumen.
      cv::Mat3b clipped = frame.clone();
      cv::Mat1b grey;
      cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
      clipped.setTo(cv::Scalar::all(0), grey < 25);
      const PosteriorWall black = FindPosteriorWall(clipped);
      EXPECT_LT((black.lumen_px - wall.lumen_px).norm(), 6) << "roll " << roll_deg;
      EXPECT_LT(AngleBetweenDeg(black.back_in_image, wall.back_in_image), 10) << "roll " << roll_deg;
    }
  }
  std::sort(errors_deg.begin(), errors_deg.end());
  EXPECT_LT(errors_deg[errors_deg.size() / 2], 8);
  EXPECT_LT(errors_deg.back(), 20);
}

// Without rings there is no back to tell: the same view, the rings' contrast 0, is not found.
TEST(PosteriorWall, AFrameWithoutRingsShowsNoBack) {
  const testing::TrackingCase scene(1);
  const Camera camera = scene.camera.Resized(128, 128);
  Material material = DrawMaterial("patient", 5);
  material.ring_contrast = 0;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  const Branch& trachea = scene.tree.branches[0];
  const Eigen::Vector3d z = trachea.Direction(), x = z.unitOrthogonal();
  world_from_cam.linear() << x, z.cross(x), z;
  world_from_cam.translation() = trachea.AxisPoint(15);
  const cv::Mat3b frame = ShadeFrame(scene.renderer->RenderSurface(camera, world_from_cam), camera, world_from_cam,
                                     material, RingedSegments(scene.tree), 1);
  const PosteriorWall wall = FindPosteriorWall(frame);
  EXPECT_FALSE(wall.found) << wall.BriefReport();
  EXPECT_GE(wall.contrast, 0);
  EXPECT_FALSE(FindPosteriorWall(cv::Mat3b(64, 64, cv::Vec3b(0, 0, 0))).found);  // nothing lit
  EXPECT_THROW(FindPosteriorWall(frame, cv::Mat1b(32, 32, uchar(255))), Error);
  PosteriorWallOptions bad;
  bad.arc_deg = 10;
  EXPECT_THROW(FindPosteriorWall(frame, cv::Mat1b(), bad), Error);
}

// Turning about the optical axis keeps the position and the view and brings the back to the image direction asked.
TEST(PosteriorWall, TurnedToBackRollsAboutTheOpticalAxisOnly) {
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  world_from_cam.translation() = Eigen::Vector3d(4, -5, 6);
  const Eigen::Vector3d posterior = Eigen::Vector3d(0.2, 1, -0.1).normalized();
  for (const Eigen::Vector2d& wanted : {Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, -1)}) {
    const Eigen::Isometry3d turned = TurnedToBack(world_from_cam, posterior, wanted);
    EXPECT_LT((turned.translation() - world_from_cam.translation()).norm(), 1e-12);
    EXPECT_LT((turned.linear().col(2) - world_from_cam.linear().col(2)).norm(), 1e-12);
    const Eigen::Vector3d seen = turned.linear().transpose() * posterior;
    EXPECT_LT(AngleBetweenDeg(seen.head<2>(), wanted), 1e-9);
  }
  // The back straight ahead has no direction in the image: the pose is left as it was.
  const Eigen::Vector3d ahead = world_from_cam.linear().col(2);
  EXPECT_TRUE(TurnedToBack(world_from_cam, ahead, {1, 0}).isApprox(world_from_cam));
}

}  // namespace
}  // namespace ddvnb
