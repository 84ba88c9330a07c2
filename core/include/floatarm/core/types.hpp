#pragma once
// Common linear-algebra aliases and the rigid pose type used across floatarm::core.
// Units: SI throughout (m, kg, s, rad, N, N·m).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace floatarm::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

// A rigid transform: a frame's origin and axes expressed in a parent frame.
// A point p given in the child frame is `position + rotation * p` in the parent.
struct Pose {
  Vec3 position = Vec3::Zero();      // m
  Mat3 rotation = Mat3::Identity();  // columns: child axes in parent coordinates

  Vec3 transform_point(const Vec3& p) const { return position + rotation * p; }
  Pose compose(const Pose& child) const {
    return Pose{position + rotation * child.position, rotation * child.rotation};
  }
};

// Rotation of `angle` rad about the unit vector `axis`.
inline Mat3 axis_angle_rotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

inline Mat3 rotation_z(double angle) { return axis_angle_rotation(Vec3::UnitZ(), angle); }

}  // namespace floatarm::core
