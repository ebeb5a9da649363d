#include "core/trajectory_io.h"

#include <cmath>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "core/se3.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

Trajectory RandomTrajectory(int n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> t(-200, 200), a(-3, 3), b(-1.5, 1.5);
  Trajectory trajectory;
  for (int i = 0; i < n; ++i) {
    Vector6d v;
    v << t(rng), t(rng), t(rng), a(rng), b(rng), a(rng);
    trajectory.push_back({1700000000.0 + i / 30.0, PoseFromVector(v)});
  }
  return trajectory;
}

TEST(TrajectoryIo, RoundTripIsExact) {
  testing::TempDir dir;
  const Trajectory trajectory = RandomTrajectory(50);
  WriteTumTrajectory(dir.Path("poses.txt"), trajectory, "made by a test\nsecond line");
  const Trajectory back = ReadTumTrajectory(dir.Path("poses.txt"));
  ASSERT_EQ(back.size(), trajectory.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].timestamp_s, trajectory[i].timestamp_s);
    EXPECT_LT((back[i].world_from_cam.matrix() - trajectory[i].world_from_cam.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(TrajectoryIo, ScalarLastQuaternionAndCommentsAndBlanks) {
  // A 90-degree turn about z: q = (0, 0, sin 45, cos 45) in x y z w order.
  const std::string text =
      "# a header\n\n  # indented comment\n0.5 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n\n";
  const Trajectory trajectory = ParseTumTrajectory(text, "t.txt");
  ASSERT_EQ(trajectory.size(), 1u);
  EXPECT_EQ(trajectory[0].timestamp_s, 0.5);
  EXPECT_TRUE(trajectory[0].world_from_cam.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE((trajectory[0].world_from_cam.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  // Written back with qw last: the last line's fields 4..7 are (0, 0, s, s), s = sqrt(1/2).
  const std::string text_out = FormatTumTrajectory(trajectory);
  std::istringstream last(text_out.substr(text_out.rfind('\n', text_out.size() - 2) + 1));
  double fields[8];
  for (double& field : fields) last >> field;
  EXPECT_NEAR(fields[4], 0.0, 1e-15);
  EXPECT_NEAR(fields[5], 0.0, 1e-15);
  EXPECT_NEAR(fields[6], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(fields[7], std::sqrt(0.5), 1e-15);
}

TEST(TrajectoryIo, BadLinesNameTheLine) {
  EXPECT_ERROR_MENTIONS(ParseTumTrajectory("# h\n0 1 2 3 0 0 0\n", "seven.txt"), "seven.txt:2", "8 fields", "got 7");
  EXPECT_ERROR_MENTIONS(ParseTumTrajectory("0 1 2 3 0 0 0 1 9\n", "nine.txt"), "nine.txt:1", "got 9");
  EXPECT_ERROR_MENTIONS(ParseTumTrajectory("0 0 0 0 0 0 0 1\n1 nan 2 3 0 0 0 1\n", "nan.txt"), "nan.txt:2", "tx",
                        "not finite");
  EXPECT_ERROR_MENTIONS(ParseTumTrajectory("0 1 2 3 0 0 0 x1\n", "word.txt"), "word.txt:1", "qw", "not a number");
  EXPECT_ERROR_MENTIONS(ParseTumTrajectory("0 1 2 3 0 0 0 2\n", "norm.txt"), "norm.txt:1", "norm");
  EXPECT_ERROR_MENTIONS(ReadTumTrajectory("/nonexistent/poses.txt"), "/nonexistent/poses.txt");
}

// Poses pair with frames by their order: `--gt-poses` in decreasing time was accepted and used.
TEST(TrajectoryIo, TimestampsThatDoNotIncreaseAreRefusedNamingTheLine) {
  const std::string pose = " 1 2 3 0 0 0 1\n";
  EXPECT_EQ(ParseTumTrajectory("0.1" + pose + "0.2" + pose, "up.txt").size(), 2u);
  EXPECT_ERROR_MENTIONS(ParseTumTrajectory("# t\n0.2" + pose + "0.1" + pose, "down.txt"), "down.txt:3",
                        "timestamps must increase", "0.1 after 0.2");
  EXPECT_ERROR_MENTIONS(ParseTumTrajectory("5" + pose + "5" + pose, "same.txt"), "same.txt:2", "must increase");
}

TEST(TrajectoryIo, RefusesToWriteANanPose) {
  Trajectory trajectory = RandomTrajectory(2);
  trajectory[1].world_from_cam.translation().y() = std::nan("");
  EXPECT_ERROR_MENTIONS(FormatTumTrajectory(trajectory), "not a finite");
}

}  // namespace
}  // namespace ddvnb
