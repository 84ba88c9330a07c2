#include "floatarm/core/kinematics.hpp"

namespace floatarm::core {

Pose base_pose(const RobotModel& model, const Eigen::Ref<const VecX>& q) {
  Pose pose;
  if (model.planar()) {
    pose.position = Vec3(q(0), q(1), 0.0);
    pose.rotation = rotation_z(q(2));
  } else {
    pose.position = q.head<3>();
    pose.rotation = Quat(q(3), q(4), q(5), q(6)).normalized().toRotationMatrix();
  }
  return pose;
}

Pose joint_child_pose(const LinkSpec& link, double q_i) {
  Pose pose = link.origin;
  if (link.joint == JointType::Revolute) {
    pose.rotation = link.origin.rotation * axis_angle_rotation(link.axis, q_i);
  } else {
    pose.position = link.origin.position + link.origin.rotation * (link.axis * q_i);
  }
  return pose;
}

std::vector<Pose> link_world_poses(const RobotModel& model, const Eigen::Ref<const VecX>& q) {
  std::vector<Pose> poses;
  poses.reserve(static_cast<std::size_t>(model.num_links() + 1));
  poses.push_back(base_pose(model, q));
  const int first_joint = model.base_coords();
  for (int i = 0; i < model.num_links(); ++i) {
    poses.push_back(poses.back().compose(joint_child_pose(model.link(i), q(first_joint + i))));
  }
  return poses;
}

namespace {
Vec3 tip_in_frame(const RobotModel& model, const Eigen::Ref<const VecX>& q, Pose frame) {
  const int first_joint = model.base_coords();
  for (int i = 0; i < model.num_links(); ++i) {
    frame = frame.compose(joint_child_pose(model.link(i), q(first_joint + i)));
  }
  return frame.transform_point(Vec3(model.link(model.num_links() - 1).length_m, 0.0, 0.0));
}
}  // namespace

Vec3 end_effector_position(const RobotModel& model, const Eigen::Ref<const VecX>& q) {
  return tip_in_frame(model, q, base_pose(model, q));
}

Vec3 end_effector_in_arm_frame(const RobotModel& model, const Eigen::Ref<const VecX>& q) {
  // Arm frame = the first joint frame at q_1 = 0; express the tip relative to it.
  const Pose& mount = model.link(0).origin;
  Pose inverse_mount;
  inverse_mount.rotation = mount.rotation.transpose();
  inverse_mount.position = -(inverse_mount.rotation * mount.position);
  return tip_in_frame(model, q, inverse_mount);
}

Vec3 center_of_mass(const RobotModel& model, const Eigen::Ref<const VecX>& q) {
  const std::vector<Pose> poses = link_world_poses(model, q);
  Vec3 weighted = model.base_body().mass_kg * poses[0].transform_point(model.base_body().com_m);
  for (int i = 0; i < model.num_links(); ++i) {
    const BodySpec& body = model.link(i).body;
    weighted += body.mass_kg * poses[static_cast<std::size_t>(i + 1)].transform_point(body.com_m);
  }
  return weighted / model.total_mass_kg();
}

void configuration_derivative(const RobotModel& model, const Eigen::Ref<const VecX>& q,
                              const Eigen::Ref<const VecX>& v, Eigen::Ref<VecX> qdot) {
  const int n = model.num_links();
  if (model.planar()) {
    qdot = v;
    return;
  }
  qdot.head<3>() = v.head<3>();
  // q̇ = ½ q ⊗ (0, ω) for a body-frame angular velocity ω.
  const double w = q(3), x = q(4), y = q(5), z = q(6);
  const double wx = v(3), wy = v(4), wz = v(5);
  qdot(3) = 0.5 * (-x * wx - y * wy - z * wz);
  qdot(4) = 0.5 * (w * wx + y * wz - z * wy);
  qdot(5) = 0.5 * (w * wy + z * wx - x * wz);
  qdot(6) = 0.5 * (w * wz + x * wy - y * wx);
  qdot.tail(n) = v.tail(n);
}

void normalize_configuration(const RobotModel& model, Eigen::Ref<VecX> q) {
  if (model.planar()) return;
  q.segment<4>(3).normalize();
}

}  // namespace floatarm::core
