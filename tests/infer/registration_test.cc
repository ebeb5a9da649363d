#include "infer/registration.h"

#include <gtest/gtest.h>

#include "core/depth_metrics.h"
#include "core/se3.h"
#include "tests/infer/tracking_fixture.h"
#include "tests/sim/test_meshes.h"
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

// A power law of depth, as a depth net's far range is compressed: an affine map of log depth, which NCC is blind
// to, but not of depth.
TEST(Registration, LogDepthIsBlindToAPowerLawOfDepth) {
  const testing::TrackingCase scene(40);
  RegistrationOptions by_depth, by_log_depth;
  by_log_depth.compared = "log_depth";
  double depth_error_mm = 0, log_depth_error_mm = 0;
  for (int frame : {5, 20, 35}) {
    const Eigen::Isometry3d truth = scene.truth[frame].world_from_cam;
    cv::Mat1f compressed = ClampDepth(scene.depth[frame], by_depth.z_max_mm) / 20.0f;
    cv::pow(compressed, 0.6, compressed);
    compressed *= 20.0f;  // 150 mm -> 67 mm: below z_max, so nothing is clamped again
    const RegistrationSummary summary =
        Register(compressed, scene.camera, Perturbed(truth, 3, 5), *scene.renderer, by_log_depth);
    EXPECT_NEAR(summary.ncc, 1.0, 1e-3) << summary.BriefReport();
    EXPECT_LT(testing::PositionError(summary.world_from_cam, truth), 0.5) << summary.BriefReport();
    EXPECT_LT(RotationAngle(summary.world_from_cam.linear(), truth.linear()) * 180 / M_PI, 1.0);
    log_depth_error_mm += testing::PositionError(summary.world_from_cam, truth);
    depth_error_mm += testing::PositionError(
        Register(compressed, scene.camera, Perturbed(truth, 3, 5), *scene.renderer, by_depth).world_from_cam, truth);
  }
  // The paper's depth NCC is pulled off by the law (1.5 / 1.8 / 0.2 mm against 0.5 / 0.4 / 0.03 when written).
  EXPECT_LT(log_depth_error_mm, 0.5 * depth_error_mm);
}

