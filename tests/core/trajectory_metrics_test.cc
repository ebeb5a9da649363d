#include "core/trajectory_metrics.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/se3.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

StampedPose At(double t, double x, double y, double z, double yaw = 0) {
  Vector6d v;
  v << x, y, z, 0, 0, yaw;
  return {t, PoseFromVector(v)};
}

TEST(TrajectoryMetrics, HandComputedAteAndSuccessRates) {
  // Errors 0, 3, 4 (3-4-5 triangle: 5 is not < 5), 12 mm.
  const Trajectory gt = {At(0, 0, 0, 0), At(1, 10, 0, 0), At(2, 20, 0, 0), At(3, 30, 0, 0)};
  const Trajectory est = {At(0, 0, 0, 0), At(1, 13, 0, 0), At(2, 23, 4, 0), At(3, 30, 0, 12, 0.1)};
  const TrajectoryMetrics m = EvaluateTrajectory(gt, est);
  EXPECT_EQ(m.frames, 4);
  EXPECT_DOUBLE_EQ(m.ate_mean_mm, (0 + 3 + 5 + 12) / 4.0);
  EXPECT_NEAR(m.ate_rmse_mm, std::sqrt((0 + 9 + 25 + 144) / 4.0), 1e-12);
  EXPECT_NEAR(m.ate_std_mm, std::sqrt((25 + 4 + 0 + 49) / 4.0), 1e-12);  // mean 5
  EXPECT_DOUBLE_EQ(m.ate_median_mm, 4.0);                               // (3 + 5) / 2
  EXPECT_DOUBLE_EQ(m.sr5_percent, 50.0);                                // 0 and 3
  EXPECT_DOUBLE_EQ(m.sr10_percent, 75.0);
  EXPECT_NEAR(m.rotation_errors_deg[3], 0.1 * 180 / M_PI, 1e-9);
  EXPECT_EQ(nlohmann::json::parse(m.Json())["sr10_percent"].get<double>(), 75.0);
  EXPECT_EQ(m.ground_truth_frames, 4);
  EXPECT_NE(m.Table().find("frames          4\n"), std::string::npos) << m.Table();
  // An estimate that stops after two frames is scored on those, and the table says of how many.
  const TrajectoryMetrics early = EvaluateTrajectory(gt, {est[0], est[1]});
  EXPECT_EQ(early.frames, 2);
  EXPECT_DOUBLE_EQ(early.ate_mean_mm, 1.5);
  EXPECT_NE(early.Table().find("frames          2 (of 4 in the ground truth)\n"), std::string::npos) << early.Table();
  EXPECT_EQ(nlohmann::json::parse(early.Json())["ground_truth_frames"].get<int>(), 4) << early.Json();
  EXPECT_FALSE(nlohmann::json::parse(early.Json()).contains("by_generation"));
}

TEST(TrajectoryMetrics, TimestampsAreAssociatedOrRejected) {
  const Trajectory gt = {At(0.0, 0, 0, 0), At(0.1, 1, 0, 0), At(0.2, 2, 0, 0)};
  // Estimates in another order and with sub-millisecond jitter still pair up.
  const Trajectory est = {At(0.2000004, 2, 0, 0), At(0.0999996, 1, 0, 0)};
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(gt, est).ate_mean_mm, 0.0);
  const Trajectory wrong = {At(0.15, 1, 0, 0)};
  EXPECT_ERROR_MENTIONS(EvaluateTrajectory(gt, wrong), "0.15", "no ground truth");
  EXPECT_ERROR_MENTIONS(EvaluateTrajectory({}, est), "ground-truth", "no poses");
  // One time twice: in the truth the pairing is ambiguous, in the estimate a frame would count twice.
  const Trajectory twice = {At(0.0, 0, 0, 0), At(0.1, 1, 0, 0), At(0.1, 5, 0, 0)};
  EXPECT_ERROR_MENTIONS(EvaluateTrajectory(twice, est), "ground-truth", "two poses", "0.1");
  EXPECT_ERROR_MENTIONS(EvaluateTrajectory(gt, twice), "estimated", "two poses", "0.1");
  EXPECT_ERROR_MENTIONS(EvaluateTrajectory(gt, {At(0.1, 1, 0, 0), At(0.1000004, 1, 0, 0)}), "estimated", "two poses");
}

