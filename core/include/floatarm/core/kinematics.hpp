#pragma once
// Forward kinematics of the base and the arm in the inertial frame (paper eq 1:
// r_i = H(I,B) H(B,0) H(0,1) ... H(i-1,i) ρ_i), and the configuration-space
// helpers that the integrator needs (q̇ from v, quaternion normalisation).

#include <vector>

#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/types.hpp"

namespace floatarm::core {

// The base frame in the inertial frame for configuration q (nq).
Pose base_pose(const RobotModel& model, const Eigen::Ref<const VecX>& q);

// The frame of link i (after its joint) in its parent's frame (base for i = 0).
Pose joint_child_pose(const LinkSpec& link, double q_i);

// World poses of every body: [0] the base, [i + 1] link i. Allocates; not for inner loops.
std::vector<Pose> link_world_poses(const RobotModel& model, const Eigen::Ref<const VecX>& q);

// The end-effector (far end of the last link) in the inertial frame, m.
Vec3 end_effector_position(const RobotModel& model, const Eigen::Ref<const VecX>& q);

// The end-effector position in the frame of the arm's first joint at q_1 = 0
// (the "arm frame" the fixed-base inverse kinematics works in), m.
Vec3 end_effector_in_arm_frame(const RobotModel& model, const Eigen::Ref<const VecX>& q);

// The system centre of mass (base and links) in the inertial frame, m.
Vec3 center_of_mass(const RobotModel& model, const Eigen::Ref<const VecX>& q);

// dq/dt (nq) from the velocity v (nv). Planar: q̇ = v. Spatial: Ṙ = v[0:3],
// quaternion rate ½ q ⊗ (0, ω_base) with ω in the base frame.
void configuration_derivative(const RobotModel& model, const Eigen::Ref<const VecX>& q,
                              const Eigen::Ref<const VecX>& v, Eigen::Ref<VecX> qdot);

// Projects a spatial base quaternion back to unit length (no-op for planar bases).
void normalize_configuration(const RobotModel& model, Eigen::Ref<VecX> q);

// Joint coordinates q_1..q_n of a configuration (a view).
inline auto joint_positions(const RobotModel& model, const Eigen::Ref<const VecX>& q) {
  return q.tail(model.num_links());
}

}  // namespace floatarm::core