TEST(Registration, ComparedMapsAreTheClampedDepthOrItsLog) {
  const cv::Mat1f depth = (cv::Mat1f(1, 4) << 0.5f, 1.0f, 8.0f, 150.0f);
  EXPECT_EQ(cv::norm(ComparedMap(depth, "depth"), depth, cv::NORM_INF), 0);
  const cv::Mat1f log_depth = ComparedMap(depth, "log_depth");
  const float floor_mm[4] = {1.0f, 1.0f, 8.0f, 150.0f};  // the scope does not come closer than a millimetre
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(log_depth(0, k), std::log(floor_mm[k]), 1e-6);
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

// RenderedNcc is a correlation: the truth scaled and shifted (a depth net's error of scale and offset) still
// correlates 1 with the model at the true pose, and the model 2 mm to the side correlates less.
TEST(Registration, RenderedNccIsBlindToScaleAndOffsetButNotToAMovedPose) {
  const testing::TrackingCase scene(10);
  const cv::Mat1f affine = ClampDepth(scene.depth[3], 150) * 0.7 + 4.0;  // within z_max: no clamp bends it
  const Eigen::Isometry3d truth = scene.truth[3].world_from_cam;
  EXPECT_NEAR(RenderedNcc(affine, scene.camera, truth, *scene.renderer, 150), 1.0, 1e-6);
  Eigen::Isometry3d aside = truth;
  aside.translation() += truth.linear() * Eigen::Vector3d(2, 0, 0);
  EXPECT_LT(RenderedNcc(affine, scene.camera, aside, *scene.renderer, 150), 0.99);
}

// In a straight open tube whose far end lies beyond z_max, a step along the axis changes nothing the camera sees:
// no sharpness. Facing the tube's closed end 30 mm ahead, a 2 mm step either way moves it: the match falls off.
TEST(Registration, AxialSharpnessSeesTheAxisOnlyWhereTheTubeEnds) {
  const double radius = 8;
  TriangleMesh open_tube = testing::Tube(radius, -20, 400, 64, 4), closed_tube = testing::Tube(radius, -20, 30, 64, 4);
  // The end cap: a fan from a centre vertex to the last ring, wound to face the camera.
  const int centre = int(closed_tube.vertices.size()), last_ring = centre - 64;
  closed_tube.vertices.emplace_back(0.f, 0.f, 30.f);
  for (int i = 0; i < 64; ++i) closed_tube.faces.emplace_back(centre, last_ring + (i + 1) % 64, last_ring + i);
  Camera camera;
  camera.width = camera.height = 32;
  camera.fx = camera.fy = 16;
  camera.cx = camera.cy = 15.5;
  camera.far_mm = 500;
  const RaycastRenderer open_renderer(open_tube), closed_renderer(closed_tube);
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const cv::Mat1f in_tube_depth = open_renderer.RenderDepth(camera, pose);
  const cv::Mat1f facing_end_depth = closed_renderer.RenderDepth(camera, pose);
  for (const std::string compared : {"depth", "log_depth"}) {
    RegistrationOptions options;
    options.compared = compared;
    const double in_tube = AxialSharpness(in_tube_depth, camera, pose, open_renderer, options, 2.0);
    const double facing_end = AxialSharpness(facing_end_depth, camera, pose, closed_renderer, options, 2.0);
    EXPECT_NEAR(in_tube, 0, 1e-6) << compared;
    EXPECT_GT(facing_end, 1e-4) << compared;  // log depth sees the cap's move less: a near-uniform offset there
    if (compared == "depth") {
      // The match at the true pose is exact (NCC 1): the sharpness is 1 less the better neighbour's, as
      // RenderedNcc, the plain comparison, has them.
      const auto ncc_at = [&](double z_mm) {
        return RenderedNcc(facing_end_depth, camera, Eigen::Isometry3d(Eigen::Translation3d(0, 0, z_mm)),
                           closed_renderer, options.z_max_mm);
      };
      EXPECT_GT(facing_end, 1e-3);
      EXPECT_NEAR(facing_end, 1 - std::max(ncc_at(2), ncc_at(-2)), 1e-5);
    }
  }
}

// PRAXIS (Powell) keeps to its box through the objective: from 3 mm / 5 deg off it registers, and with the truth
// beyond the box its answer stays on the box, never outside it. It draws random directions: seeded, it answers the
// same every time.
TEST(Registration, PowellKeepsToItsBoxThroughTheObjective) {
  const testing::TrackingCase scene(12);
  RegistrationOptions options;
  options.algorithm = "praxis";
  Vector6d delta;
  delta << 1.8, -1.92, 1.44, 0.052, 0.042, -0.056;  // 3 mm, 5 deg
  // Measured: 0.57, 0.08 and 0.38 mm off; from frame 6 it stops 5.8 mm off (PRAXIS registers 92 % of the
  // benchmark's poses, docs/performance.md).
  for (const int frame : {3, 9, 11}) {
    const Eigen::Isometry3d truth = scene.truth[frame].world_from_cam;
    const RegistrationSummary near =
        Register(scene.depth[frame], scene.camera, truth * PoseFromVector(delta), *scene.renderer, options);
    EXPECT_LT(testing::PositionError(near.world_from_cam, truth), 1.0) << "frame " << frame << ": " << near.BriefReport();
    const RegistrationSummary again =
        Register(scene.depth[frame], scene.camera, truth * PoseFromVector(delta), *scene.renderer, options);
    EXPECT_TRUE(again.world_from_cam.isApprox(near.world_from_cam, 0)) << "frame " << frame;
  }
  const Eigen::Isometry3d truth = scene.truth[6].world_from_cam;
  options.max_translation_mm = 1;
  options.max_rotation_deg = 2;
  const Eigen::Isometry3d start = truth * PoseFromVector(delta);
  const RegistrationSummary boxed = Register(scene.depth[6], scene.camera, start, *scene.renderer, options);
  const Vector6d moved = VectorFromPose(start.inverse() * boxed.world_from_cam);
  for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(moved[k]), 1.0 + 1e-9) << "axis " << k;
  for (int k = 3; k < 6; ++k) EXPECT_LE(std::abs(moved[k]), 2 * M_PI / 180 + 1e-9) << "axis " << k;
  EXPECT_TRUE(boxed.at_bound);
}

