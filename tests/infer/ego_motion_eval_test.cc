#include "infer/ego_motion_eval.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/se3.h"
#include "infer/sources.h"
#include "tests/infer/tracking_fixture.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

// The true relative pose with its translation scaled by `scale`: a flow that falls short of the motion.
class ScaledEgoMotion : public EgoMotionSource {
 public:
  ScaledEgoMotion(Trajectory truth, double scale) : truth_(std::move(truth)), scale_(scale) {}
  Eigen::Isometry3d RefFromCur(int ref_index, const cv::Mat1f& ref_depth, int cur_index, DepthSource&) override {
    EXPECT_FALSE(ref_depth.empty());
    Eigen::Isometry3d pose = RelativePose(truth_[ref_index].world_from_cam, truth_[cur_index].world_from_cam);
    pose.translation() *= scale_;
    return pose;
  }

 private:
  Trajectory truth_;
  double scale_;
};

TEST(EgoMotionEval, TheTruthHasNoErrorAndAShortfallIsMeasuredAsOne) {
  const testing::TrackingCase scene(41);
  NoDepthSource no_depth(41, scene.camera);
  OracleEgoMotion truth(scene.truth);
  int reported = 0;
  const EgoMotionEvalSummary exact = EvaluateEgoMotion(truth, no_depth, scene.truth, 41, *scene.renderer,
                                                       scene.camera, 10, [&](int done, int total) {
                                                         EXPECT_EQ(done, ++reported);
                                                         EXPECT_EQ(total, 4);
                                                       });
  EXPECT_EQ(reported, 4);
  // 10-15 mm/s at 30 fps: every loop of 10 frames moves 3-5 mm, so all four are scored.
  ASSERT_EQ(exact.loops, 4);
  double motion_mm = 0;
  for (int ref = 0; ref < 40; ref += 10)
    motion_mm += RelativePose(scene.truth[ref].world_from_cam, scene.truth[ref + 10].world_from_cam)
                     .translation()
                     .norm();
  EXPECT_NEAR(exact.motion_mm, motion_mm, 1e-9);
  EXPECT_NEAR(exact.error_mm, 0, 1e-9);
  EXPECT_NEAR(exact.median_along, 1, 1e-9);
  EXPECT_NEAR(exact.mean_rotation_error_deg, 0, 1e-6);

  ScaledEgoMotion short_of_it(scene.truth, 0.8);
  const EgoMotionEvalSummary scaled =
      EvaluateEgoMotion(short_of_it, no_depth, scene.truth, 41, *scene.renderer, scene.camera, 10);
  EXPECT_NEAR(scaled.error_mm, 0.2 * motion_mm, 1e-9);
  EXPECT_NEAR(scaled.median_relative_error, 0.2, 1e-9);
  EXPECT_NEAR(scaled.median_along, 0.8, 1e-9);
  EXPECT_NEAR(scaled.mean_rotation_error_deg, 0, 1e-6);
  const nlohmann::json report = nlohmann::json::parse(scaled.Json());
  EXPECT_NEAR(report["error_over_motion"].get<double>(), 0.2, 1e-9) << scaled.Json();
  EXPECT_NEAR(report["forwards"]["error_over_motion"].get<double>(), 0.2, 1e-9) << scaled.Json();
  EXPECT_TRUE(report["backwards"]["error_over_motion"].is_null()) << scaled.Json();  // no loop backwards: no share
  // The path goes in: every loop forwards. Its frames in reverse are a scope withdrawn: every loop backwards.
  EXPECT_EQ(scaled.forwards.loops, 4);
  EXPECT_EQ(scaled.backwards.loops, 0);
  EXPECT_NEAR(scaled.forwards.error_mm, scaled.error_mm, 1e-12);
  const Trajectory withdrawn(scene.truth.rbegin(), scene.truth.rend());
  ScaledEgoMotion short_of_it_out(withdrawn, 0.8);
  const EgoMotionEvalSummary out =
      EvaluateEgoMotion(short_of_it_out, no_depth, withdrawn, 41, *scene.renderer, scene.camera, 10);
  EXPECT_EQ(out.backwards.loops, 4);
  EXPECT_EQ(out.forwards.loops, 0);
  EXPECT_NEAR(out.backwards.error_mm / out.backwards.motion_mm, 0.2, 1e-9);
}

TEST(EgoMotionEval, PosesThatAreNotOneAFrameAndAskedDepthAreErrors) {
  const testing::TrackingCase scene(21);
  NoDepthSource no_depth(21, scene.camera);
  OracleEgoMotion truth(scene.truth);
  EXPECT_ERROR_MENTIONS(EvaluateEgoMotion(truth, no_depth, scene.truth, 25, *scene.renderer, scene.camera, 10),
                        "25 frames", "21 true poses");
  EXPECT_ERROR_MENTIONS(no_depth.Depth(3), "depth of frame 3");
}

}  // namespace
}  // namespace ddvnb
