#include "core/se3.h"

#include <algorithm>
#include <cmath>

namespace ddvnb {

Eigen::Matrix3d RotationFromEuler(const Eigen::Vector3d& rxyz_rad) {
  return (Eigen::AngleAxisd(rxyz_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rxyz_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rxyz_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d EulerFromRotation(const Eigen::Matrix3d& r) {
  // R = Rz Ry Rx has r20 = -sin(ry), r21 = cos(ry) sin(rx), r22 = cos(ry) cos(rx),
  // r10 = sin(rz) cos(ry), r00 = cos(rz) cos(ry).
  const double sin_ry = std::clamp(-r(2, 0), -1.0, 1.0);
  const double cos_ry = std::hypot(r(0, 0), r(1, 0));
  const double ry = std::atan2(sin_ry, cos_ry);
  double rx, rz;
  if (cos_ry > 1e-9) {
    rx = std::atan2(r(2, 1), r(2, 2));
    rz = std::atan2(r(1, 0), r(0, 0));
  } else {
    // Gimbal lock: only rx - rz (ry = +pi/2) or rx + rz (ry = -pi/2) is defined; put it all in rx.
    rz = 0.0;
    rx = std::atan2(-r(1, 2), r(1, 1));
  }
  // atan2 returns [-pi, pi]; map -pi to pi so the range is (-pi, pi].
  if (rx <= -M_PI) rx += 2 * M_PI;
  if (rz <= -M_PI) rz += 2 * M_PI;
  return {rx, ry, rz};
}

Eigen::Isometry3d PoseFromVector(const Vector6d& v) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = RotationFromEuler(v.tail<3>());
  pose.translation() = v.head<3>();
  return pose;
}

Vector6d VectorFromPose(const Eigen::Isometry3d& pose) {
  Vector6d v;
  v.head<3>() = pose.translation();
  v.tail<3>() = EulerFromRotation(pose.linear());
  return v;
}

Eigen::Isometry3d RelativePose(const Eigen::Isometry3d& world_from_a, const Eigen::Isometry3d& world_from_b) {
  return world_from_a.inverse(Eigen::Isometry) * world_from_b;
}

Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = qa.slerp(t, qb).toRotationMatrix();
  pose.translation() = (1.0 - t) * a.translation() + t * b.translation();
  return pose;
}

double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // The quaternion form is accurate near 0 and pi, where acos((trace - 1) / 2) is not.
  return Eigen::AngleAxisd(Eigen::Quaterniond(a.transpose() * b).normalized()).angle();
}

ViewAndRoll SplitViewAndRoll(const Eigen::Matrix3d& cam_rotation) {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(), turned = cam_rotation * axis;
  // Of q = q_swing * q_twist, w = cos(swing/2) cos(twist/2) and z = cos(swing/2) sin(twist/2).
  const Eigen::Quaterniond q = Eigen::Quaterniond(cam_rotation).normalized();
  return {std::atan2(axis.cross(turned).norm(), axis.dot(turned)), 2 * std::atan2(std::abs(q.z()), std::abs(q.w()))};
}

Eigen::Matrix3d ScaleRoll(const Eigen::Matrix3d& cam_rotation, double share) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(cam_rotation).normalized();
  const double norm = std::hypot(q.w(), q.z());
  if (norm < 1e-12) return cam_rotation;  // a half turn about an axis in the image plane: it has no twist
  const Eigen::Quaterniond twist(q.w() / norm, 0, 0, q.z() / norm);
  const Eigen::Quaterniond swing = q * twist.conjugate();
  return (swing * Eigen::Quaterniond::Identity().slerp(share, twist)).toRotationMatrix();
}

bool IsValidPose(const Eigen::Isometry3d& pose, double tolerance) {
  if (!pose.matrix().allFinite()) return false;
  const Eigen::Matrix3d r = pose.linear();
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < tolerance &&
         std::abs(r.determinant() - 1.0) < tolerance;
}

}  // namespace ddvnb