TEST(TrajectoryMetrics, RollAndViewDirectionSplitTheRotationError) {
  const Trajectory gt = {At(0, 0, 0, 0), At(1, 10, 0, 0)};
  Trajectory est = gt;
  est[0].world_from_cam.rotate(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));  // roll about the optical axis
  est[1].world_from_cam.rotate(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));  // tilt of the optical axis
  const TrajectoryMetrics m = EvaluateTrajectory(gt, est);
  EXPECT_NEAR(m.roll_mean_deg, 0.1 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(m.view_direction_mean_deg, 0.05 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(m.rotation_mean_deg, 0.15 * 180 / M_PI, 1e-9);
}

TEST(TrajectoryMetrics, RelativePoseErrorSeesDriftNotOffset) {
  Trajectory gt, offset, drifting;
  const Eigen::Isometry3d step_bias(Eigen::Translation3d(0.5, 0, 0) *
                                    Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()));
  for (int i = 0; i < 20; ++i) {
    gt.push_back(At(0.1 * i, 0, 0, 2.0 * i, 0.05 * i));
    offset.push_back(gt.back());
    offset.back().world_from_cam.pretranslate(Eigen::Vector3d(3, 4, 0));  // a constant 5 mm in the CT frame
    // Every frame's motion is the true one followed by a fixed bias in the camera frame.
    drifting.push_back({gt.back().timestamp_s, i == 0 ? gt[0].world_from_cam
                                                      : drifting.back().world_from_cam *
                                                            RelativePose(gt[i - 1].world_from_cam,
                                                                         gt[i].world_from_cam) * step_bias});
  }
  const TrajectoryMetrics still = EvaluateTrajectory(gt, offset);
  EXPECT_NEAR(still.ate_mean_mm, 5.0, 1e-9);
  EXPECT_NEAR(still.rpe_translation_mean_mm, 0.0, 1e-9);
  EXPECT_EQ(still.rpe_pairs, 19);
  // Over one frame the error is the bias itself; over 3 frames the biases compose.
  const TrajectoryMetrics one = EvaluateTrajectory(gt, drifting);
  EXPECT_NEAR(one.rpe_translation_mean_mm, 0.5, 1e-9);
  EXPECT_NEAR(one.rpe_rotation_mean_deg, 0.02 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(one.rpe_roll_mean_deg, 0.02 * 180 / M_PI, 1e-9);
  TrajectoryEvalOptions three;
  three.rpe_frames = 3;
  const TrajectoryMetrics m = EvaluateTrajectory(gt, drifting, three);
  EXPECT_EQ(m.rpe_pairs, 17);
  EXPECT_NEAR(m.rpe_rotation_mean_deg, 0.06 * 180 / M_PI, 1e-6);
  three.rpe_frames = 0;
  EXPECT_ERROR_MENTIONS(EvaluateTrajectory(gt, drifting, three), "rpe_frames");
}

TEST(TrajectoryMetrics, GapLongerThanTheTrajectoryHasNoRelativePoseErrorRatherThanZero) {
  const Trajectory gt = {At(0, 0, 0, 0), At(1, 10, 0, 0), At(2, 20, 0, 0)};
  const Trajectory est = {At(0, 0, 0, 0), At(1, 13, 0, 0), At(2, 20, 0, 0)};  // a 3 mm jump out and back
  TrajectoryEvalOptions options;
  options.rpe_frames = 2;
  const TrajectoryMetrics two = EvaluateTrajectory(gt, est, options);
  EXPECT_EQ(two.rpe_pairs, 1);
  EXPECT_NEAR(two.rpe_translation_mean_mm, 0.0, 1e-12);  // frames 0 and 2 agree
  options.rpe_frames = 3;
  const TrajectoryMetrics none = EvaluateTrajectory(gt, est, options);
  EXPECT_EQ(none.rpe_pairs, 0);
  EXPECT_TRUE(std::isnan(none.rpe_translation_mean_mm));
  EXPECT_TRUE(std::isnan(none.rpe_rotation_mean_deg));
  EXPECT_NEAR(none.ate_mean_mm, 1.0, 1e-12);  // the ATE does not need pairs
  EXPECT_NE(none.Table().find("RPE (3 frames) n/a"), std::string::npos) << none.Table();
  // No pairs, no figure: null in the report, not 0 (scripts leave nulls out of their means).
  const nlohmann::json none_report = nlohmann::json::parse(none.Json());
  EXPECT_TRUE(none_report["rpe_translation_mean_mm"].is_null()) << none.Json();
  EXPECT_TRUE(none_report["rpe_roll_mean_deg"].is_null()) << none.Json();
  EXPECT_EQ(none_report["ate_mean_mm"].get<double>(), none.ate_mean_mm);
  EXPECT_NEAR(nlohmann::json::parse(two.Json())["rpe_translation_mean_mm"].get<double>(), 0.0, 1e-12) << two.Json();
}

TEST(TrajectoryMetrics, GroupsAreScoredOnTheirOwnFrames) {
  // Frames 0 and 2 in group 1 (errors 1 and 3 mm), frames 1 and 3 in group 0 (errors 6 and 12 mm); group 2 empty.
  const Trajectory gt = {At(0, 0, 0, 0), At(1, 10, 0, 0), At(2, 20, 0, 0), At(3, 30, 0, 0)};
  const Trajectory est = {At(0, 1, 0, 0), At(1, 16, 0, 0), At(2, 23, 0, 0), At(3, 42, 0, 0)};
  const std::vector<GroupMetrics> groups =
      EvaluateTrajectoryGroups(gt, est, {1, 0, 1, 0}, {"deep", "shallow", "unseen"});
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].name, "deep");
  EXPECT_EQ(groups[0].metrics.frames, 2);
  EXPECT_DOUBLE_EQ(groups[0].metrics.ate_mean_mm, 9.0);
  EXPECT_DOUBLE_EQ(groups[0].metrics.sr10_percent, 50.0);
  EXPECT_EQ(groups[1].name, "shallow");
  EXPECT_DOUBLE_EQ(groups[1].metrics.ate_mean_mm, 2.0);
  EXPECT_DOUBLE_EQ(groups[1].metrics.sr5_percent, 100.0);
  EXPECT_EQ(groups[1].metrics.rpe_pairs, 0);  // its frames 0 and 2 are not neighbours
  // The estimate's own order does not matter: it goes by timestamp.
  const Trajectory shuffled = {est[3], est[0], est[2], est[1]};
  EXPECT_DOUBLE_EQ(EvaluateTrajectoryGroups(gt, shuffled, {1, 0, 1, 0}, {"a", "b"})[1].metrics.ate_mean_mm, 2.0);
  EXPECT_NE(GroupTable(groups, "generation").find("shallow"), std::string::npos);
  // In the report, an object of groups by name, in the order given.
  const nlohmann::json report = nlohmann::json::parse(EvaluateTrajectory(gt, est).Json(groups));
  ASSERT_EQ(report["by_generation"].size(), 2u) << report;
  EXPECT_EQ(report["by_generation"]["deep"]["frames"].get<int>(), 2);
  EXPECT_EQ(report["by_generation"]["deep"]["ate_mean_mm"].get<double>(), 9.0);
  EXPECT_EQ(report["by_generation"]["shallow"]["sr5_percent"].get<double>(), 100.0);
  EXPECT_EQ(report["ate_mean_mm"].get<double>(), (1 + 6 + 3 + 12) / 4.0);
  EXPECT_ERROR_MENTIONS(EvaluateTrajectoryGroups(gt, est, {0, 0}, {"a"}), "2 labels for 4");
  EXPECT_ERROR_MENTIONS(EvaluateTrajectoryGroups(gt, est, {0, 0, 0, 5}, {"a"}), "no group 5");
}

}  // namespace
}  // namespace ddvnb