// The in-place comparison against the composition it replaces: ClampDepth, ComparedMap, MaskedNcc and cv::mean of
// the absolute difference, on maps with holes (0), depths past z_max and under a millimetre, with and without a mask.
TEST(Registration, TheRenderComparisonIsTheClampedMapsNccAndMeanDifference) {
  cv::RNG rng(5);
  const int size = 24;
  for (const char* compared : {"depth", "log_depth"})
    for (bool masked : {false, true}) {
      RegistrationOptions options;
      options.z_max_mm = 40;
      options.compared = compared;
      options.absolute_weight = 0.5;
      cv::Mat1f estimate(size, size), render(size, size);
      rng.fill(estimate, cv::RNG::UNIFORM, -5.0, 60.0);
      rng.fill(render, cv::RNG::UNIFORM, -5.0, 60.0);
      estimate(3, 4) = 0.5f;
      render(7, 8) = 0.7f;
      cv::Mat1b mask(size, size, uchar(255));
      if (masked) mask(cv::Rect(0, 0, 10, size)) = 0;
      const cv::Mat1f target = ClampDepth(estimate, options.z_max_mm);
      const cv::Mat1f compared_target = ComparedMap(target, compared);
      const cv::Mat1b used = masked ? mask : cv::Mat1b();
      RenderComparison comparison(target, compared_target, options, used);
      for (int repeat = 0; repeat < 2; ++repeat) {  // the buffer reused
        render.copyTo(comparison.rendered());
        double difference = -1;
        const double ncc = comparison.Ncc(&difference);
        const cv::Mat1f clamped = ClampDepth(render, options.z_max_mm);
        EXPECT_EQ(ncc, MaskedNcc(compared_target, ComparedMap(clamped, compared), used)) << compared << masked;
        const double expected = (masked ? cv::mean(cv::abs(target - clamped), mask)[0]
                                        : cv::mean(cv::abs(target - clamped))[0]) / options.z_max_mm;
        EXPECT_NEAR(difference, expected, 1e-9) << compared << masked;
        EXPECT_GT(ncc, -0.5);
        EXPECT_LT(ncc, 0.5);
      }
      options.absolute_weight = 0;
      RenderComparison unweighed(target, compared_target, options, used);
      render.copyTo(unweighed.rendered());
      double difference = -1;
      unweighed.Ncc(&difference);
      EXPECT_EQ(difference, 0.0);
    }
}

// Renders shared out over two threads change nothing of a registration: the same renders, the same pose.
TEST(Registration, TwoThreadsRegisterAsOne) {
  const testing::TrackingCase scene(25);
  RegistrationOptions one, two;
  two.threads = 2;
  for (const char* compared : {"depth", "log_depth"}) {
    one.compared = two.compared = compared;
    const Eigen::Isometry3d start = Perturbed(scene.truth[12].world_from_cam, 3, 5);
    const RegistrationSummary a = Register(scene.depth[12], scene.camera, start, *scene.renderer, one);
    const RegistrationSummary b = Register(scene.depth[12], scene.camera, start, *scene.renderer, two);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_EQ(a.ncc, b.ncc);
    EXPECT_TRUE(a.world_from_cam.matrix() == b.world_from_cam.matrix()) << compared;
  }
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
  bad = RegistrationOptions();
  bad.compared = "disparity";
  EXPECT_ERROR_MENTIONS(bad.Check("track.yaml"), "track.yaml", "compared");
  bad = RegistrationOptions();
  bad.threads = 0;
  EXPECT_ERROR_MENTIONS(bad.Check("track.yaml"), "track.yaml", "threads");
}

}  // namespace
}  // namespace ddvnb
