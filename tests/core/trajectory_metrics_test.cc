#include "core/trajectory_metrics.h"

#include <gtest/gtest.h>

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
  EXPECT_NE(m.Json().find("\"sr10_percent\": 75"), std::string::npos);
}

TEST(TrajectoryMetrics, TimestampsAreAssociatedOrRejected) {
  const Trajectory gt = {At(0.0, 0, 0, 0), At(0.1, 1, 0, 0), At(0.2, 2, 0, 0)};
  // Estimates in another order and with sub-millisecond jitter still pair up.
  const Trajectory est = {At(0.2000004, 2, 0, 0), At(0.0999996, 1, 0, 0)};
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(gt, est).ate_mean_mm, 0.0);
  const Trajectory wrong = {At(0.15, 1, 0, 0)};
  EXPECT_ERROR_MENTIONS(EvaluateTrajectory(gt, wrong), "0.15", "no ground truth");
  EXPECT_ERROR_MENTIONS(EvaluateTrajectory({}, est), "ground-truth", "no poses");
}

}  // namespace
}  // namespace ddvnb
