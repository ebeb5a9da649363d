#pragma once
// SE(3) conventions of DESIGN.md: poses are world_from_cam isometries; the 6-vector is
// (tx, ty, tz, rx, ry, rz) in mm and rad with R = Rz(rz) * Ry(ry) * Rx(rx).
#include <Eigen/Geometry>

namespace ddvnb {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// R = Rz(rz) * Ry(ry) * Rx(rx).
Eigen::Matrix3d RotationFromEuler(const Eigen::Vector3d& rxyz_rad);
// Inverse of RotationFromEuler with rx, rz in (-pi, pi] and ry in [-pi/2, pi/2]. At gimbal lock
// (|ry| = pi/2) rx absorbs the free angle and rz = 0.
Eigen::Vector3d EulerFromRotation(const Eigen::Matrix3d& rotation);

Eigen::Isometry3d PoseFromVector(const Vector6d& translation_mm_euler_rad);
Vector6d VectorFromPose(const Eigen::Isometry3d& pose);

// a_from_b = inverse(world_from_a) * world_from_b: camera b expressed in camera a.
Eigen::Isometry3d RelativePose(const Eigen::Isometry3d& world_from_a, const Eigen::Isometry3d& world_from_b);

// Pose at fraction t in [0, 1] from a to b: slerp of the rotation, lerp of the translation.
Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t);

// Angle of the rotation a^T b, in radians, in [0, pi].
double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// A camera rotation error split the way a bronchoscopist sees it: how far the optical axis (camera z) points
// off (swing), and the roll about the optical axis left after that (twist). For R = swing * twist with swing
// about an axis perpendicular to z and twist about z, this returns exactly (swing angle, twist angle), in [0, pi].
struct ViewAndRoll {
  double view_direction_rad = 0;
  double roll_rad = 0;
};
ViewAndRoll SplitViewAndRoll(const Eigen::Matrix3d& cam_rotation);

// The same R = swing * twist with only `share` (in [0, 1]) of the twist kept: swing * twist^share.
Eigen::Matrix3d ScaleRoll(const Eigen::Matrix3d& cam_rotation, double share);

// True when every entry is finite and the linear part is a rotation within `tolerance`.
bool IsValidPose(const Eigen::Isometry3d& pose, double tolerance = 1e-6);

}  // namespace ddvnb
