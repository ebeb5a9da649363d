#include "core/se3.h"

#include <random>

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

Vector6d RandomVector(std::mt19937& rng, double ry_limit = M_PI / 2) {
  std::uniform_real_distribution<double> t(-100, 100), angle(-M_PI, M_PI), pitch(-ry_limit, ry_limit);
  Vector6d v;
  v << t(rng), t(rng), t(rng), angle(rng), pitch(rng), angle(rng);
  return v;
}

TEST(Se3, EulerOrderIsZYX) {
  // Closed form: a pure rz turns x into y; R = Rz Ry Rx applies rx first.
  const Eigen::Matrix3d rz = RotationFromEuler({0, 0, M_PI / 2});
  EXPECT_TRUE((rz * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  const Eigen::Vector3d angles(0.3, -0.2, 0.7);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                                   Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                                   Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(RotationFromEuler(angles).isApprox(expected, 1e-12));
}

TEST(Se3, SmallRotationGivesSmallAngles) {
  // Eigen's eulerAngles would return angles near pi here; ours must not.
  const Eigen::Vector3d small(0.01, -0.02, 0.005);
  EXPECT_TRUE(EulerFromRotation(RotationFromEuler(small)).isApprox(small, 1e-12));
  const Eigen::Vector3d negative(-0.01, -0.01, -0.01);
  EXPECT_TRUE(EulerFromRotation(RotationFromEuler(negative)).isApprox(negative, 1e-12));
}

TEST(Se3, VectorRoundTripForRandomPoses) {
  std::mt19937 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Vector6d v = RandomVector(rng, M_PI / 2 - 1e-3);
    const Vector6d back = VectorFromPose(PoseFromVector(v));
    EXPECT_LT((back - v).cwiseAbs().maxCoeff(), 1e-9) << v.transpose() << " -> " << back.transpose();
  }
}

TEST(Se3, AnglesStayInTheirRanges) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d r = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    const Eigen::Vector3d e = EulerFromRotation(r);
    EXPECT_GT(e.x(), -M_PI);
    EXPECT_LE(e.x(), M_PI);
    EXPECT_GE(e.y(), -M_PI / 2);
    EXPECT_LE(e.y(), M_PI / 2);
    EXPECT_GT(e.z(), -M_PI);
    EXPECT_LE(e.z(), M_PI);
    EXPECT_TRUE(RotationFromEuler(e).isApprox(r, 1e-9));
  }
}

TEST(Se3, NearAndAtGimbalLockTheRotationSurvives) {
  // Angles are not unique at |ry| = pi/2; the rotation they describe must be.
  for (double ry : {M_PI / 2, -M_PI / 2, M_PI / 2 - 1e-7, -M_PI / 2 + 1e-10, M_PI / 2 - 1e-4}) {
    for (double rx : {-2.5, 0.0, 0.4, M_PI}) {
      const Eigen::Matrix3d r = RotationFromEuler({rx, ry, 0.3});
      const Eigen::Vector3d e = EulerFromRotation(r);
      EXPECT_TRUE(RotationFromEuler(e).isApprox(r, 1e-7)) << "rx " << rx << " ry " << ry;
      EXPECT_NEAR(std::abs(e.y()), std::abs(ry), 1e-6);
    }
  }
}

TEST(Se3, RelativePoseChains) {
  std::mt19937 rng(3);
  const Eigen::Isometry3d world_from_a = PoseFromVector(RandomVector(rng));
  const Eigen::Isometry3d world_from_b = PoseFromVector(RandomVector(rng));
  const Eigen::Isometry3d world_from_c = PoseFromVector(RandomVector(rng));
  const Eigen::Isometry3d a_from_b = RelativePose(world_from_a, world_from_b);
  // world_from_b = world_from_a * a_from_b.
  EXPECT_TRUE((world_from_a * a_from_b).isApprox(world_from_b, 1e-9));
  // a_from_c = a_from_b * b_from_c.
  EXPECT_TRUE(RelativePose(world_from_a, world_from_c)
                  .isApprox(a_from_b * RelativePose(world_from_b, world_from_c), 1e-9));
  // b_from_a = inverse(a_from_b); a point in b maps to the same world point either way.
  const Eigen::Vector3d x_in_b(1, 2, 3);
  EXPECT_TRUE((world_from_a * (a_from_b * x_in_b)).isApprox(world_from_b * x_in_b, 1e-9));
  EXPECT_TRUE(RelativePose(world_from_b, world_from_a).isApprox(a_from_b.inverse(), 1e-9));
}

