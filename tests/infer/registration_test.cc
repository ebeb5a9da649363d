#include "infer/registration.h"

#include <gtest/gtest.h>

#include "core/se3.h"
#include "tests/infer/tracking_fixture.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

Eigen::Isometry3d Perturbed(const Eigen::Isometry3d& pose, double mm, double deg) {
  Vector6d delta;
  delta << mm * 0.6, -mm * 0.64, mm * 0.48, deg * M_PI / 180 * 0.6, deg * M_PI / 180 * 0.48, -deg * M_PI / 180 * 0.64;
  return pose * PoseFromVector(delta);
}

TEST(Registration, RecoversAPerturbedPoseFromTrueDepth) {
  const testing::TrackingCase scene(40);
  RegistrationOptions options;
  for (int frame : {5, 20, 35}) {
    const Eigen::Isometry3d truth = scene.truth[frame].world_from_cam;
    const RegistrationSummary summary =
        Register(scene.depth[frame], scene.camera, Perturbed(truth, 3, 5), *scene.renderer, options);
    EXPECT_LT(testing::PositionError(summary.world_from_cam, truth), 0.5) << summary.BriefReport();
    EXPECT_LT(RotationAngle(summary.world_from_cam.linear(), truth.linear()) * 180 / M_PI, 1.0);
    EXPECT_TRUE(summary.converged) << summary.BriefReport();
    EXPECT_GT(summary.ncc, summary.initial_ncc);
    EXPECT_GT(summary.evaluations, 10);
  }
}

TEST(Registration, ReportsFailureHonestlyFromFarAway) {
  const testing::TrackingCase scene(40);
  RegistrationOptions options;
  options.max_translation_mm = 5;
  options.max_rotation_deg = 10;
  int claimed_wrongly = 0;
  for (int frame : {5, 20, 35}) {
    const Eigen::Isometry3d truth = scene.truth[frame].world_from_cam;
    const RegistrationSummary summary =
        Register(scene.depth[frame], scene.camera, Perturbed(truth, 15, 40), *scene.renderer, options);
    if (summary.converged && testing::PositionError(summary.world_from_cam, truth) > 2) ++claimed_wrongly;
  }
  EXPECT_EQ(claimed_wrongly, 0);
}

TEST(Registration, NccOfTheTruePoseIsOne) {
  const testing::TrackingCase scene(10);
  EXPECT_NEAR(RenderedNcc(scene.depth[3], scene.camera, scene.truth[3].world_from_cam, *scene.renderer, 150), 1.0, 1e-6);
}

TEST(Registration, BadInput) {
  const testing::TrackingCase scene(5);
  Eigen::Isometry3d nan = scene.truth[0].world_from_cam;
  nan.translation().x() = std::nan("");
  EXPECT_ERROR_MENTIONS(Register(scene.depth[0], scene.camera, nan, *scene.renderer, RegistrationOptions()), "initial pose");
  Camera other = scene.camera;
  other.width = 32;
  EXPECT_ERROR_MENTIONS(Register(scene.depth[0], other, scene.truth[0].world_from_cam, *scene.renderer,
                                 RegistrationOptions()),
                        "64x64");
  RegistrationOptions bad;
  bad.algorithm = "gradient";
  EXPECT_ERROR_MENTIONS(bad.Check("track.yaml"), "track.yaml", "algorithm");
}

}  // namespace
}  // namespace ddvnb
