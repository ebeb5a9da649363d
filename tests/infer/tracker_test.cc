#include "infer/tracker.h"

#include <gtest/gtest.h>

#include "core/se3.h"
#include "core/trajectory_metrics.h"
#include "infer/sources.h"
#include "tests/infer/tracking_fixture.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

Trajectory ToTrajectory(const TrackSummary& summary, const Trajectory& truth) {
  Trajectory out;
  for (size_t i = 0; i < summary.frames.size(); ++i) out.push_back({truth[i].timestamp_s, summary.frames[i].world_from_cam});
  return out;
}

class TrackerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new testing::TrackingCase(90); }
  static void TearDownTestSuite() { delete scene_; }
  static testing::TrackingCase* scene_;

  TrajectoryMetrics Run(const std::string& mode, EgoMotionSource* ego, const std::string& schedule = "offline") {
    TrackerOptions options;
    options.mode = mode;
    options.m = 10;
    options.schedule = schedule;
    testing::MemoryDepthSource source = scene_->Source();
    const TrackSummary summary = Track(source, ego, *scene_->renderer, scene_->truth[0].world_from_cam, options);
    EXPECT_EQ(summary.frames.size(), scene_->truth.size());
    last_ = summary;
    return EvaluateTrajectory(scene_->truth, ToTrajectory(summary, scene_->truth));
  }
  TrackSummary last_;
};
testing::TrackingCase* TrackerTest::scene_ = nullptr;

TEST_F(TrackerTest, RegistrationOnlyTracksTrueDepth) {
  const TrajectoryMetrics metrics = Run("r", nullptr);
  EXPECT_LT(metrics.ate_mean_mm, 1.0) << metrics.Table();
  EXPECT_EQ(last_.lost_frames, 0);
}

TEST_F(TrackerTest, DualLoopWithExactRelativePoses) {
  OracleEgoMotion oracle(scene_->truth);
  const TrajectoryMetrics metrics = Run("er", &oracle);
  EXPECT_LT(metrics.ate_mean_mm, 1.0) << metrics.Table();
  EXPECT_EQ(last_.registrations, 8);  // at frames 10, 20, ..., 80
  EXPECT_TRUE(last_.frames[10].registered);
  EXPECT_FALSE(last_.frames[11].registered);
}

TEST_F(TrackerTest, EgoMotionDriftsAndRegistrationCorrectsIt) {
  // A bias of 0.15 mm and 0.2 deg per frame: ego-motion alone accumulates it, the dual loop resets it every m.
  Vector6d bias;
  bias << 0.15, 0.0, 0.0, 0.0, 0.2 * M_PI / 180, 0.0;
  OracleEgoMotion biased(scene_->truth, PoseFromVector(bias));
  const TrajectoryMetrics drift = Run("e", &biased);
  const TrajectoryMetrics corrected = Run("er", &biased);
  EXPECT_GT(drift.ate_max_mm, 5.0) << drift.Table();
  EXPECT_LT(corrected.ate_mean_mm, 0.5 * drift.ate_mean_mm) << corrected.Table();
  // Between corrections the error can reach about two loops of bias (the unrefined reference carries one):
  // 2 x 10 x 0.15 mm plus the rotation's share; it must not grow along the sequence as the drift does.
  EXPECT_LT(corrected.ate_max_mm, 4.0) << corrected.Table();
  EXPECT_GT(drift.ate_max_mm, 2 * corrected.ate_max_mm);
}

TEST_F(TrackerTest, OfflineIsDeterministicRealtimeGivesOnePosePerFrame) {
  Vector6d bias;
  bias << 0.1, 0.05, 0.0, 0.0, 0.0, 0.1 * M_PI / 180;
  OracleEgoMotion biased(scene_->truth, PoseFromVector(bias));
  Run("er", &biased);
  const TrackSummary first = last_;
  Run("er", &biased);
  for (size_t i = 0; i < first.frames.size(); ++i)
    ASSERT_TRUE(first.frames[i].world_from_cam.isApprox(last_.frames[i].world_from_cam, 0)) << "frame " << i;
  const TrajectoryMetrics realtime = Run("er", &biased, "realtime");
  EXPECT_EQ(realtime.frames, int(scene_->truth.size()));
  EXPECT_GE(last_.registrations, 1);
  for (const FrameResult& frame : last_.frames) EXPECT_TRUE(IsValidPose(frame.world_from_cam));
}

TEST_F(TrackerTest, LossIsMarkedAndRecovered) {
  // Frames 30-44 show something that is not the airway (a flat wall): registration cannot match them, the
  // tracker marks them lost and keeps the ego-motion estimate; once real depth returns it recovers.
  std::vector<cv::Mat1f> depth = scene_->depth;
  for (int i = 30; i < 45; ++i) depth[i] = cv::Mat1f(64, 64, 20.0f);
  for (int i = 30; i < 45; ++i)
    for (int v = 0; v < 64; ++v) depth[i](v, 0) = 5.0f + v;  // not constant, so NCC is defined
  testing::MemoryDepthSource source(depth, scene_->camera);
  OracleEgoMotion oracle(scene_->truth);
  TrackerOptions options;
  options.m = 10;
  const TrackSummary summary = Track(source, &oracle, *scene_->renderer, scene_->truth[0].world_from_cam, options);
  EXPECT_TRUE(summary.frames[40].lost);
  EXPECT_FALSE(summary.frames[89].lost);
  EXPECT_GE(summary.recoveries, 1);
  EXPECT_GT(summary.lost_frames, 0);
  // While lost, the oracle ego-motion carries the pose: still on track.
  EXPECT_LT(testing::PositionError(summary.frames[45].world_from_cam, scene_->truth[45].world_from_cam), 2.0);
}

TEST_F(TrackerTest, ModesNeedTheirSources) {
  TrackerOptions options;
  testing::MemoryDepthSource source = scene_->Source();
  EXPECT_ERROR_MENTIONS(Track(source, nullptr, *scene_->renderer, scene_->truth[0].world_from_cam, options), "ego-motion");
  options.mode = "x";
  EXPECT_ERROR_MENTIONS(options.Check("track.yaml"), "track.yaml", "mode");
}

}  // namespace
}  // namespace ddvnb