TEST(Se3, InterpolationEndsAndMidpoint) {
  const Eigen::Isometry3d a = PoseFromVector((Vector6d() << 0, 0, 0, 0, 0, 0).finished());
  const Eigen::Isometry3d b = PoseFromVector((Vector6d() << 10, -4, 2, 0, 0, 0.8).finished());
  EXPECT_TRUE(InterpolatePose(a, b, 0.0).isApprox(a, 1e-12));
  EXPECT_TRUE(InterpolatePose(a, b, 1.0).isApprox(b, 1e-12));
  const Eigen::Isometry3d mid = InterpolatePose(a, b, 0.5);
  EXPECT_TRUE(mid.translation().isApprox(Eigen::Vector3d(5, -2, 1), 1e-12));
  // Half of a rotation about z by 0.8 is a rotation about z by 0.4.
  EXPECT_TRUE(mid.linear().isApprox(RotationFromEuler({0, 0, 0.4}), 1e-12));
}

TEST(Se3, RotationAngle) {
  const Eigen::Matrix3d a = RotationFromEuler({0.1, 0.2, 0.3});
  EXPECT_NEAR(RotationAngle(a, a), 0.0, 1e-12);
  const Eigen::Matrix3d b = a * Eigen::AngleAxisd(0.25, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  EXPECT_NEAR(RotationAngle(a, b), 0.25, 1e-12);
  const Eigen::Matrix3d c = a * Eigen::AngleAxisd(M_PI - 1e-6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(RotationAngle(a, c), M_PI - 1e-6, 1e-9);
}

TEST(Se3, ViewAndRollOfASwingAfterATwist) {
  const auto about = [](double angle, const Eigen::Vector3d& axis) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  };
  const ViewAndRoll pure_roll = SplitViewAndRoll(about(-0.4, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(pure_roll.view_direction_rad, 0.0, 1e-12);
  EXPECT_NEAR(pure_roll.roll_rad, 0.4, 1e-12);
  const ViewAndRoll pure_tilt = SplitViewAndRoll(about(0.3, {1, 2, 0}));
  EXPECT_NEAR(pure_tilt.view_direction_rad, 0.3, 1e-12);
  EXPECT_NEAR(pure_tilt.roll_rad, 0.0, 1e-12);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(0.01, 3.1), direction(-M_PI, M_PI);
  for (int trial = 0; trial < 50; ++trial) {
    const double swing = angle(rng), twist = angle(rng), heading = direction(rng);
    const Eigen::Vector3d swing_axis(std::cos(heading), std::sin(heading), 0);
    const ViewAndRoll split = SplitViewAndRoll(about(swing, swing_axis) * about(twist, Eigen::Vector3d::UnitZ()));
    EXPECT_NEAR(split.view_direction_rad, swing, 1e-9) << "trial " << trial;
    EXPECT_NEAR(split.roll_rad, twist, 1e-9) << "trial " << trial;
  }
}

// Of R = swing * twist, ScaleRoll keeps the swing and turns the twist's angle down to its share.
TEST(Se3, ScaleRollKeepsTheSwingAndAShareOfTheTwist) {
  const auto about = [](double angle, const Eigen::Vector3d& axis) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  };
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), share(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const double swing = angle(rng), twist = angle(rng), heading = angle(rng), kept = share(rng);
    const Eigen::Matrix3d swing_rotation = about(swing, {std::cos(heading), std::sin(heading), 0});
    const Eigen::Matrix3d scaled = ScaleRoll(swing_rotation * about(twist, Eigen::Vector3d::UnitZ()), kept);
    EXPECT_LT(RotationAngle(scaled, swing_rotation * about(kept * twist, Eigen::Vector3d::UnitZ())), 1e-9)
        << "trial " << trial;
  }
  const Eigen::Matrix3d r = about(0.7, {1, 2, 3});
  EXPECT_LT(RotationAngle(ScaleRoll(r, 1), r), 1e-12);
  EXPECT_NEAR(SplitViewAndRoll(ScaleRoll(r, 0)).roll_rad, 0.0, 1e-9);
  EXPECT_NEAR(SplitViewAndRoll(ScaleRoll(r, 0)).view_direction_rad, SplitViewAndRoll(r).view_direction_rad, 1e-9);
}

TEST(Se3, ValidPose) {
  Eigen::Isometry3d pose = PoseFromVector((Vector6d() << 1, 2, 3, 0.1, 0.2, 0.3).finished());
  EXPECT_TRUE(IsValidPose(pose));
  pose.translation().x() = std::nan("");
  EXPECT_FALSE(IsValidPose(pose));
  pose.translation().x() = 0;
  pose.linear() *= 1.1;
  EXPECT_FALSE(IsValidPose(pose));
}

}  // namespace
}  // namespace ddvnb
